from setuptools import find_packages, setup

PACKAGE = "ppdw_servo_bridge"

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
    description="Streams an evolved gait to an RC servo controller (Pololu Maestro, Lynxmotion SSC-32) over serial.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "bridge = ppdw_servo_bridge.nodes.bridge:main",
            "gait_player = ppdw_servo_bridge.nodes.gait_player:main",
            "mock_servo = ppdw_servo_bridge.nodes.mock_servo:main",
        ],
    },
)
