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
  only-changed:
    description: >-
      On a pull request, lint only the files it changed and the files that include them
      (`--changed-since` the merge base; check out with `fetch-depth: 0`); every file on other events
    required: false
    default: "true"
  cache:
    description: Keep the lint cache (.targetcurves_cache) between runs with actions/cache
    required: false
    default: "true"
runs:
  using: composite
  steps:
    - uses: actions/setup-python@v5
      with:
        python-version: ${{ inputs.python-version }}
    - name: Install targetcurves
      shell: bash
      run: python -m pip install "${{ github.action_path }}"
    - name: Restore the lint cache
      if: ${{ inputs.cache == 'true' }}
      uses: actions/cache@v4
      with:
        path: .targetcurves_cache
        key: targetcurves-lint-${{ runner.os }}-${{ github.sha }}
        restore-keys: targetcurves-lint-${{ runner.os }}-
    - name: Choose the files
      id: changed
      shell: bash
      env:
        BASE_REF: ${{ github.base_ref }}
        ONLY_CHANGED: ${{ inputs.only-changed }}
      run: |
        # On a pull request: the files changed since the merge base with its target branch.
        # Elsewhere (the default branch, a tag): every file.
        selection=""
        if [ "$ONLY_CHANGED" = "true" ] && [ -n "$BASE_REF" ]; then
          git fetch --quiet --no-tags origin "$BASE_REF" || true
          if base=$(git merge-base "origin/$BASE_REF" HEAD 2>/dev/null); then
            selection="--changed-since $base"
          else
            echo "targetcurves: no merge base with origin/$BASE_REF (check out with fetch-depth: 0); linting every file"
          fi
        fi
        echo "selection=$selection" >> "$GITHUB_OUTPUT"
    - name: Write SARIF
      if: ${{ inputs.sarif-file != '' }}
      shell: bash
      run: targetcurves lint --output-format sarif --output-file "${{ inputs.sarif-file }}" --exit-zero ${{ steps.changed.outputs.selection }} ${{ inputs.args }} ${{ inputs.paths }}
    - name: Lint
      shell: bash
      run: targetcurves lint --output-format github ${{ steps.changed.outputs.selection }} ${{ inputs.args }} ${{ inputs.paths }}
