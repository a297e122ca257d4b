"""The converter interface and the registry that finds converters (after OpenTimelineIO's
plugin manifests).

A converter turns files of one format into the data model (`Table`) and/or back. The built-in
converters are listed once, in `converters/manifest.json` (shipped as
`targetcurves/converters/manifest.json`): name, class, file suffixes and directions. A converter
is chosen by a file's suffix from that metadata, and only the chosen module is imported (two
modules at most, where a suffix is shared and the content decides: `.json`).

Others come in through the entry point group `targetcurves.converters`, so a third party adds a
format with one module and one entry point:

    [project.entry-points."targetcurves.converters"]
    myformat = "mypackage.myformat:MyFormatConverter"

A plugin declares its `extensions` on its class; it is imported when the registry needs its
metadata. Failures differ by origin: a built-in converter that fails to import is a broken
installation and fails loudly (`ConverterLoadError` naming the module: exit 2); a plugin that
fails is left out, reported once by name on stderr, and the rest keeps working.

A converter module must import cheaply (heavy libraries inside `read`/`write`).
"""

from __future__ import annotations

import importlib
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, ClassVar

from .core.diagnostics import Diagnostic
from .data.model import Table

ENTRY_POINT_GROUP = "targetcurves.converters"
MANIFEST = "manifest.json"


class ConverterLoadError(RuntimeError):
    """A built-in converter's module could not be imported: the installation is broken."""

    def __init__(self, name: str, spec: str, error: BaseException):
        self.converter = name
        self.module = spec.partition(":")[0]
        reason = f"{type(error).__name__}: {error}"
        super().__init__(f"the built-in converter `{name}` can't be loaded: module {self.module}: {reason}")


@dataclass(frozen=True)
class ManifestEntry:
    """What the registry knows of a converter before importing it."""

    name: str
    spec: str  # module:Class
    suffixes: tuple[str, ...] = ()
    read: bool = True
    write: bool = True
    description: str = ""
    builtin: bool = True


def read_manifest(text: str) -> list[ManifestEntry]:
    """The entries of a manifest (ValueError for one that is not well formed)."""
    data = json.loads(text)
    entries = []
    for item in data["converters"]:
        suffixes = tuple(item.get("suffixes", ()))
        well_formed = isinstance(item.get("name"), str) and isinstance(item.get("class"), str)
        if not well_formed or not all(isinstance(s, str) for s in suffixes):
            raise ValueError(f"a manifest entry needs a name, a class and string suffixes: {item!r}")
        directions = bool(item.get("read", True)), bool(item.get("write", True))
        description = str(item.get("description", ""))
        entries.append(ManifestEntry(item["name"], item["class"], suffixes, *directions, description))
    return entries


def builtin_manifest() -> list[ManifestEntry]:
    """The built-in converters, from converters/manifest.json (an error here is a broken install:
    not caught)."""
    return read_manifest(resources.files("targetcurves.converters").joinpath(MANIFEST).read_text(encoding="utf-8"))


class ConversionError(Exception):
    """A file that could not be converted: carries the diagnostics that say why."""

    def __init__(self, diagnostics: list[Diagnostic]):
        #: what the command exits with follows from these, as in every command
        #: (`targetcurves.cli.exit_status`: 2 for TC902, else 1)
        self.diagnostics = list(diagnostics)
        super().__init__("; ".join(d.concise() for d in self.diagnostics) or "conversion failed")


@dataclass(frozen=True)
class Option:
    """An option a converter declares; the CLI offers it as `--name-with-dashes`."""

    name: str
    help: str
    type: Callable[[str], Any] = str
    default: Any = None
    #: "read", "write" or "both": which direction uses it
    direction: str = "write"
    #: argparse nargs (e.g. 2 for a range), None for a single value
    nargs: int | None = None
    metavar: str | tuple[str, ...] | None = None
    #: a flag without a value (store_true)
    flag: bool = False
    #: may be given several times (the values make a list)
    repeat: bool = False
    #: the values it takes, as `type` returns them: what the shell completes (`--animation <Tab>`)
    choices: tuple[str, ...] | None = None


class Options:
    """The option values of one conversion, and the place to report non-fatal findings."""

    def __init__(self, values: dict[str, Any] | None = None, *, source_name: str | None = None):
        self.values = dict(values or {})
        #: how to name the input in messages (a path, or `<stdin>`)
        self.source_name = source_name
        #: set by a reader: the name of the file the input says it was converted from (a USD
        #: layer's recorded `source`), which names the output of the way back into a folder
        self.recorded_name: str | None = None
        self.diagnostics: list[Diagnostic] = []

    def get(self, name: str, default: Any = None) -> Any:
        value = self.values.get(name)
        return default if value is None else value

    def report(self, diagnostic: Diagnostic) -> None:
        self.diagnostics.append(diagnostic)


class Converter:
    """A file format. Subclasses set the class attributes and override `read` and/or `write`.

    `read(source, options)` gets a path or the file's bytes and returns the data model; `write`
    writes it to a path (atomically, through `targetcurves.core.fileio.write_atomic` or the same
    technique). Both raise `ConversionError` for input they cannot convert and report what they
    convert only approximately with `options.report(...)`. Text formats also give `dumps`, so
    that the CLI can write to standard output.
    """

    #: the name used with `--from` / `--to`
    name: str = ""
    description: str = ""
    #: file name endings, with the dot, most specific first (`.curves.json`)
    extensions: tuple[str, ...] = ()
    #: the ending given to output files
    default_extension: ClassVar[str | None] = None
    options: ClassVar[tuple[Option, ...]] = ()
    #: True for a format written as bytes that can't go to a terminal (usdc)
    binary: ClassVar[bool] = False
    #: outputs made from files of this format keep their whole name (`fx.particles.usda`)
    keep_name: ClassVar[bool] = False

    def can_read(self) -> bool:
        return type(self).read is not Converter.read

    def can_write(self) -> bool:
        return type(self).write is not Converter.write

    def sniff(self, head: bytes) -> bool:
        """Whether a file that starts with `head` is of this format (for shared extensions)."""
        return False

    def read(self, source: Path | bytes, options: Options) -> Table:
        raise NotImplementedError(f"{self.name} cannot be read")

    def write(self, table: Table, target: Path, options: Options) -> None:
        raise NotImplementedError(f"{self.name} cannot be written")

    def dumps(self, table: Table, options: Options) -> str | None:
        """The output as text, for standard output; None for a format written only to files."""
        return None

    def output_name(self, source: Path, source_converter: Converter | None) -> str:
        """The output file name for `source`: a file of a `keep_name` format (Targetware) keeps
        its name and gains this format's ending (`fx.particles.usda`, so that the way back can
        restore it); any other input trades its own ending for this one."""
        name = source.name
        if source_converter is not None and not source_converter.keep_name:
            for ending in source_converter.extensions:
                if name.lower().endswith(ending) and len(name) > len(ending):
                    name = name[: -len(ending)]
                    break
        return name + (self.default_extension or "")

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r}>"


# ---- the registry ---------------------------------------------------------------------------

_entries: dict[str, ManifestEntry] | None = None
_loaded: dict[str, Converter] = {}
#: plugins that failed (name -> reason), each reported once
_broken_plugins: dict[str, str] = {}


def _report_plugin(name: str, error: BaseException) -> None:
    if name not in _broken_plugins:
        _broken_plugins[name] = f"{type(error).__name__}: {error}"
        print(f"targetcurves: warning: converter plugin `{name}` is left out: {_broken_plugins[name]}", file=sys.stderr)


def _load_entries() -> dict[str, ManifestEntry]:
    global _entries
    if _entries is None:
        entries = {entry.name: entry for entry in builtin_manifest()}
        from importlib.metadata import entry_points

        for plugin in entry_points(group=ENTRY_POINT_GROUP):
            # a built-in name can't be taken over by a plugin
            if plugin.name not in entries:
                entries[plugin.name] = ManifestEntry(plugin.name, plugin.value, builtin=False)
        _entries = entries
    return _entries


def register(name: str, spec: str | type[Converter]) -> None:
    """Add a converter by `module:Class` or by class (for tests and embedding applications); it
    counts as a plugin."""
    entries = _load_entries()
    if isinstance(spec, str):
        entries[name] = ManifestEntry(name, spec, builtin=False)
        _loaded.pop(name, None)
    else:
        entries[name] = ManifestEntry(name, f"{spec.__module__}:{spec.__qualname__}", builtin=False)
        _loaded[name] = _made(spec(), entries[name])


def converter_names() -> list[str]:
    return list(_load_entries())


def _made(converter: Converter, entry: ManifestEntry) -> Converter:
    if entry.builtin:
        # the manifest is the one list of a built-in's name, description and suffixes
        converter.name = entry.name
        converter.description = entry.description
        converter.extensions = entry.suffixes
    elif not converter.name:
        converter.name = entry.name
    return converter


def get_converter(name: str) -> Converter:
    """The converter called `name`; KeyError (with the known names) if there is none.
    A built-in whose module fails raises ConverterLoadError; a plugin's failure propagates."""
    entries = _load_entries()
    if name not in entries:
        raise KeyError(f"unknown format `{name}` (known: {', '.join(entries)})")
    if name not in _loaded:
        entry = entries[name]
        module_name, _, attribute = entry.spec.partition(":")
        if entry.builtin:
            try:
                cls = getattr(importlib.import_module(module_name), attribute)
            except Exception as error:  # re-raised, naming the module: never a silent fallback
                raise ConverterLoadError(name, entry.spec, error) from error
        else:
            cls = getattr(importlib.import_module(module_name), attribute)
        _loaded[name] = _made(cls(), entry)
    return _loaded[name]


def _plugin(name: str) -> Converter | None:
    """A plugin converter, or None (reported once) when it fails to load."""
    try:
        return get_converter(name)
    except Exception as error:  # a third party's bug must not break the other formats
        _report_plugin(name, error)
        return None


def all_converters() -> list[Converter]:
    """Every converter: the built-ins (loud when broken) and the plugins that load."""
    out = []
    for name, entry in _load_entries().items():
        converter = get_converter(name) if entry.builtin else _plugin(name)
        if converter is not None:
            out.append(converter)
    return out


def _suffix_length(name: str, suffixes: tuple[str, ...]) -> int:
    return max((len(s) for s in suffixes if name.endswith(s.lower())), default=0)


def converter_for_path(path: Path, *, reading: bool, head: bytes | None = None) -> Converter | None:
    """The converter for a file by its name (the longest matching suffix wins); where several
    share a suffix (`.json`), the first whose `sniff(head)` says yes, else the first one.
    Built-ins are matched by their manifest, importing only the candidates."""
    name = path.name.lower()
    best: list[tuple[int, str]] = []
    for entry_name, entry in _load_entries().items():
        if entry.builtin:
            if not (entry.read if reading else entry.write):
                continue
            length = _suffix_length(name, entry.suffixes)
        else:
            plugin = _plugin(entry_name)
            if plugin is None or not (plugin.can_read() if reading else plugin.can_write()):
                continue
            length = _suffix_length(name, plugin.extensions)
        if length:
            best.append((length, entry_name))
    if not best:
        return None
    longest = max(length for length, _ in best)
    candidates = [get_converter(n) for length, n in best if length == longest]
    if len(candidates) > 1 and head is not None:
        for converter in candidates:
            if converter.sniff(head):
                return converter
    return candidates[0]


__all__ = [
    "ENTRY_POINT_GROUP",
    "ConversionError",
    "Converter",
    "ConverterLoadError",
    "ManifestEntry",
    "Option",
    "Options",
    "all_converters",
    "builtin_manifest",
    "converter_for_path",
    "converter_names",
    "get_converter",
    "read_manifest",
    "register",
]
