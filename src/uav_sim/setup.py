"""ament_python package uav_sim (built by colcon; console scripts land in lib/uav_sim for ros2 run)."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "uav_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["*.yaml", "*/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/airframes", glob(f"{PACKAGE}/airframes/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="airdata maintainers",
    maintainer_email="maintainers@airdata.example.org",
    description="X8 flying-wing 6-DOF simulator with Dryden turbulence, autopilot and sensors, offline and as a ROS 2 node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "sim_node = uav_sim.sim_node:main",
        ],
    },
)
