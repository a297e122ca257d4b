"""What a benchmark says when an optional dependency is missing: one line, naming the extra.

from deps import missing_peers, require
require("bench/convert.py", "pxr")           # exits 2 with one line when pxr is absent
absent = missing_peers("bench/parse.py", "lupa", "slpp")   # one line; run without them
"""

from __future__ import annotations

import importlib.util
import sys

#: The PyPI package of each module a benchmark may need (`pip install 'targetcurves[bench]'`).
PACKAGES = {"pxr": "usd-core", "lupa": "lupa", "slpp": "slpp", "scipy": "scipy", "matplotlib": "matplotlib"}
INSTALL = "pip install 'targetcurves[bench]'"


def _absent(modules: tuple[str, ...]) -> list[str]:
    return [m for m in modules if importlib.util.find_spec(m) is None]


def _names(modules: list[str]) -> str:
    return ", ".join(f"{PACKAGES.get(m, m)} ({m})" if PACKAGES.get(m, m) != m else m for m in modules)


def require(script: str, *modules: str) -> None:
    """Exit 2 with one line when a module the benchmark cannot run without is absent."""
    absent = _absent(modules)
    if absent:
        print(f"{script}: needs {_names(absent)}, not installed: {INSTALL}", file=sys.stderr)
        raise SystemExit(2)


def missing_peers(script: str, *modules: str) -> set[str]:
    """The peers that are absent, said in one line; the benchmark runs without them."""
    absent = _absent(modules)
    if absent:
        print(f"{script}: {_names(absent)} not installed, left out of the comparison ({INSTALL})", file=sys.stderr)
    return set(absent)
