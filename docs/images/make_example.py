"""Regenerate docs/images/example.png: the curves of examples/aircraft.graphics, as a grid.

Run from anywhere: ``python3 docs/images/make_example.py``. It runs, from the checkout's top,
``targetcurves plot examples/aircraft.graphics --all -o docs/images/example.png``.
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
COMMAND = ["plot", "examples/aircraft.graphics", "--all", "-o", "docs/images/example.png"]

if __name__ == "__main__":
    os.chdir(ROOT)
    sys.path.insert(0, str(ROOT))
    from targetcurves.cli import main

    sys.exit(main(COMMAND))
