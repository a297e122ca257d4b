# A GitHub Action that lints Targetware curves with targetcurves (docs/lint.md, "CI").
#
#   - uses: actions/checkout@v4
#   - uses: OWNER/targetcurves@v0.1.0        # where your copy of targetcurves lives
#     with:
#       paths: assets/
#
# Findings appear as annotations on the pull request (`--output-format github`). For GitHub
# code scanning, set `sarif-file` and upload it (see the README's "GitHub Action" section).
name: targetcurves lint
description: Lint the curves of Targetware configuration files (annotations on the pull request)
branding:
  icon: activity
  color: blue
inputs:
  paths:
    description: Files and folders to lint, separated by spaces
    required: false
    default: "."
  args:
    description: More options for `targetcurves lint` (for example `--select TC1 --exit-zero`)
    required: false
    default: ""
  python-version:
    description: The Python to install targetcurves with
    required: false
    default: "3.11"
  sarif-file:
    description: Also write the findings as SARIF to this file (for github/codeql-action/upload-sarif)
    required: false
    default: ""
runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}
    - name: Install targetcurves
      shell: bash
      run: python -m pip install "${{ github.action_path }}"
    - name: Write SARIF
      if: ${{ inputs.sarif-file != '' }}
      shell: bash
      run: targetcurves lint --output-format sarif --output-file "${{ inputs.sarif-file }}" --exit-zero ${{ inputs.args }} ${{ inputs.paths }}
    - name: Lint
      shell: bash
      run: targetcurves lint --output-format github ${{ inputs.args }} ${{ inputs.paths }}
