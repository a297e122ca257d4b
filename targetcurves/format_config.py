"""The formatter's settings: `[tool.targetcurves.format]` in pyproject.toml, `[format]` in a
targetcurves.toml (as ruff has `[tool.ruff.format]` and `[format]` in ruff.toml).

Which file governs a folder is the linter's business (targetcurves/lint/config.py: the closest
configuration file upward); this module reads the format section of that file:

    [tool.targetcurves.format]
    indent = "tab"        # or a number of spaces: indent = 4
    line-length = 100
"""

from __future__ import annotations

import difflib
import tomllib
from pathlib import Path

from .format import FormatOptions

SETTINGS = ("indent", "line-length")


class FormatConfigError(ValueError):
    """A format setting that cannot be used; the message names the file and the setting."""


def format_options(values: dict, source: str, base: FormatOptions = FormatOptions()) -> FormatOptions:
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
            raise FormatConfigError(f"{where}unknown format setting `{key}`{hint}; the settings are `indent` and `line-length`")
    return FormatOptions(indent=indent, line_length=line_length)


def _indent(value, where: str) -> str:
    if value in ("tab", "\t"):
        return "\t"
    if type(value) is int and 1 <= value <= 16:
        return " " * value
    if isinstance(value, str) and 1 <= len(value) <= 16 and not value.strip(" "):
        return value
    raise FormatConfigError(f'{where}`indent` must be "tab" or a number of spaces from 1 to 16, not {value!r}')


def read_format_section(path: str | Path) -> dict:
    """The format section of a configuration file ({} when it has none)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise FormatConfigError(f"{path}: cannot read the configuration: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise FormatConfigError(f"{path}: the configuration is not UTF-8 ({error.reason} at byte {error.start})") from None
    except tomllib.TOMLDecodeError as error:
        raise FormatConfigError(f"{path}: invalid TOML: {error}") from None
    if path.name == "pyproject.toml":
        data = data.get("tool", {}).get("targetcurves", {})
        name = "[tool.targetcurves.format]"
    else:
        name = "[format]"
    section = data.get("format", {}) if isinstance(data, dict) else {}
    if not isinstance(section, dict):
        raise FormatConfigError(f"{path}: `{name[1:-1]}` must be a table")
    return section


class FormatConfig:
    """The options for each configuration file (None: no file), read once each, with the
    command line's settings over them."""

    def __init__(self, overrides: dict | None = None):
        self.overrides = dict(overrides or {})
        format_options(self.overrides, "the command line")  # refuse bad options at once
        self._cache: dict[str | None, FormatOptions] = {}

    def options(self, config: str | None) -> FormatOptions:
        found = self._cache.get(config)
        if found is None:
            base = FormatOptions()
            if config is not None:
                base = format_options(read_format_section(config), config)
            found = self._cache[config] = format_options(self.overrides, "the command line", base)
        return found
