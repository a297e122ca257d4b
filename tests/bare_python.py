"""A Python process that runs none of site's start-up (`-S`: no .pth file, where an editable
install's import hook loads pathlib, tempfile and more) and finds targetcurves and its
dependencies where this process does: for the tests of what our code itself imports."""

import os
import site
import sys

import targetcurves


def bare_python(script: str) -> list[str]:
    return [sys.executable, "-S", "-c", script]


def bare_env(**more: str) -> dict[str, str]:
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(targetcurves.__file__)))
    return {**os.environ, "PYTHONPATH": os.pathsep.join([package_root, *site.getsitepackages()]), **more}
