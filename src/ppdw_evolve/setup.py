from setuptools import find_packages, setup

PACKAGE = "ppdw_evolve"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="ppdw developers",
    maintainer_email="dev@ppdw.example.org",
    description="The paper's genetic algorithm over a ROS 2 graph of sim nodes, SQLite results, MCAP logs and reports.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "evolve = ppdw_evolve.nodes.evolve:main",
            "export = ppdw_evolve.nodes.export:main",
            "trial = ppdw_evolve.nodes.trial:main",
            "record = ppdw_evolve.nodes.record:main",
            "play = ppdw_evolve.nodes.play:main",
            "mcap_info = ppdw_evolve.nodes.mcap_info:main",
            "report = ppdw_evolve.nodes.report:main",
            "robustness = ppdw_evolve.nodes.robustness:main",
            "convergence = ppdw_evolve.nodes.convergence:main",
            "expect = ppdw_evolve.nodes.expect:main",
            "sensitivity = ppdw_evolve.nodes.sensitivity:main",
            "cluster_jobs = ppdw_evolve.nodes.cluster_jobs:main",
            "replication_table = ppdw_evolve.nodes.replication_table:main",
            "archive = ppdw_evolve.nodes.archive:main",
        ],
    },
)
