"""The lint engine: configuration, file discovery, suppression comments, cache, parallel runs,
fixes and output formats. The rules themselves live in `targetcurves.rules`.

    from targetcurves.lint import LintOptions, lint_paths
    report = lint_paths(["assets/"], LintOptions(fix=True))
    for finding in report.findings: ...

Modules: `config` (settings files), `files` (which files), `engine` (one file), `noqa`
(suppression), `fixes` (--fix), `cache`, `parallel`, `runner` (many files), `output` (formats).
"""

from __future__ import annotations

from .config import ConfigError
from .findings import Finding
from .runner import LintOptions, LintReport, lint_paths

__all__ = ["ConfigError", "Finding", "LintOptions", "LintReport", "lint_paths"]
