"""Curves JSON: every curve of a document, normalised, for tools that want the curves and not
the file (schema: targetcurves/schemas/curves.schema.json, docs/json.md).

The way back builds a document of the curves alone, each at its key path, in canonical form.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from targetcurves.converter import Converter, Options
from targetcurves.core.fileio import write_atomic
from targetcurves.curves.reader import CurveRecord
from targetcurves.data.model import Table
from targetcurves.facts.constants import INTERPOLATIONS

from .curvedata import Keys, check_record, curve_records, curve_table, keys_of, make_record, set_path
from .jsoninput import MAX_JSON_DEPTH, read_json_document

FORMAT = "targetcurves-curves"
VERSION = 1
_METHODS = INTERPOLATIONS
#: the longest key path of a curve: its tables nest no deeper than Targetware text allows
MAX_KEYS = MAX_JSON_DEPTH - 2
_NUMBER_ARRAY = re.compile(r"\[\s+((?:-?[0-9][0-9.eE+-]*,?\s+)*-?[0-9][0-9.eE+-]*)\s+\]")


def schema() -> dict[str, Any]:
    """The JSON Schema of the curves JSON (draft 2020-12)."""
    from importlib.resources import files

    value: dict[str, Any] = json.loads(
        files("targetcurves").joinpath("schemas", "curves.schema.json").read_text("utf-8")
    )
    return value


def _span(table: Table) -> dict[str, Any] | None:
    span = table.span
    if span is None or span.path is None:
        return None
    return {
        "file": span.path,
        "line": span.line,
        "column": span.column,
        "end_line": span.end_line,
        "end_column": span.end_column,
    }


def _floats(rows: list[Any] | None) -> list[list[float]]:
    if rows is None:
        raise ValueError("a curve without its rows")
    return [[float(v) for v in row] for row in rows]


def curve_json(record: CurveRecord) -> dict[str, Any]:
    """The curves JSON object of one curve."""
    assert record.input is not None  # a usable record
    xs = [float(x) for x in record.input]
    rows = _floats(record.outputs)
    at_points = [[c for y in row for c in (x, y)] for x, row in zip(xs, rows, strict=True)]
    has_tangents = record.in_tangent is not None
    return {
        "path": record.path,
        "keys": list(keys_of(record)),
        "dimension": record.dimension,
        "scalar": record.is_scalar,
        "input": xs,
        "output": rows,
        "interpolation": list(record.segment_interpolation),
        "in_tangent": _floats(record.in_tangent) if record.in_tangent is not None else at_points,
        "out_tangent": _floats(record.out_tangent) if record.out_tangent is not None else at_points,
        "has_tangents": has_tangents,
        "pre": record.pre,
        "post": record.post,
        "span": _span(record.table),
    }


def curves_document(table: Table, source: str | None) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": VERSION,
        "source": source,
        "curves": [curve_json(record) for record in curve_records(table)],
    }


# ---- the way back ---------------------------------------------------------------------------


def _expect(ok: bool, where: str, message: str) -> None:
    if not ok:
        raise ValueError(f"{where}: {message}")


def _number_rows(value: Any, where: str, width: int | None) -> list[list[float]]:
    _expect(isinstance(value, list), where, "expected an array of rows")
    rows = []
    for i, row in enumerate(value):
        at = f"{where}[{i}]"
        _expect(isinstance(row, list) and bool(row), at, "expected a non-empty array of numbers")
        for j, item in enumerate(row):
            _expect(type(item) in (int, float), f"{at}[{j}]", "expected a number")
        _expect(width is None or len(row) == width, at, f"expected {width} numbers, got {len(row)}")
        rows.append([float(v) for v in row])
    return rows


def record_from_json(obj: Any, where: str) -> CurveRecord:
    """A curve record from one curves JSON object; ValueError("$.curves[i]...: ...")."""
    _expect(isinstance(obj, dict), where, "expected an object")
    for key in ("keys", "input", "output", "interpolation", "pre", "post"):
        _expect(key in obj, where, f"`{key}` is missing")
    keys = obj["keys"]
    _expect(isinstance(keys, list), f"{where}.keys", "expected an array of keys")
    _expect(len(keys) <= MAX_KEYS, f"{where}.keys", f"more than {MAX_KEYS} keys (tables can't nest deeper)")
    for i, key in enumerate(keys):
        _expect(type(key) in (int, str), f"{where}.keys[{i}]", "expected a string or an integer")
    xs = obj["input"]
    _expect(isinstance(xs, list) and bool(xs), f"{where}.input", "expected a non-empty array of numbers")
    for i, x in enumerate(xs):
        _expect(type(x) in (int, float), f"{where}.input[{i}]", "expected a number")
    ys = _number_rows(obj["output"], f"{where}.output", None)
    _expect(len(ys) == len(xs), f"{where}.output", f"expected {len(xs)} rows (one per input), got {len(ys)}")
    dim = len(ys[0])
    ys = _number_rows(obj["output"], f"{where}.output", dim)
    methods = obj["interpolation"]
    _expect(
        isinstance(methods, list) and len(methods) == len(xs) - 1,
        f"{where}.interpolation",
        f"expected an array of {len(xs) - 1} methods (one per segment)",
    )
    for i, method in enumerate(methods):
        _expect(
            method in _METHODS, f"{where}.interpolation[{i}]", f"expected one of {', '.join(_METHODS)}, got {method!r}"
        )
    has_tangents = obj.get("has_tangents", "in_tangent" in obj)
    _expect(type(has_tangents) is bool, f"{where}.has_tangents", "expected true or false")
    tangents = {}
    for key in ("in_tangent", "out_tangent"):
        if has_tangents:
            _expect(key in obj, where, f"`{key}` is missing")
            tangents[key] = _number_rows(obj[key], f"{where}.{key}", 2 * dim)
            _expect(
                len(tangents[key]) == len(xs), f"{where}.{key}", f"expected {len(xs)} rows, got {len(tangents[key])}"
            )
    behaviours = {}
    for side in ("pre", "post"):
        _expect(type(obj[side]) is str, f"{where}.{side}", "expected a string")
        behaviours[side] = obj[side]
    scalar = obj.get("scalar", dim == 1)
    _expect(
        type(scalar) is bool and (dim == 1 or not scalar),
        f"{where}.scalar",
        "expected false for a curve of several components",
    )
    # The last point's method, which nothing uses: the last segment's; a curve of one point has
    # no segment, and its tangents (kept) mean something only to a Bezier point (docs/json.md#the-way-back)
    last = methods[-1] if methods else ("bezier" if has_tangents else "linear")
    record = make_record(
        tuple(keys),
        [float(x) for x in xs],
        ys,
        scalar,
        [*methods, last],
        tangents.get("in_tangent"),
        tangents.get("out_tangent"),
        behaviours["pre"],
        behaviours["post"],
    )
    problems = check_record(record)
    _expect(not problems, where, "not a valid curve: " + "; ".join(problems))
    return record


def table_from_curves_json(value: Any) -> Table:
    """The document a curves JSON value describes: its curves at their key paths."""
    _expect(isinstance(value, dict), "$", "expected an object")
    _expect(value.get("format") == FORMAT, "$.format", f"expected {FORMAT!r}")
    _expect(value.get("version") == VERSION, "$.version", f"expected {VERSION}")
    curves = value.get("curves")
    _expect(isinstance(curves, list), "$.curves", "expected an array of curves")
    document = Table()
    seen: dict[Keys, int] = {}
    prefixes: dict[Keys, int] = {}
    for i, obj in enumerate(curves):
        where = f"$.curves[{i}]"
        record = record_from_json(obj, where)
        table = curve_table(record)
        keys = keys_of(record)
        if not keys:
            _expect(len(curves) == 1, where, "a curve with an empty key path must be the only one")
            return table
        _expect(keys not in seen, f"{where}.keys", f"the same path as $.curves[{seen.get(keys)}]")
        # a curve inside another curve's table would be lost or nested silently: refuse both ways
        for end in range(1, len(keys)):
            _expect(
                keys[:end] not in seen,
                f"{where}.keys",
                f"inside the curve $.curves[{seen.get(keys[:end])}] (its keys are a prefix)",
            )
        _expect(keys not in prefixes, f"{where}.keys", f"a prefix of the keys of $.curves[{prefixes.get(keys)}]")
        seen[keys] = i
        for end in range(1, len(keys)):
            prefixes.setdefault(keys[:end], i)
        set_path(document, keys, table)
    return document


class CurvesJsonConverter(Converter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".curves.json"

    def sniff(self, head: bytes) -> bool:
        return f'"format": "{FORMAT}"'.encode() in head or f'"format":"{FORMAT}"'.encode() in head

    def read(self, source: Path | bytes, options: Options) -> Table:
        table: Table = read_json_document(source, options, table_from_curves_json)
        return table

    def dumps(self, table: Table, options: Options) -> str:
        document = curves_document(table, options.source_name)
        text = json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False)
        # rows of numbers on one line each: a curve reads as a table, not a column
        return _NUMBER_ARRAY.sub(lambda m: "[" + ", ".join(m.group(1).split()).replace(",,", ",") + "]", text) + "\n"

    def write(self, table: Table, target: Path, options: Options) -> None:
        write_atomic(target, self.dumps(table, options))
