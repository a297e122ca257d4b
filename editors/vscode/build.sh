#!/bin/sh
# Build the VS Code extension: install the npm dependencies exactly as locked, run the grammar's
# snapshot tests, and package targetcurves.vsix (install it with
# `code --install-extension editors/vscode/targetcurves.vsix`).
set -eu
cd "$(dirname "$0")"
if ! command -v npm >/dev/null 2>&1; then
    echo "build.sh: npm is not installed: cannot build the VS Code extension (install Node.js 18 or later)" >&2
    exit 3
fi
echo "build.sh: npm ci (node $(node --version), npm $(npm --version))"
npm ci --no-audit --no-fund
echo "build.sh: grammar snapshot tests"
npm test
echo "build.sh: packaging"
npm run package
echo "build.sh: built $(pwd)/targetcurves.vsix"
