"""catkin_python_setup entry: installs the `coexplore` Python package from src/."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=[
        "coexplore",
        "coexplore.allocation",
        "coexplore.sim",
        "coexplore.sim.importers",
        "coexplore.evaluation",
        "coexplore.ros",
    ],
    package_dir={"": "src"},
))
