"""Package discovery that pyproject.toml alone cannot express.

The rule base lives at the top of the checkout (``logic/``) so researchers find it at once;
installed, it becomes the data package ``intent.logic``.
"""
from setuptools import find_packages, setup

setup(
    packages=find_packages(include=["intent", "intent.*", "perception", "perception.*",
                                    "robot", "robot.*"]) + ["intent.logic"],
    package_dir={"intent.logic": "logic"},
)
