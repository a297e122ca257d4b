# The project's own development checks (`pre-commit install`, then they run on each commit).
# Local hooks: they use the tools installed with the `dev` extra, at the versions pyproject.toml
# configures, so that pre-commit, .ci/checks.sh and an editor agree.
# (For the hooks targetcurves offers to asset repositories, see .pre-commit-hooks.yaml.)
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: python -m ruff check --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: python -m ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy
        entry: python -m mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
      - id: import-linter
        name: import-linter (the layers)
        entry: lint-imports
        language: system
        types_or: [python, toml]
        pass_filenames: false
      - id: rule-pages
        name: docs/rules/ current
        entry: python -m targetcurves.catalogue --check
        language: system
        files: ^(targetcurves|converters)/.*\.py$|^docs/rules/
        pass_filenames: false
