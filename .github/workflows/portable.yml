# Windows and macOS, where most modders and artists work (README, "Where it is tested"). For
# forks on GitHub: the project's own CI (.ci/run) runs on Linux, where this file cannot run.
# The main commands run on examples/ from an installed wheel, then the tests that need no
# outside tool (Blender, Neovim, Emacs and old usd-core are Linux-only in .ci/prepare).
name: portable

on:
  push:
  pull_request:
  workflow_dispatch:

jobs:
  commands-and-tests:
    strategy:
      fail-fast: false
      matrix:
        os: [windows-latest, macos-latest]
        python: ["3.11", "3.13"]
    runs-on: ${{ matrix.os }}
    defaults:
      run:
        shell: bash
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - name: install (the test, lsp and usd extras)
        run: python -m pip install -e '.[test,lsp,usd]'
      - name: the main commands on examples/
        run: |
          set -x
          targetcurves lint examples/ --no-cache
          targetcurves lint examples/                      # writes, then reads, the cache
          targetcurves lint examples/
          cp -r examples "$RUNNER_TEMP/fixme"
          targetcurves lint --fix "$RUNNER_TEMP/fixme" || test $? -eq 1
          targetcurves format "$RUNNER_TEMP/fixme"
          targetcurves format --check "$RUNNER_TEMP/fixme"
          targetcurves curves examples/aircraft.graphics
          targetcurves eval examples/aircraft.graphics --curve parts.1.rotation --at 0.05 0.25
          targetcurves convert examples/aircraft.graphics --to json -o "$RUNNER_TEMP/aircraft.json"
          targetcurves convert examples/aircraft.graphics --to usda -o "$RUNNER_TEMP/aircraft.usda"
          targetcurves server --check
      - name: the tests that need no outside tool
        env:
          CI: ""  # tests/oracle.py: skip (with the reason) what needs Blender, Neovim, Emacs
        run: >
          python -m pytest -q -p no:cacheprovider
          tests/test_portable.py tests/test_reading.py tests/test_fileio.py tests/test_lint_cli.py
          tests/test_lint_cache.py tests/test_format_cli.py tests/test_curve.py tests/test_parser.py
          tests/test_server_robustness.py
