from setuptools import find_packages, setup

PACKAGE = "ppdw_sim"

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
    description="Pseudo passive dynamic walkers in PyBullet or MuJoCo: genome decoding, bodies, URDF, the episode loop, the engines, and the sim node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "sim = ppdw_sim.nodes.sim:main",
            "evaluate = ppdw_sim.nodes.evaluate:main",
            "joint_response = ppdw_sim.nodes.joint_response:main",
        ],
    },
)
