#!/usr/bin/env bash
# A USD from before splines (usd-core 24.3) in its own venv, for tests/test_usd_samples.py:
# `--animation samples` files must open there. Idempotent; prints what it does; exit 1 (with the
# reason) when the wheel can't be installed (e.g. no wheel for this Python).
set -uo pipefail
venv=${TARGETCURVES_USD_OLD:-/tmp/targetcurves-usd-24.3}
python3=${PYTHON:-python3}
if "$venv/bin/python" -c "import pxr.Usd, pxr; from pxr import Usd; assert Usd.GetVersion()[:2] == (0, 24)" 2>/dev/null; then
  echo "usd-old: $venv already has usd-core 24.3"
  exit 0
fi
echo "usd-old: creating $venv with usd-core==24.3"
"$python3" -m venv "$venv" || { echo "usd-old: cannot create a venv at $venv"; exit 1; }
if ! "$venv/bin/python" -m pip install --quiet "usd-core==24.3"; then
  echo "usd-old: cannot install usd-core==24.3 for $("$python3" --version) (no wheel for this platform?)"
  exit 1
fi
"$venv/bin/python" -c "from pxr import Usd; print('usd-old: ready,', Usd.GetVersion())"
