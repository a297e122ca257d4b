"""The formatter's settings: `[tool.targetcurves.format]` in pyproject.toml, `[format]` in a
targetcurves.toml (as ruff has `[tool.ruff.format]` and `[format]` in ruff.toml).

Which file governs a folder, and reading it, is settings/project.py's (the closest
configuration file upward, `extend`); this module checks its format section:

    [tool.targetcurves.format]
    indent = "tab"        # or a number of spaces: indent = 4
    line-length = 100
"""

from __future__ import annotations

import difflib
from pathlib import Path

from ..rewrite.format import DEFAULT_OPTIONS, FormatOptions

SETTINGS = ("indent", "line-length")
#: each setting's JSON Schema, with what it means (`targetcurves config-schema`): what
#: `format_options` below accepts
SCHEMAS: dict[str, dict] = {
    "indent": {
        "description": 'The indentation: "tab", or a number of spaces from 1 to 16.',
        "anyOf": [
            {"enum": ["tab", "\t"]},
            {"type": "integer", "minimum": 1, "maximum": 16},
            {"type": "string", "pattern": "^ {1,16}$"},
        ],
        "default": "tab",
    },
    "line-length": {
        "description": "The longest line the formatter writes on one line, from 1 to 1000.",
        "type": "integer",
        "minimum": 1,
        "maximum": 1000,
        "default": DEFAULT_OPTIONS.line_length,
    },
}


class FormatConfigError(ValueError):
    """A format setting that cannot be used; the message names the file and the setting."""


def format_options(values: dict, source: str, base: FormatOptions = DEFAULT_OPTIONS) -> FormatOptions:
    """`base` with the settings of one format section (kebab-case keys) applied; `source`
    names where they come from, for messages."""
    where = f"{source}: " if source else ""
    indent, line_length = base.indent, base.line_length
    for key, value in values.items():
        if key == "indent":
            indent = _indent(value, where)
        elif key == "line-length":
            if type(value) is not int or not 1 <= value <= 1000:
                raise FormatConfigError(f"{where}`line-length` must be an integer from 1 to 1000, not {value!r}")
            line_length = value
        else:
            match = difflib.get_close_matches(key.replace("_", "-"), SETTINGS, n=1, cutoff=0.6)
            hint = f" (did you mean `{match[0]}`?)" if match else ""
            raise FormatConfigError(
                f"{where}unknown format setting `{key}`{hint}; the settings are `indent` and `line-length`"
            )
    return FormatOptions(indent=indent, line_length=line_length)


def _indent(value, where: str) -> str:
    if value in ("tab", "\t"):
        return "\t"
    if type(value) is int and 1 <= value <= 16:
        return " " * value
    if isinstance(value, str) and 1 <= len(value) <= 16 and not value.strip(" "):
        return value
    raise FormatConfigError(f'{where}`indent` must be "tab" or a number of spaces from 1 to 16, not {value!r}')


class FormatConfig:
    """The format options for each file: the format sections of the configuration file the
    project's resolver finds for it and of the files it extends (read once each), with the
    command line's settings over them."""

    def __init__(self, resolver, overrides: dict | None = None):
        self.resolver = resolver
        self.overrides = dict(overrides or {})
        format_options(self.overrides, "the command line")  # refuse bad options at once
        self._cache: dict[str | None, FormatOptions] = {}

    def for_file(self, path: str | Path) -> FormatOptions:
        config = self.resolver.for_file(path).config
        found = self._cache.get(config)
        if found is None:
            base = DEFAULT_OPTIONS
            if config is not None:
                # the extended files' sections first, then the file's own (`extend`)
                for options, _folder in self.resolver.chain(Path(config)):
                    source = options.source
                    section = options.get("format", {})
                    name = "[tool.targetcurves.format]" if Path(source).name == "pyproject.toml" else "[format]"
                    if not isinstance(section, dict):
                        raise FormatConfigError(f"{source}: `{name[1:-1]}` must be a table")
                    base = format_options(section, f"{source}: {name}", base)
            found = self._cache[config] = format_options(self.overrides, "the command line", base)
        return found
