"""ament_python package airdata_estimator (built by colcon; console scripts land in lib/airdata_estimator for ros2 run)."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "airdata_estimator"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["*.yaml", "*/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="airdata maintainers",
    maintainer_email="maintainers@airdata.example.org",
    description="Moving-horizon estimator (CasADi) of wind, airspeed, angle of attack, sideslip, lift coefficients and pitot scale, its EKF baseline, offline tools and the ROS 2 node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "estimator_node = airdata_estimator.estimator_node:main",
        ],
    },
)
