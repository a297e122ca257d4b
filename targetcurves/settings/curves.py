"""What the project's curves mean, declared once (docs/schema.md): tables keyed by a pattern
over dotted curve paths, `[tool.targetcurves.curves."parts.*.rotation"]` in pyproject.toml or
`[curves."parts.*.rotation"]` in a targetcurves.toml:

    input = "time"                    # seconds (the default), or "untimed"
    dimension = 1
    output-range = [-360, 360]        # or one [low, high] per component
    usd = { attribute = "xformOp:rotateZ", prim-type = "Xform", scale = 1.0 }
    description = "the part's turn about Z, in degrees"

Checked here (unknown keys, types, values: DeclarationError, which the configuration turns into
its ConfigError naming the file and line), and resolved per curve: every table whose pattern
matches a curve applies, key by key, a later one over an earlier one (the extended files'
first, then the file's own, each in the order written) — `CurveDeclarations.for_path`.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable, Iterator

from ..core.reading import read_text
from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from ..core.source import DecodeError
from ..facts.declared import INPUTS, CurveDeclaration, UsdTarget
from .globs import curve_glob, curve_glob_problem

__all__ = [
    "DECLARATION_KEYS",
    "INPUTS",
    "CurveDeclaration",
    "CurveDeclarations",
    "DeclarationError",
    "UsdTarget",
    "read_declarations",
]


#: key -> (JSON Schema of its value, what it means): the one definition the checker's names,
#: the JSON Schema (`targetcurves config-schema`) and docs/schema.md follow
_RANGE = {
    "type": "array",
    "prefixItems": [{"type": "number"}, {"type": "number"}],
    "minItems": 2,
    "maxItems": 2,
}
DECLARATION_KEYS: dict[str, tuple[dict, str]] = {
    "input": (
        {"enum": list(INPUTS), "default": "time"},
        'What the curve\'s input is: "time" (seconds, the default) or "untimed" (anything else, such as stick position).',
    ),
    "dimension": (
        {"type": "integer", "minimum": 1},
        "How many numbers each output has (1 for a scalar, 3 for a colour or an offset).",
    ),
    "output-range": (
        {"oneOf": [_RANGE, {"type": "array", "items": _RANGE, "minItems": 1}]},
        "[low, high] every output stays within (each component), or one [low, high] per component.",
    ),
    "usd": (
        {
            "type": "object",
            "required": ["attribute"],
            "additionalProperties": False,
            "properties": {
                "attribute": {
                    "type": "string",
                    "minLength": 1,
                    "description": "The attribute the curve drives on its prim: xformOp:rotateZ, xformOp:translate, inputs:intensity, inputs:color, ...",
                },
                "prim-type": {
                    "type": "string",
                    "minLength": 1,
                    "description": "The prim's type (SphereLight, ...); an xformOp attribute makes it an Xform.",
                },
                "scale": {
                    "type": "number",
                    "default": 1,
                    "description": "The factor from the curve's outputs to the attribute's units.",
                },
            },
        },
        "What the curve drives in USD (docs/usd.md).",
    ),
    "description": ({"type": "string"}, "What the curve is, shown on hover in the editor."),
}
USD_KEYS = ("attribute", "prim-type", "scale")
# compiled where it is used, on the first run that needs it (re keeps it): docs/lint.md#start-up-time
_ATTRIBUTE = r"[A-Za-z_][A-Za-z0-9_]*(:[A-Za-z_][A-Za-z0-9_]*)*\Z"
_PRIM_TYPE = r"[A-Za-z_][A-Za-z0-9_]*\Z"


def _hint(word: str, choices: Iterable[str]) -> str:
    import difflib

    match = difflib.get_close_matches(word.replace("_", "-"), list(choices), n=1, cutoff=0.6)
    return f" (did you mean `{match[0]}`?)" if match else ""


class DeclarationError(ValueError):
    """A declaration that cannot be used; the message names the pattern and the key (the
    configuration adds the file)."""


_FIELDS = {"input": "input", "dimension": "dimension", "output-range": "output_range", "usd": "usd"}
_FIELDS["description"] = "description"


class CurveDeclarations(FrozenRecord):
    """The declarations that govern one configuration's curves, in order."""

    __slots__ = ("tables",)
    tables: tuple[CurveDeclaration, ...]

    def __init__(self, tables: tuple[CurveDeclaration, ...] = ()) -> None:
        _set(self, "tables", tables)

    def __bool__(self) -> bool:
        return bool(self.tables)

    def __iter__(self) -> Iterator[CurveDeclaration]:
        return iter(self.tables)

    def __len__(self) -> int:
        return len(self.tables)

    def matching(self, path: str) -> tuple[CurveDeclaration, ...]:
        """The tables whose pattern matches the dotted curve path, in order."""
        return tuple(table for table in self.tables if curve_glob(table.pattern).matches(path))

    def for_path(self, path: str) -> CurveDeclaration | None:
        """The declaration for a curve (its dotted path, facts.paths.format_path), or None when
        no pattern matches: each key from the last matching table that writes it."""
        tables = self.matching(path)
        if not tables:
            return None
        if len(tables) == 1:
            return tables[0]
        values: dict[str, object] = {}
        origins: dict[str, CurveDeclaration] = {}
        for table in tables:
            for key in table.keys:
                values[_FIELDS[key]] = getattr(table, _FIELDS[key])
                origins[key] = table
        last = tables[-1]
        return last.replaced(keys=frozenset(origins), origins=origins, **values)

    def unmatched(self, paths: Iterable[str]) -> list[CurveDeclaration]:
        """The tables that match none of `paths` (a whole project's curves), in order."""
        left = list(self.tables)
        for path in paths:
            if not left:
                break
            left = [table for table in left if not curve_glob(table.pattern).matches(path)]
        return left

    def over(self, other: CurveDeclarations) -> CurveDeclarations:
        """These declarations after `other`'s (a later layer: the file over what it extends).
        A pattern written again replaces the earlier table, in the earlier place."""
        mine = {table.pattern: table for table in self.tables}
        kept = [mine.pop(t.pattern) if t.pattern in mine else t for t in other.tables]
        return CurveDeclarations((*kept, *(t for t in self.tables if t.pattern in mine)))


def read_declarations(value: object, source: str, section: str, prefix: tuple[str, ...] = ()) -> CurveDeclarations:
    """The `curves` setting, checked: a table of pattern = declaration table. `source` is the
    configuration file ("" for the command line), `prefix` the keys above `curves` in it
    (("tool", "targetcurves") in a pyproject.toml), to find each table's line."""
    where = f"`curves` in {section}"
    if not isinstance(value, dict):
        raise DeclarationError(f'{where} must be a table of "pattern" = {{ declaration }}')
    lines = _lines_of(source, prefix, list(value)) if source else {}
    tables = []
    for pattern, body in value.items():
        line = lines.get(pattern)
        at = f"line {line}: " if line is not None else ""
        name = f"{at}`curves.{_quoted(pattern)}` in {section}"
        problem = curve_glob_problem(pattern)
        if problem is not None:
            raise DeclarationError(f"{name}: invalid curve pattern: {problem}")
        if not isinstance(body, dict):
            raise DeclarationError(f"{name} must be a table of {', '.join(DECLARATION_KEYS)}")
        # one file is one name, however an `extend` reached it (`one/../base.toml`)
        file = os.path.normpath(os.path.abspath(source)) if source else None
        tables.append(_declaration(pattern, body, name, file, line))
    return CurveDeclarations(tuple(tables))


def _quoted(pattern: str) -> str:
    import json

    return json.dumps(pattern, ensure_ascii=False)


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _declaration(pattern: str, body: dict, name: str, file: str | None, line: int | None) -> CurveDeclaration:
    values: dict[str, object] = {}
    for key, value in body.items():
        if key not in DECLARATION_KEYS:
            hint = _hint(key, DECLARATION_KEYS)
            raise DeclarationError(
                f"{name}: unknown key `{key}`{hint}; a declaration has {', '.join(f'`{k}`' for k in DECLARATION_KEYS)}"
            )
        if key == "input":
            if value not in INPUTS:
                raise DeclarationError(f'{name}: `input` must be "time" or "untimed", not {value!r}')
            values["input"] = value
        elif key == "dimension":
            if type(value) is not int or value < 1:
                raise DeclarationError(f"{name}: `dimension` must be a whole number from 1, not {value!r}")
            values["dimension"] = value
        elif key == "output-range":
            values["output_range"] = _output_range(value, name)
        elif key == "usd":
            values["usd"] = _usd(value, name)
        else:
            if not isinstance(value, str):
                raise DeclarationError(f"{name}: `description` must be a string")
            values["description"] = value
    ranges = values.get("output_range")
    dimension = values.get("dimension")
    if isinstance(ranges, tuple) and len(ranges) > 1 and dimension is not None and len(ranges) != dimension:
        raise DeclarationError(
            f"{name}: `output-range` has {len(ranges)} ranges, one per component, but `dimension` is {dimension}"
        )
    return CurveDeclaration(pattern, file=file, line=line, keys=frozenset(body), **values)  # type: ignore[arg-type]


def _pair(value: object) -> tuple[float, float] | None:
    if isinstance(value, list) and len(value) == 2 and all(_number(v) for v in value) and value[0] <= value[1]:
        return (float(value[0]), float(value[1]))
    return None


def _output_range(value: object, name: str) -> tuple[tuple[float, float], ...]:
    single = _pair(value)
    if single is not None:
        return (single,)
    if isinstance(value, list) and value and all(isinstance(v, list) for v in value):
        pairs = [_pair(v) for v in value]
        if all(p is not None for p in pairs):
            return tuple(p for p in pairs if p is not None)
    raise DeclarationError(
        f"{name}: `output-range` must be [low, high] (finite numbers, low <= high) or one such pair per component, not {value!r}"
    )


def _usd(value: object, name: str) -> UsdTarget:
    if not isinstance(value, dict):
        raise DeclarationError(f'{name}: `usd` must be a table: {{ attribute = "xformOp:rotateZ" }}')
    for key in value:
        if key not in USD_KEYS:
            hint = _hint(key, USD_KEYS)
            raise DeclarationError(
                f"{name}: unknown key `usd.{key}`{hint}; `usd` has `attribute`, `prim-type` and `scale`"
            )
    attribute = value.get("attribute")
    if not isinstance(attribute, str) or not re.compile(_ATTRIBUTE).match(attribute):
        raise DeclarationError(
            f"{name}: `usd.attribute` must name a USD attribute (such as xformOp:rotateZ or inputs:intensity), not {attribute!r}"
        )
    prim_type = value.get("prim-type")
    if prim_type is not None and not (isinstance(prim_type, str) and re.compile(_PRIM_TYPE).match(prim_type)):
        raise DeclarationError(
            f"{name}: `usd.prim-type` must name a prim type (such as SphereLight), not {prim_type!r}"
        )
    scale = value.get("scale", 1.0)
    if not _number(scale):
        raise DeclarationError(f"{name}: `usd.scale` must be a finite number, not {scale!r}")
    return UsdTarget(attribute, prim_type, float(scale))


# ---- where each table is written ----------------------------------------------------------
# tomllib gives no positions; the lines are found by reading the file's keys: a table header
# `[a."b".c]` sets the table, a `key.path = ...` line is a key in it (tables in arrays and
# multi-line strings are skipped).
# compiled where it is used, on the first run that needs it (re keeps it): docs/lint.md#start-up-time
_BARE = r"[A-Za-z0-9_-]+"


_ESCAPES = {"b": "\b", "t": "\t", "n": "\n", "f": "\f", "r": "\r", "e": "\x1b", '"': '"', "\\": "\\"}


def _basic_string(text: str, i: int) -> tuple[str, int] | None:
    """TOML's basic string at text[i] (`"..."`, its escapes), and where it ends; None when it
    is not one (then tomllib, which read the file, did not take this for a key)."""
    out: list[str] = []
    j, n = i + 1, len(text)
    while j < n:
        c = text[j]
        if c == '"':
            return "".join(out), j + 1
        if c != "\\":
            out.append(c)
            j += 1
            continue
        kind = text[j + 1 : j + 2]
        if kind in _ESCAPES:
            out.append(_ESCAPES[kind])
            j += 2
        elif kind in ("u", "U", "x"):
            width = {"u": 4, "U": 8, "x": 2}[kind]
            digits = text[j + 2 : j + 2 + width]
            if len(digits) != width or not all(d in "0123456789abcdefABCDEF" for d in digits):
                return None
            value = int(digits, 16)
            if value > 0x10FFFF or 0xD800 <= value <= 0xDFFF:
                return None
            out.append(chr(value))
            j += 2 + width
        else:
            return None
    return None


def _toml_key(text: str, i: int) -> tuple[list[str], int] | None:
    """The dotted key starting at text[i], and where it ends; None when there is none."""
    keys: list[str] = []
    n = len(text)
    while True:
        while i < n and text[i] in " \t":
            i += 1
        if i < n and text[i] == '"':
            found = _basic_string(text, i)
            if found is None:
                return None
            key, i = found
        elif i < n and text[i] == "'":
            end = text.find("'", i + 1)
            if end < 0:
                return None
            key, i = text[i + 1 : end], end + 1
        else:
            bare = re.compile(_BARE).match(text, i)
            if bare is None:
                return None
            key, i = bare.group(), bare.end()
        keys.append(key)
        while i < n and text[i] in " \t":
            i += 1
        if i < n and text[i] == ".":
            i += 1
            continue
        return keys, i


def _lines_of(source: str, prefix: tuple[str, ...], patterns: list[str]) -> dict[str, int]:
    """pattern -> the line of its table in the file (1-based): the first line that writes a
    key of it, else the line of the table that holds it written inline."""
    try:
        text = read_text(source)
    except (OSError, DecodeError):
        return {}
    wanted = {(*prefix, "curves", p): p for p in patterns}
    found: dict[str, int] = {}
    holder: int | None = None
    table: list[str] = []
    in_string = None
    for number, raw in enumerate(re.split(r"\r\n|\r|\n", text), 1):  # the lines as SourceFile counts them
        line = raw.strip()
        if in_string is not None:
            if raw.count(in_string) % 2 == 1:
                in_string = None
            continue
        if not line or line.startswith("#"):
            continue
        if line.startswith("[["):
            table = ["\0array"]  # keys in tables of arrays are no declaration
            continue
        if line.startswith("["):
            parsed = _toml_key(line, 1)
            if parsed is None:
                continue
            table = parsed[0]
            full = tuple(table)
        else:
            parsed = _toml_key(line, 0)
            if parsed is None or not line[parsed[1] :].lstrip().startswith("="):
                continue
            full = (*table, *parsed[0])
            value = line[parsed[1] :].lstrip()[1:].lstrip()
            for quotes in ('"""', "'''"):  # the lines of a multi-line string are no keys
                if value.startswith(quotes) and value.count(quotes) % 2 == 1:
                    in_string = quotes
        target = (*prefix, "curves")
        if full[: len(target) + 1] in wanted:
            pattern = wanted[full[: len(target) + 1]]
            found.setdefault(pattern, number)
        elif full == target:  # `curves = { "pattern" = { ... } }`
            holder = holder or number
    if holder is not None:
        for pattern in patterns:
            found.setdefault(pattern, holder)
    return found
