#!/usr/bin/env bash
# CI: Debian's Blender (3.4, Python 3.11) and its numpy, for tests/test_blender*.py, which run
# the add-on in a real headless Blender (`blender -b --factory-startup`). Idempotent; says
# clearly when it cannot install (the tests then fail under CI=true, as tests/oracle.py wants).
set -uo pipefail

# An embedded Python looks for its home along PATH: keep another Python (pyenv, a venv) out of
# Blender's way, as tests/test_blender.py does.
blender_numpy() { env PATH=/usr/bin:/bin blender -b --factory-startup --python-expr "import numpy; print('numpy', numpy.__version__)" 2>&1 | grep "^numpy " >/dev/null; }

if command -v blender >/dev/null 2>&1 && blender_numpy; then
  echo "== blender: $(blender --version 2>/dev/null | head -1), with numpy: nothing to install"
  exit 0
fi

echo "== blender: installing Debian's blender and python3-numpy (apt-get)"
sudo_=""
if [ "$(id -u)" != 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo_="sudo"; else
    echo "blender: cannot install: not root and no sudo; the Blender tests will fail under CI=true" >&2
    exit 1
  fi
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "blender: cannot install: no apt-get on this machine (install Blender 3.4+ and its numpy by hand)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
if ! { $sudo_ apt-get update -qq && $sudo_ apt-get install -y -qq --no-install-recommends blender python3-numpy; }; then
  echo "blender: cannot install: apt-get failed (see above); the Blender tests will fail under CI=true" >&2
  exit 1
fi
# Debian's blender embeds the system Python 3.11: numpy comes from python3-numpy, not pip
if ! blender_numpy; then
  echo "blender: installed, but its Python cannot import numpy" >&2
  exit 1
fi
echo "== blender: $(blender --version 2>/dev/null | head -1) ready"
