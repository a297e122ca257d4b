"""`converters/` sits at the top of the checkout but is importable only as
`targetcurves.converters`: the top-level name is refused, so no second copy of its modules can
declare its codes twice, and the import contracts keep the package from naming it."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _python(code: str) -> subprocess.CompletedProcess[str]:
    # the checkout's root on sys.path (cwd and PYTHONPATH), as in a developer's shell
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)


def test_the_converters_import_as_targetcurves_converters():
    done = _python("import targetcurves.converters.codes as c, targetcurves.catalogue as k; print(c.__name__)")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "targetcurves.converters.codes"


def test_the_top_level_name_is_refused_and_declares_nothing_twice():
    done = _python(
        "import targetcurves.converters.codes\n"
        "try:\n"
        "    import converters.codes\n"
        "except ImportError as error:\n"
        "    print('refused:', error)\n"
        "import sys\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'converters'))\n"
    )
    assert done.returncode == 0, done.stderr  # not "TypeError: code TC801 ... declared twice"
    assert "refused: `converters` is the top-level folder of a source checkout" in done.stdout
    assert "import it as `targetcurves.converters`" in done.stdout
    assert done.stdout.strip().endswith("[]")  # no half-imported copy is left behind


def test_the_import_contracts_name_the_converters_and_forbid_the_top_level_name():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]
    assert "converters" in config["root_packages"]  # grimp takes top-level packages only
    forbidden = [c for c in config["contracts"] if c["type"] == "forbidden"]
    assert any(c["source_modules"] == ["targetcurves"] and "converters" in c["forbidden_modules"] for c in forbidden)
    assert any(
        c["source_modules"] == ["converters"] and "targetcurves.cli" in c["forbidden_modules"] for c in forbidden
    )
