"""The lint engine: configuration, file discovery, suppression comments, cache, parallel runs,
fixes and output formats. The rules themselves live in `targetcurves.rules`.

    from targetcurves.lint import LintOptions, lint_paths
    report = lint_paths(["assets/"], LintOptions(fix=True))
    for finding in report.findings: ...

Modules: `config` (the rule settings, over targetcurves.settings: configuration files and
which files to lint), `engine` (one file), `noqa`
(suppression), `fixes` (--fix), `cache`, `parallel`, `runner` (many files), `output` (formats).
"""

from __future__ import annotations

import importlib

# Loaded on first use: importing the package should not pay for the runner and the rules.
# (`targetcurves format` does not import the linter at all: its settings are targetcurves.settings.)
_EXPORTS = {
    "ConfigError": "config",
    "Finding": "findings",
    "LintOptions": "runner",
    "LintReport": "runner",
    "lint_paths": "runner",
    "lint_stdin": "runner",
}


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'targetcurves.lint' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


__all__ = ["ConfigError", "Finding", "LintOptions", "LintReport", "lint_paths", "lint_stdin"]
