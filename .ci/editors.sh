#!/bin/sh
# CI step for tests/test_editors.py: the editors whose set-ups docs/editors.md gives and the test
# runs against the language server (Neovim headless, Emacs batch with eglot). Debian/Ubuntu apt.
# Idempotent: installs only what is missing. Says clearly when it cannot install (no apt, no
# root); the tests then skip, or fail under CI=true.
set -eu
missing=""
command -v nvim >/dev/null 2>&1 || missing="$missing neovim"
if ! command -v emacs >/dev/null 2>&1; then
    missing="$missing emacs-nox elpa-eglot"
elif ! emacs --batch --eval "(require 'eglot)" >/dev/null 2>&1; then
    missing="$missing elpa-eglot"  # Emacs 29 has it built in; 28 needs the package
fi
if [ -z "$missing" ]; then
    echo ".ci/editors.sh: neovim, emacs and eglot are installed"
    exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo ".ci/editors.sh: cannot install$missing: no apt-get here (tests/test_editors.py will skip, or fail under CI=true)" >&2
    exit 1
fi
sudo=""
if [ "$(id -u)" != "0" ]; then
    if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
        echo ".ci/editors.sh: cannot install$missing: not root and no sudo" >&2
        exit 1
    fi
fi
echo ".ci/editors.sh: installing$missing"
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing
