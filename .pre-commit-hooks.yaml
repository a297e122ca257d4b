# Hooks for pre-commit (https://pre-commit.com); the user's snippet is in docs/lint.md.
# --force-exclude: pre-commit names every staged file, and the `exclude` settings of the
# project's configuration must still apply to them.
- id: targetcurves-lint
  name: targetcurves lint
  description: Lint the curves of Targetware configuration files.
  entry: targetcurves lint --force-exclude
  language: python
  files: \.(graphics|particles|curves?)$
  require_serial: false
  minimum_pre_commit_version: "3.0.0"

- id: targetcurves-fix
  name: targetcurves lint --fix
  description: Apply the safe fixes of targetcurves lint, and report what remains.
  entry: targetcurves lint --fix --force-exclude
  language: python
  files: \.(graphics|particles|curves?)$
  require_serial: false
  minimum_pre_commit_version: "3.0.0"

- id: targetcurves-format
  name: targetcurves format
  description: Rewrite Targetware configuration files in the canonical style.
  entry: targetcurves format --force-exclude
  language: python
  files: \.(graphics|particles|curves?)$
  require_serial: false
  minimum_pre_commit_version: "3.0.0"
