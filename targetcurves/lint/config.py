"""The linter's own settings, over the project's configuration (targetcurves/settings/):
rule selection (`select`, `extend-select`, `ignore`), `severity` and `per-file-ignores`,
checked against the rules and resolved as ruff resolves them (see registry.resolve_selection).
Which file governs which folder, `extend`, files and excludes are settings/project.py's.
"""

from __future__ import annotations

import functools
import json
import os
from pathlib import Path
from typing import Any

from ..core.didyoumean import suggest_code
from ..core.digest import digest
from ..settings.project import (
    ConfigError,
    Options,
    ProjectSettings,
    build_settings,
    check_options,
)
from ..settings.project import ConfigResolver as ProjectResolver
from . import registry

__all__ = ["ConfigError", "ConfigResolver", "Options", "Settings", "build_settings", "shown_settings"]

_SELECTOR_SETTINGS = ("select", "extend-select", "ignore")


def check_lint_options(values: dict[str, Any], source: str, section: str) -> Options:
    """The project's checks, then the rule settings' selectors and severities."""
    options = check_options(values, source, section)
    where = f"{source}: " if source else ""
    for key in _SELECTOR_SETTINGS:
        for selector in values.get(key, ()):
            _check_selector(selector, f"{where}`{key}` in {section}")
    for key in ("per-file-ignores", "extend-per-file-ignores"):
        for pattern, codes in values.get(key, {}).items():
            for selector in codes:
                _check_selector(selector, f"{where}`{key}` ({pattern!r}) in {section}")
    for rule, level in values.get("severity", {}).items():
        if level not in registry.SEVERITIES:
            raise ConfigError(f'{where}severity of `{rule}` in {section} must be "error" or "warning", not {level!r}')
        _check_selector(rule, f"{where}`severity` in {section}")
    return options


def _check_selector(selector: str, where: str) -> None:
    try:
        registry.expand(selector)
    except KeyError:
        rules = registry.rules()
        suggestion = suggest_code(selector, list(rules), [r.name for r in rules.values()])
        hint = f" (did you mean `{suggestion}`?)" if suggestion else ""
        raise ConfigError(f"{where}: unknown rule or prefix `{selector}`{hint}") from None


class Settings(ProjectSettings):
    """The project's settings for one configuration, with the rules they enable (resolved
    against the rules only when a lint asks)."""

    @functools.cached_property
    def enabled(self) -> frozenset[str]:
        return registry.resolve_selection([registry.SelectionLayer(*layer) for layer in self.rule_settings[0]])

    @functools.cached_property
    def severity(self) -> dict[str, str]:
        return registry.resolve_severities(self.rule_settings[1])

    @functools.cached_property
    def per_file_ignores(self) -> tuple[tuple[str, frozenset[str]], ...]:
        resolved = []
        for pattern, codes in self.rule_settings[2].items():
            expanded: set[str] = set()
            for selector in codes:
                expanded |= registry.expand(selector)[1]
            resolved.append((pattern, frozenset(expanded)))
        return tuple(resolved)

    def enabled_for(self, path: str) -> frozenset[str]:
        """The codes enabled for a file, after per-file-ignores (matched to its path relative
        to the configuration's folder, or to its name; `!glob` matches the files that don't)."""
        key = ("enabled", path)
        found = self._memo.get(key)
        if found is None:
            found = self.enabled
            if self.per_file_ignores:
                parts, inside = self.relative_parts(path)
                for pattern, codes in self.per_file_ignores:
                    negated = pattern.startswith("!")
                    hit = self.globs(pattern[1:] if negated else pattern).matches_path(parts, inside)
                    if hit != negated:
                        found = found - (codes - registry.ALWAYS_ON)
            self._memo[key] = found
        return found

    @property
    def fingerprint(self) -> str:
        """What a cached result depends on, as a digest."""
        found = self._memo.get("fingerprint")
        if found is None:
            found = self._memo["fingerprint"] = self._digest()
        return found

    def _digest(self) -> str:
        data = [
            sorted(self.enabled),
            sorted(self.severity.items()),
            [[p, sorted(c)] for p, c in self.per_file_ignores],
            list(self.include_roots),
            self.allow_outside_roots,
            str(self.base),
            # the declarations' findings name their file relative to the current folder
            [repr(table) for table in self.curves] + ([os.getcwd()] if self.curves else []),
        ]
        return digest(json.dumps(data).encode())


class ConfigResolver(ProjectResolver):
    """The project's resolver, building the linter's Settings and checking rule settings."""

    settings_class = Settings

    def check(self, values: dict[str, Any], source: str, section: str) -> Options:
        return check_lint_options(values, source, section)

    def for_folder(self, folder: str | Path) -> Settings:
        return super().for_folder(folder)  # type: ignore[return-value]  # settings_class

    def for_file(self, path: str | Path) -> Settings:
        return super().for_file(path)  # type: ignore[return-value]

    @property
    def root(self) -> Settings:
        return super().root  # type: ignore[return-value]


def shown_settings(settings: Settings) -> list[tuple[str, object, str]]:
    """(setting, value as resolved, where it comes from) for `--show-settings`."""
    rows: list[tuple[str, object, str]] = [
        ("configuration", settings.config, "found upward" if settings.config else "none found"),
        ("extends", list(settings.chain[:-1]) if settings.config else [], "extend"),
        ("base", str(settings.base), "the configuration's folder" if settings.config else "the current folder"),
    ]

    def origin(*keys: str) -> str:
        found = [settings.origins[k] for k in keys if k in settings.origins]
        return found[-1] if found else "default"

    rows += [
        ("select", sorted(settings.enabled), origin("select", "extend-select", "ignore")),
        ("severity", dict(sorted(settings.severity.items())), origin("severity")),
        (
            "per-file-ignores",
            {p: sorted(c) for p, c in settings.per_file_ignores},
            origin("per-file-ignores", "extend-per-file-ignores"),
        ),
        ("include", list(settings.include), origin("include", "extend-include")),
        ("exclude", list(settings.exclude), origin("exclude", "extend-exclude")),
        ("include-roots", list(settings.include_roots), origin("include-roots")),
        ("allow-outside-roots", settings.allow_outside_roots, origin("allow-outside-roots")),
        ("respect-gitignore", settings.respect_gitignore, origin("respect-gitignore")),
        ("force-exclude", settings.force_exclude, origin("force-exclude")),
        ("output-format", settings.output_format or "full", origin("output-format")),
        ("cache-dir", settings.cache_dir, origin("cache-dir")),
        ("docs-url", settings.docs_url, origin("docs-url")),
        ("curves", {t.pattern: t.where for t in settings.curves}, origin("curves")),
    ]
    return rows
