"""The converter interface and the registry that finds converters (after OpenTimelineIO's adapters).

A converter turns files of one format into the data model (`Table`) and/or back. Built-in
converters live in `targetcurves.converters`; others are found through the entry point group
`targetcurves.converters`, so a third party adds a format with one module and one entry point:

    [project.entry-points."targetcurves.converters"]
    myformat = "mypackage.myformat:MyFormatConverter"

A converter module must import cheaply (heavy libraries inside `read`/`write`): the registry
imports a module only when its converter is asked for, or when a file's extension must be matched.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from .diagnostics import Diagnostic
from .model import Table

ENTRY_POINT_GROUP = "targetcurves.converters"

#: The built-in converters, by name: found without installation metadata (a source checkout).
BUILTINS: dict[str, str] = {
    "targetware": "targetcurves.converters.targetware:TargetwareConverter",
    "json": "targetcurves.converters.document_json:DocumentJsonConverter",
    "curves-json": "targetcurves.converters.curves_json:CurvesJsonConverter",
    "usda": "targetcurves.converters.usd:UsdaConverter",
    "usdc": "targetcurves.converters.usd:UsdcConverter",
}


class ConversionError(Exception):
    """A file that could not be converted: carries the diagnostics that say why."""

    def __init__(self, diagnostics: list[Diagnostic]):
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
    metavar: str | None = None
    #: a flag without a value (store_true)
    flag: bool = False
    #: may be given several times (the values make a list)
    repeat: bool = False


class Options:
    """The option values of one conversion, and the place to report non-fatal findings."""

    def __init__(self, values: dict[str, Any] | None = None, *, source_name: str | None = None):
        self.values = dict(values or {})
        #: how to name the input in messages (a path, or `<stdin>`)
        self.source_name = source_name
        self.diagnostics: list[Diagnostic] = []

    def get(self, name: str, default: Any = None) -> Any:
        value = self.values.get(name)
        return default if value is None else value

    def report(self, diagnostic: Diagnostic) -> None:
        self.diagnostics.append(diagnostic)


class Converter:
    """A file format. Subclasses set the class attributes and override `read` and/or `write`.

    `read(source, options)` gets a path or the file's bytes and returns the data model; `write`
    writes it to a path (atomically, through `targetcurves.fileio.write_atomic` or the same
    technique). Both raise `ConversionError` for input they cannot convert and report what they
    convert only approximately with `options.report(...)`. Text formats also give `dumps`, so
    that the CLI can write to standard output.
    """

    #: the name used with `--from` / `--to`
    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    #: file name endings, with the dot, most specific first (`.curves.json`)
    extensions: ClassVar[tuple[str, ...]] = ()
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

_specs: dict[str, str] | None = None
_loaded: dict[str, Converter] = {}


def _load_specs() -> dict[str, str]:
    global _specs
    if _specs is None:
        specs = dict(BUILTINS)
        try:
            from importlib.metadata import entry_points

            found: Iterable[Any] = entry_points(group=ENTRY_POINT_GROUP)
        except Exception:  # broken installation metadata must not break the built-ins
            found = ()
        for entry in found:
            # a built-in name can't be taken over by a plugin; our own entry points repeat them
            specs.setdefault(entry.name, entry.value)
        _specs = specs
    return _specs


def register(name: str, spec: str | type[Converter]) -> None:
    """Add a converter by `module:Class` or by class (for tests and embedding applications)."""
    specs = _load_specs()
    if isinstance(spec, str):
        specs[name] = spec
        _loaded.pop(name, None)
    else:
        specs[name] = f"{spec.__module__}:{spec.__qualname__}"
        _loaded[name] = spec()


def converter_names() -> list[str]:
    return list(_load_specs())


def get_converter(name: str) -> Converter:
    """The converter called `name`; KeyError (with the known names) if there is none, and
    ImportError with the reason if its module cannot be loaded."""
    specs = _load_specs()
    if name not in specs:
        raise KeyError(f"unknown format `{name}` (known: {', '.join(specs)})")
    if name not in _loaded:
        module_name, _, attribute = specs[name].partition(":")
        module = importlib.import_module(module_name)
        cls = getattr(module, attribute)
        converter = cls()
        if not converter.name:
            converter.name = name
        _loaded[name] = converter
    return _loaded[name]


def all_converters() -> list[Converter]:
    """Every converter that loads (one whose module fails to import is left out)."""
    out = []
    for name in _load_specs():
        try:
            out.append(get_converter(name))
        except Exception:
            continue
    return out


def converter_for_path(path: Path, *, reading: bool, head: bytes | None = None) -> Converter | None:
    """The converter for a file by its name (the longest matching ending wins); where several
    share an ending (`.json`), the first whose `sniff(head)` says yes, else the first one."""
    name = path.name.lower()
    best: list[tuple[int, Converter]] = []
    for converter in all_converters():
        if not (converter.can_read() if reading else converter.can_write()):
            continue
        lengths = [len(e) for e in converter.extensions if name.endswith(e.lower())]
        if lengths:
            best.append((max(lengths), converter))
    if not best:
        return None
    longest = max(length for length, _ in best)
    candidates = [c for length, c in best if length == longest]
    if len(candidates) > 1 and head is not None:
        for converter in candidates:
            if converter.sniff(head):
                return converter
    return candidates[0]


__all__ = [
    "BUILTINS",
    "ENTRY_POINT_GROUP",
    "ConversionError",
    "Converter",
    "Option",
    "Options",
    "all_converters",
    "converter_for_path",
    "converter_names",
    "get_converter",
    "register",
]
