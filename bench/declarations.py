"""What declaring the curves (docs/schema.md) costs `targetcurves lint`, in one run.

    python bench/declarations.py               # 1,000 copies of the example aircraft
    python bench/declarations.py --files 200   # a quick look

The same generated repository (copies of examples/aircraft.graphics with its include) is linted
cold (`--no-cache --jobs 1`) twice, alternately, best of --repeat each: without a configuration, and with
examples/targetcurves.toml beside it (six declarations, every curve matched; TC118, TC119 and
TC903 run). The figure is their ratio, measured side by side on this shared machine.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COMMAND = [sys.executable, "-m", "targetcurves", "lint", "--no-cache", "--jobs", "1", "--exit-zero", "-q"]


def _run(folder: Path) -> float:
    started = time.perf_counter()
    subprocess.run([*COMMAND, "."], cwd=folder, check=True, capture_output=True)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--files", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as temporary:
        folder = Path(temporary)
        shutil.copytree(ROOT / "examples" / "common", folder / "common")
        text = (ROOT / "examples" / "aircraft.graphics").read_text(encoding="utf-8")
        for number in range(args.files):
            (folder / f"aircraft_{number:05d}.graphics").write_text(text, encoding="utf-8")
        plain, declared = [], []
        for _ in range(args.repeat):  # alternately, so that the machine's load falls on both alike
            (folder / "targetcurves.toml").write_text("", encoding="utf-8")
            plain.append(_run(folder))
            shutil.copy(ROOT / "examples" / "targetcurves.toml", folder / "targetcurves.toml")
            declared.append(_run(folder))
        best_plain, best_declared = min(plain), min(declared)
    print(
        f"{args.files} files: without declarations {best_plain:.2f} s, with {best_declared:.2f} s:"
        f" ratio {best_declared / best_plain:.3f}"
    )


if __name__ == "__main__":
    main()
