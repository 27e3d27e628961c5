# Installs the Python package src/active_hpe (catkin calls this through catkin_python_setup()).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["active_hpe"], package_dir={"": "src"}))
