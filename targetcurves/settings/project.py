"""The project's configuration, shared by `lint` and `format`: `[tool.targetcurves]` in
pyproject.toml, or a targetcurves.toml; which file governs which folder; the settings both
commands read (files, excludes, include roots, output and cache settings). The lint-specific
part (rule selection, severities, per-file-ignores resolved against the rules) is
targetcurves/lint/config.py, the formatter's section targetcurves/settings/format.py.

Found like ruff finds its own: for each linted file, the closest configuration file in its
folder or above wins (in one folder, targetcurves.toml before pyproject.toml; a pyproject.toml
without `[tool.targetcurves]` does not count). Relative paths and globs in a file are relative
to its folder. `--config PATH` uses one file for everything, its paths relative to the current
folder (as ruff does); `--isolated` reads no file. Options given on the command line form a
layer over the file's.

`extend = "../base.toml"` (ruff's semantics): the extended file's settings first, then the
file's own over them; each file's relative paths and globs stay relative to its own folder; an
extended file may extend another; a cycle is a configuration error.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ..core.reading import NOT_REGULAR, read_text, why
from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from ..core.source import DecodeError
from .curves import CurveDeclarations, DeclarationError, read_declarations
from .globs import GlobSet, glob_problem

CONFIG_NAMES = ("targetcurves.toml", "pyproject.toml")
DEFAULT_INCLUDE = ("*.graphics", "*.particles", "*.curve", "*.curves")
#: As ruff's: folders of tools and environments, never assets.
DEFAULT_EXCLUDE = (
    ".bzr",
    ".direnv",
    ".eggs",
    ".git",
    ".git-rewrite",
    ".hg",
    ".mypy_cache",
    ".nox",
    ".pytest_cache",
    ".ruff_cache",
    ".svn",
    ".targetcurves_cache",
    ".tox",
    ".venv",
    ".vscode",
    "__pycache__",
    "__pypackages__",
    "_build",
    "buck-out",
    "build",
    "dist",
    "node_modules",
    "site-packages",
    "venv",
)
OUTPUT_FORMATS = ("full", "concise", "json", "sarif", "github", "gitlab", "junit", "rdjson", "pylint")

_LISTS = (
    "select",
    "extend-select",
    "ignore",
    "include",
    "extend-include",
    "exclude",
    "extend-exclude",
    "include-roots",
)
_TABLES = ("per-file-ignores", "extend-per-file-ignores", "severity")
_BOOLS = ("allow-outside-roots", "respect-gitignore", "force-exclude")
_STRINGS = ("output-format", "cache-dir", "docs-url", "extend")
_GLOB_LISTS = ("include", "extend-include", "exclude", "extend-exclude")
#: the formatter's section, `[tool.targetcurves.format]` (targetcurves/settings/format.py checks it)
_SECTIONS = ("format",)
#: what the curves mean, `[tool.targetcurves.curves."pattern"]` (targetcurves/settings/curves.py)
_DECLARATIONS = ("curves",)
SETTINGS = _LISTS + _TABLES + _BOOLS + _STRINGS + _SECTIONS + _DECLARATIONS
#: what each setting means: the JSON Schema's descriptions (`targetcurves config-schema`,
#: lint/schema.py) and docs/lint.md#configuration's table say the same
DESCRIPTIONS = {
    "select": "The rules to enable (codes, kebab-case names, prefixes such as TC1, or ALL); replaces the default, ALL.",
    "extend-select": "More rules to enable, on top of `select`.",
    "ignore": "Rules to disable.",
    "include": "The globs of the files a folder search finds.",
    "extend-include": "Globs added to `include`.",
    "exclude": "Globs of files and folders not to search; replaces the default (tool folders such as .git, .venv, build).",
    "extend-exclude": "Globs added to `exclude`.",
    "include-roots": 'Folders where `include "..."` looks after the including file\'s folder.',
    "per-file-ignores": "Rules to disable in the files matching each glob (`!glob`: the files that do not match).",
    "extend-per-file-ignores": "Added to `per-file-ignores`.",
    "severity": 'The severity of rules, "error" or "warning", by selector (the more specific selector wins).',
    "allow-outside-roots": "Allow includes outside the project root and the include roots.",
    "respect-gitignore": "Skip what .gitignore ignores when searching folders.",
    "force-exclude": "Apply `exclude` to files named on the command line too.",
    "output-format": "The default of --output-format.",
    "cache-dir": "Where the lint cache lives (default: .targetcurves_cache at the project root).",
    "docs-url": "The base URL of the rule pages (`{code}` in it is replaced by the code).",
    "extend": "A configuration file whose settings come first, this file's over them.",
    "format": "The formatter's settings (targetcurves format).",
    "curves": "What the curves mean, by a pattern over dotted curve paths: lint checks them, convert and the editor use them (docs/schema.md).",
}
DEFAULTS = {
    "select": ["ALL"],
    "include": list(DEFAULT_INCLUDE),
    "exclude": list(DEFAULT_EXCLUDE),
    "allow-outside-roots": False,
    "respect-gitignore": True,
    "force-exclude": False,
    "output-format": "full",
}


class ConfigError(Exception):
    """A configuration that cannot be used; the message names the file and the setting."""


class Options(FrozenRecord):
    """Settings as written (kebab-case keys), checked, from one source."""

    __slots__ = ("values", "source", "curves")
    values: dict
    source: str  # the file, or "the command line"
    #: the `curves` setting, read (settings/curves.py)
    curves: CurveDeclarations

    def __init__(self, values: dict, source: str, curves: CurveDeclarations | None = None) -> None:
        _set(self, "values", values)
        _set(self, "source", source)
        _set(self, "curves", CurveDeclarations() if curves is None else curves)

    def get(self, key, default=None):
        return self.values.get(key, default)


def _close(word: str, choices) -> str:
    import difflib

    match = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean `{match[0]}`?)" if match else ""


def check_options(values: dict, source: str, section: str) -> Options:
    """Check names and types of settings; raise ConfigError naming the file and setting."""
    where = f"{source}: " if source else ""
    _refuse_nul(values, where, section)
    for key, value in values.items():
        if key == "format" and source and isinstance(value, dict):
            continue  # the formatter's section: checked by targetcurves.settings.format
        if key not in SETTINGS:
            hint = _close(key.replace("_", "-"), SETTINGS)
            raise ConfigError(f"{where}unknown setting `{key}` in {section}{hint}")
        if key in _LISTS:
            if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
                raise ConfigError(f"{where}`{key}` in {section} must be a list of strings")
        elif key in _BOOLS:
            if not isinstance(value, bool):
                raise ConfigError(f"{where}`{key}` in {section} must be true or false")
        elif key in _STRINGS:
            if not isinstance(value, str):
                raise ConfigError(f"{where}`{key}` in {section} must be a string")
        elif key == "format":
            _check_format_section(value, where, section)
        elif key == "curves":
            pass  # read below, once the names and types of the others are known
        elif key == "severity":  # its values are the linter's to check (lint/config.py)
            if not isinstance(value, dict):
                raise ConfigError(f'{where}`severity` in {section} must be a table of rule = "error" or "warning"')
        else:  # per-file-ignores
            if not (
                isinstance(value, dict)
                and all(isinstance(v, list) and all(isinstance(c, str) for c in v) for v in value.values())
            ):
                raise ConfigError(f"{where}`{key}` in {section} must be a table of glob = [codes]")
    for key in _GLOB_LISTS:
        for pattern in values.get(key, ()):
            _check_glob(pattern, f"{where}`{key}` in {section}")
    for key in ("per-file-ignores", "extend-per-file-ignores"):
        for pattern in values.get(key, {}):
            _check_glob(pattern[1:] if pattern.startswith("!") else pattern, f"{where}`{key}` in {section}")
    if "extend" in values and not source:
        raise ConfigError("`extend` names a file to extend: it belongs in a configuration file")
    if "output-format" in values and values["output-format"] not in OUTPUT_FORMATS:
        raise ConfigError(
            f"{where}`output-format` in {section} must be one of {', '.join(OUTPUT_FORMATS)}, not {values['output-format']!r}"
        )
    curves = CurveDeclarations()
    if "curves" in values:
        prefix = ("tool", "targetcurves") if section == "[tool.targetcurves]" else ()
        try:
            curves = read_declarations(values["curves"], source, section, prefix)
        except DeclarationError as error:
            raise ConfigError(f"{where}{error}") from None
    return Options(dict(values), source, curves)


def _refuse_nul(value, where: str, section: str, key: str | None = None) -> None:
    """A NUL byte cannot be in a path or a glob (the system's calls stop at it)."""
    if isinstance(value, str):
        if "\0" in value:
            raise ConfigError(f"{where}`{key}` in {section} holds a NUL byte")
    elif isinstance(value, dict):
        for name, item in value.items():
            _refuse_nul(name, where, section, key or name)
            _refuse_nul(item, where, section, key or name)
    elif isinstance(value, list):
        for item in value:
            _refuse_nul(item, where, section, key)


def _check_glob(pattern: str, where: str) -> None:
    problem = glob_problem(pattern)
    if problem is not None:
        raise ConfigError(f"{where}: invalid glob {pattern!r}: {problem}")


def parse_override(text: str) -> dict:
    """A `--config KEY=VALUE` setting, in TOML as in a configuration file (ruff's syntax):
    `select = ["TC1"]`, `docs-url = "https://..."`, `format.line-length = 100`."""
    import tomllib

    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(
            f"--config {text!r}: neither a configuration file nor a setting in TOML (`key = value`): {error}"
        ) from None
    return data


def _check_format_section(value, where: str, section: str) -> None:
    # What is inside is the formatter's to check (targetcurves format names the file and the
    # setting too); importing it here would cost every lint run the formatter's start-up.
    if not isinstance(value, dict):
        raise ConfigError(f"{where}`format` in {section} must be a table")


def _not_a_file(path: Path) -> str:
    """Why `path` is no configuration file, in words: it does not exist, is a folder, or is
    something that is not a regular file (a FIFO, socket or device, never read)."""
    try:
        status = os.stat(path)
    except OSError:
        return "does not exist"
    if stat.S_ISDIR(status.st_mode):
        return "is a folder, not a file"
    return f"is {NOT_REGULAR}"


def read_config_file(path: Path, check=check_options) -> Options | None:
    """The settings of a configuration file, checked by `check`; None for a pyproject.toml
    without our section."""
    import tomllib

    try:
        data = tomllib.loads(read_text(path))
    except OSError as error:
        raise ConfigError(f"{path}: cannot read the configuration: {why(error)}") from None
    except DecodeError as error:
        raise ConfigError(f"{path}: the configuration is not text: {error.message}") from None
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: invalid TOML: {error}") from None
    if path.name == "pyproject.toml":
        tool = data.get("tool", {})
        if not isinstance(tool, dict) or "targetcurves" not in tool:
            return None
        section = tool["targetcurves"]
        if not isinstance(section, dict):
            raise ConfigError(f"{path}: `tool.targetcurves` must be a table")
        return check(section, str(path), "[tool.targetcurves]")
    return check(data, str(path), "the file")


class ProjectSettings:
    """What governs the files under one configuration, for every command: where paths are
    relative to, which files, includes, output and cache. (The linter's own settings:
    lint.config.Settings, built from `rule_settings`.) Equal only to itself. A plain class,
    not a dataclass (docs/lint.md#start-up-time)."""

    config: str | None
    #: relative paths and globs resolve against this folder
    base: Path
    #: (selection layers as (select, extend-select, ignore), severity selectors,
    #: per-file-ignores) as written: the linter resolves them against the rules
    rule_settings: tuple
    include: tuple[str, ...]
    exclude: tuple[str, ...]
    include_roots: tuple[str, ...]
    allow_outside_roots: bool
    respect_gitignore: bool
    force_exclude: bool
    output_format: str | None
    cache_dir: str | None
    docs_url: str | None
    #: what the curves mean (`[tool.targetcurves.curves."pattern"]`): `curves.for_path(path)`
    curves: CurveDeclarations
    #: setting -> where its value comes from (a file, "extended from ...", the command line)
    origins: dict[str, str]
    #: the configuration files read for these settings, extended ones first
    chain: tuple[str, ...]

    def __init__(
        self,
        config: str | None,
        base: Path,
        rule_settings: tuple,
        include: tuple[str, ...],
        exclude: tuple[str, ...],
        include_roots: tuple[str, ...],
        allow_outside_roots: bool,
        respect_gitignore: bool,
        force_exclude: bool,
        output_format: str | None = None,
        cache_dir: str | None = None,
        docs_url: str | None = None,
        curves: CurveDeclarations | None = None,
        origins: dict[str, str] | None = None,
        chain: tuple[str, ...] = (),
    ) -> None:
        self.config = config
        self.base = base
        self.rule_settings = rule_settings
        self.include = include
        self.exclude = exclude
        self.include_roots = include_roots
        self.allow_outside_roots = allow_outside_roots
        self.respect_gitignore = respect_gitignore
        self.force_exclude = force_exclude
        self.output_format = output_format
        self.cache_dir = cache_dir
        self.docs_url = docs_url
        self.curves = CurveDeclarations() if curves is None else curves
        self.origins = {} if origins is None else origins
        self.chain = chain
        self._memo: dict = {}
        self._globs: dict = {}

    def __getstate__(self):  # compiled globs and memos are rebuilt on the other side
        state = dict(self.__dict__)
        state["_memo"] = {}
        state["_globs"] = {}
        return state

    def globs(self, which: str) -> GlobSet:
        found = self._globs.get(which)
        if found is None:
            if which == "include":
                found = GlobSet(self.include)
            elif which == "exclude":
                found = GlobSet(self.exclude)
            else:
                found = GlobSet([which])
            self._globs[which] = found
        return found

    def relative_parts(self, path: str | Path) -> tuple[list[str], bool]:
        """(names from `base` down to path, True) or (all the names of path, False)."""
        absolute = os.path.abspath(path)
        base = str(self.base)
        relative = os.path.relpath(absolute, base) if absolute.startswith(base) else ""
        if relative and not relative.startswith(".."):
            return relative.replace(os.sep, "/").split("/"), True
        return [p for p in absolute.replace(os.sep, "/").split("/") if p], False


def build_settings(
    layers,
    base: Path,
    config: str | None,
    cli_base: Path | None = None,
    settings_class: type[ProjectSettings] = ProjectSettings,
) -> ProjectSettings:
    """Settings from layers of options, each (Options, the folder its relative paths resolve
    against), later layers over earlier ones: extended files, the file, the command line.
    (The older form, `[file options, command-line options]` with `cli_base`, still works.)"""
    if cli_base is not None:
        layers = list(zip(layers, [base, cli_base], strict=True))
    selection = []
    severity: dict[str, str] = {}
    per_file: dict[str, list[str]] = {}
    include = list(DEFAULT_INCLUDE)
    exclude = list(DEFAULT_EXCLUDE)
    include_roots: list[str] = []
    flags = {"allow-outside-roots": False, "respect-gitignore": True, "force-exclude": False}
    strings: dict[str, str | None] = {"output-format": None, "cache-dir": None, "docs-url": None}
    origins: dict[str, str] = {}
    curves = CurveDeclarations()
    for options, folder in layers:
        get = options.get
        curves = options.curves.over(curves)
        for key in options.values:
            if key != "extend":
                origins[key] = options.source or "the command line"
        selection.append(
            (
                tuple(get("select")) if get("select") is not None else None,
                tuple(get("extend-select", ())),
                tuple(get("ignore", ())),
            )
        )
        severity.update(get("severity", {}))
        if get("per-file-ignores") is not None:
            per_file = dict(get("per-file-ignores"))
        for pattern, codes in get("extend-per-file-ignores", {}).items():
            per_file[pattern] = per_file.get(pattern, []) + list(codes)
        if get("include") is not None:
            include = list(get("include"))
        include += get("extend-include", [])
        if get("exclude") is not None:
            exclude = list(get("exclude"))
        exclude += get("extend-exclude", [])
        include_roots += [str((folder / root).resolve()) for root in get("include-roots", [])]
        for key in flags:
            if get(key) is not None:
                flags[key] = get(key)
        for key in strings:
            if get(key) is not None:
                strings[key] = get(key) if key != "cache-dir" else str(folder / get(key))
    return settings_class(
        config=config,
        base=base,
        rule_settings=(selection, severity, per_file),
        include=tuple(include),
        exclude=tuple(exclude),
        include_roots=tuple(include_roots),
        allow_outside_roots=flags["allow-outside-roots"],
        respect_gitignore=flags["respect-gitignore"],
        force_exclude=flags["force-exclude"],
        output_format=strings["output-format"],
        cache_dir=strings["cache-dir"],
        docs_url=strings["docs-url"],
        curves=curves,
        origins=origins,
        chain=tuple(o.source for o, _ in layers if o.source),
    )


class ConfigResolver:
    """Which settings govern which folder: the closest configuration file, found once per
    folder; or one fixed configuration (`--config`, `--isolated`). The linter's resolver
    (lint.config) builds its own kind of settings and checks the rule settings too."""

    settings_class: type[ProjectSettings] = ProjectSettings

    def check(self, values: dict, source: str, section: str) -> Options:
        return check_options(values, source, section)

    def __init__(
        self,
        *,
        config: str | Path | None = None,
        isolated: bool = False,
        overrides: dict | None = None,
        cwd: Path | None = None,
    ):
        self.cwd = Path(os.path.abspath(cwd or os.getcwd()))
        self.overrides = self.check(dict(overrides or {}), "", "the command-line options")
        self._by_folder: dict[Path, ProjectSettings] = {}
        self._by_file: dict[Path, ProjectSettings] = {}
        self._found: dict[Path, Path | None] = {}
        self._read: dict[Path, Options | None] = {}
        self._fixed: ProjectSettings | None = None
        if isolated:
            self._fixed = self._build(Options({}, ""), self.cwd, None)
        elif config is not None:
            path = Path(config)
            if not path.is_file():
                raise ConfigError(f"{config}: the configuration file {_not_a_file(path)}")
            self._fixed = self._build_chain(path, self.cwd)

    def _build(self, options: Options, base: Path, config: str | None) -> ProjectSettings:
        return build_settings(
            [(options, base), (self.overrides, self.cwd)], base, config, settings_class=self.settings_class
        )

    def _build_chain(self, path: Path, base: Path) -> ProjectSettings:
        layers = self.chain(path)
        layers[-1] = (layers[-1][0], base)  # the file's own paths: relative to `base`
        return build_settings(
            [*layers, (self.overrides, self.cwd)], base, str(path), settings_class=self.settings_class
        )

    def chain(self, path: Path) -> list[tuple[Options, Path]]:
        """The options of a configuration file and of the files it extends, the most basic
        first, each with its own folder. Raises ConfigError for a cycle or a missing file."""
        found: list[tuple[Options, Path]] = []
        seen: list[Path] = []
        current: Path | None = path
        while current is not None:
            real = Path(os.path.realpath(current))
            if real in seen:
                names = " -> ".join(str(p) for p in [*seen, real])
                raise ConfigError(f"{current}: `extend` makes a cycle: {names}")
            seen.append(real)
            if not current.is_file():
                raise ConfigError(
                    f"{found[0][0].source if found else current}: the configuration file {current} "
                    f"{_not_a_file(current)}"
                )
            options = self.read(current)
            if options is None:  # a pyproject.toml without our section
                options = Options({}, str(current))
            found.insert(0, (options, current.parent))
            extend = options.get("extend")
            current = None
            if extend is not None:
                current = Path(os.path.expandvars(os.path.expanduser(extend)))
                if not current.is_absolute():
                    current = found[0][1] / current  # relative to the file that names it
        return found

    def find_config(self, folder: Path) -> Path | None:
        """The closest configuration file at or above `folder`."""
        chain = []
        current = folder
        result = None
        while True:
            if current in self._found:
                result = self._found[current]
                break
            chain.append(current)
            hit = self._config_in(current)
            if hit is not None:
                result = hit
                break
            if current.parent == current:
                break
            current = current.parent
        for visited in chain:
            self._found[visited] = result
        return result

    def _config_in(self, folder: Path) -> Path | None:
        for name in CONFIG_NAMES:
            candidate = folder / name
            if candidate.is_file():
                if name == "pyproject.toml" and self.read(candidate) is None:
                    continue
                return candidate
        return None

    def read(self, path: Path) -> Options | None:
        if path not in self._read:
            self._read[path] = read_config_file(path, self.check)
        return self._read[path]

    def for_folder(self, folder: str | Path) -> ProjectSettings:
        """The settings for the files in `folder`."""
        if self._fixed is not None:
            return self._fixed
        folder = Path(os.path.abspath(folder))
        settings = self._by_folder.get(folder)
        if settings is None:
            config = self.find_config(folder)
            if config is None:
                key = Path("")
                settings = self._by_file.get(key)
                if settings is None:
                    settings = self._by_file[key] = self._build(Options({}, ""), self.cwd, None)
            else:
                settings = self._by_file.get(config)
                if settings is None:
                    settings = self._by_file[config] = self._build_chain(config, config.parent)
            self._by_folder[folder] = settings
        return settings

    def for_file(self, path: str | Path) -> ProjectSettings:
        return self.for_folder(os.path.dirname(os.path.abspath(path)))

    @property
    def root(self) -> ProjectSettings:
        """The settings for the current folder: they decide the run's own options (output
        format, cache folder), as ruff takes them from the configuration of the project root."""
        return self.for_folder(self.cwd)
