# Installs the Python package src/active_hpe and its subpackages (catkin calls this through
# catkin_python_setup()).
from setuptools import find_packages, setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=find_packages(where="src"), package_dir={"": "src"}))
