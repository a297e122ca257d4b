"""What the converters share about curves: reading a document's curves (targetcurves.curves.reader,
its rules decide what is usable), their key paths, and building curve tables and records.

A curve with an error-level finding cannot be converted: `curve_records` raises
`ConversionError` with the findings (file, line, column); `targetcurves lint` tells the same.
"""

from __future__ import annotations

from typing import Any

from targetcurves.converter import ConversionError
from targetcurves.curves.reader import CurveRecord, find_curve_tables, format_path, parse_path, read_curve
from targetcurves.data.model import Table

CANONICAL_KEYS = {"pre": "pre_behaviour", "post": "post_behaviour"}
#: a curve's keys (targetcurves.curves.reader.parse_path)
Keys = tuple[int | str, ...]


def curve_records(table: Table) -> list[CurveRecord]:
    """The curves of a document, read once each; ConversionError with the findings of unusable
    ones. Only errors matter here (`warnings=False`: a curve the error-level rules call plainly
    fine is read without running them)."""
    records, errors = [], []
    for path, curve_table_ in find_curve_tables(table):
        record = read_curve(curve_table_, path, warnings=False)
        if not record.usable:
            errors.extend(record.errors)
            continue
        records.append(record)
    if errors:
        raise ConversionError(errors)  # read, and found unusable: a finding (exit 1, cli.exit_status)
    return records


def keys_of(record: CurveRecord) -> Keys:
    """The keys of a record's dotted path."""
    return parse_path(record.path)


def make_record(
    keys: Keys,
    inputs: list[Any],
    rows: list[list[Any]],
    scalar: bool,
    methods: list[str],
    in_tangent: list[Any] | None,
    out_tangent: list[Any] | None,
    pre: str,
    post: str,
    pre_key: str | None = None,
    post_key: str | None = None,
) -> CurveRecord:
    """A record from normalised data (outputs as rows of D numbers); an interpolation the same
    at every point becomes one string."""
    return CurveRecord(
        path=format_path(keys),
        table=Table(),
        diagnostics=[],
        input=list(inputs),
        output=[row[0] for row in rows] if scalar else rows,
        dimension=len(rows[0]),
        is_scalar=scalar,
        in_tangent=in_tangent,
        out_tangent=out_tangent,
        interpolation=methods[0] if len(set(methods)) == 1 else list(methods),
        pre=pre,
        post=post,
        pre_key=pre_key,
        post_key=post_key,
    )


def curve_table(record: CurveRecord) -> Table:
    """The Targetware table of a record, keys in canonical order, tangents where it has them."""
    assert record.input is not None and record.output is not None  # a usable record
    table = Table()
    inputs, outputs = record.input or [], record.output or []
    table._set("input", Table(list(inputs)))
    table._set("output", Table(list(outputs) if record.is_scalar else [Table(list(r)) for r in outputs]))
    for key in ("in_tangent", "out_tangent"):
        rows = getattr(record, key)
        if rows is not None:
            table._set(key, Table([Table(list(row)) for row in rows]))
    interpolation = record.interpolation
    table._set("interpolation", interpolation if isinstance(interpolation, str) else Table(list(interpolation)))
    table._set(record.pre_key or CANONICAL_KEYS["pre"], record.pre)
    table._set(record.post_key or CANONICAL_KEYS["post"], record.post)
    return table


def check_record(record: CurveRecord) -> list[str]:
    """The error messages the curve rules give for a record made from other data (empty: fine)."""
    checked = read_curve(curve_table(record), record.path)
    return [d.message for d in checked.errors]


def get_path(table: Table, keys: Keys) -> Any:
    value: Any = table
    for key in keys:
        if type(value) is not Table:
            return None
        value = value.get(key)
    return value


def set_path(document: Table, keys: Keys, value: Any) -> None:
    """Put `value` at `keys` in `document`, making the tables on the way (replacing any
    non-table in the way)."""
    table = document
    for key in keys[:-1]:
        inner = table.get(key)
        if type(inner) is not Table:
            inner = Table()
            table._set(key, inner)
        table = inner
    table._set(keys[-1], value)
