#!/bin/sh
# CI step for the VS Code extension (editors/vscode): npm ci from the committed package-lock.json,
# the TextMate grammar's snapshot tests (vscode-tmgrammar-test), and the .vsix (@vscode/vsce).
# Idempotent. Without npm it says so and exits 0 unless CI=true (then 1: CI must not pass
# silently without the extension's checks).
set -eu
here="$(cd "$(dirname "$0")/.." && pwd)"
if ! command -v npm >/dev/null 2>&1; then
    echo ".ci/vscode.sh: npm is not installed: the VS Code extension's grammar tests and .vsix were NOT built" >&2
    if [ "${CI:-}" = "true" ]; then exit 1; fi
    exit 0
fi
echo ".ci/vscode.sh: building editors/vscode"
"$here/editors/vscode/build.sh"
