#!/usr/bin/env bash
# The checks of the project's own code, as configured in pyproject.toml: ruff (lint and format),
# mypy (strict on the data layer), import-linter (the layers of docs/architecture.md), and the
# generated rule pages. Prints each command; stops at the first that fails.
set -euo pipefail
cd "$(dirname "$0")/.."
python3=${PYTHON:-python3}

run() {
  echo "+ $*"
  "$@"
}

for tool in ruff mypy importlinter; do
  if ! "$python3" -c "import $tool" 2>/dev/null; then
    echo "checks.sh: $tool is not installed for $python3 (pip install ruff mypy import-linter)" >&2
    exit 2
  fi
done

run "$python3" -m ruff check .
run "$python3" -m ruff format --check .
run "$python3" -m mypy
run "$python3" -c "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"
run "$python3" -m targetcurves.catalogue --check
echo "checks.sh: all checks passed"
