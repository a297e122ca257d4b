"""Reading curves: each curve of a document into a `CurveRecord`, the normalised pure-Python
view, with what the rules found.

The rules (`targetcurves.rules`) decide what a valid curve is; this module only reads. A curve
is found and named by `targetcurves.facts.paths`, read into facts by `targetcurves.facts.curvefacts`,
and judged by every curve rule: error-level findings make it unusable, warnings do not. Callers
that need only usable curves (evaluation, conversion, plotting) pass `warnings=False`: a curve
that every error-level rule calls plainly fine (`targetcurves.rules.plainly_fine`) is then read
from its plain view without running the rules at all, any other as usual.

Pure Python: numpy is loaded only by `to_curve` / `curve_from_table` / `find_curves`, which
build `targetcurves.Curve` objects.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..core.diagnostics import Diagnostic
from ..data.model import Table
from ..facts.constants import ALTERNATE_SPELLINGS, BEHAVIOURS, CURVE_KEYS, INTERPOLATIONS, KNOWN_KEYS
from ..facts.curvefacts import ABSENT, CurveError, CurveFacts, PlainCurve, RowsFacts
from ..facts.methods import point_methods, segment_methods
from ..facts.paths import find_curve_tables, format_path, is_curve_table, parse_path
from ..rules import check_curve, plainly_fine

if TYPE_CHECKING:  # pragma: no cover
    from .curve import Curve


# ---- the record ------------------------------------------------------------------------------


@dataclass
class CurveRecord:
    """A curve as read from a document: the normalised pure-Python view and what was found.

    When the curve is unusable (an error-level finding), the view holds what could be read and
    `usable` is False; `to_curve()` raises `CurveError` then.
    """

    path: str
    table: Table
    diagnostics: list[Diagnostic]
    #: the inputs x_0..x_{n-1} (None when unreadable)
    input: list[Any] | None = None
    #: n numbers (a scalar curve) or n lists of D numbers
    output: list[Any] | None = None
    dimension: int | None = None
    is_scalar: bool = True
    #: n lists of 2·D numbers: absolute handle positions (input, output) per dimension
    in_tangent: list[list[Any]] | None = None
    out_tangent: list[list[Any]] | None = None
    #: the curve-wide method, or one per point (the last point's is never used)
    interpolation: str | list[str] = "linear"
    pre: str = "constant"
    post: str = "constant"
    #: the key spelling each behaviour was read from (None: not given, the default applies)
    pre_key: str | None = None
    post_key: str | None = None

    @property
    def usable(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity != "error"]

    @property
    def point_count(self) -> int | None:
        return len(self.input) if self.input is not None else None

    @property
    def point_interpolation(self) -> tuple[str, ...]:
        """The method of each of the n points (the last one's is never used)."""
        return tuple(point_methods(self.interpolation, self.point_count or 0))

    @property
    def segment_interpolation(self) -> tuple[str, ...]:
        """The method of each of the n−1 segments."""
        return tuple(segment_methods(self.interpolation, self.point_count or 0))

    @property
    def outputs(self) -> list[list[Any]]:
        """The outputs as n rows of D numbers (a scalar curve's too)."""
        if self.output is None:
            return []
        return [[y] for y in self.output] if self.is_scalar else self.output

    def to_curve(self) -> Curve:
        """The numeric `targetcurves.Curve` (imports numpy). Raises CurveError when unusable."""
        if not self.usable:
            raise CurveError(self.path, self.errors)
        from .curve import Curve

        return Curve.construct_fast(
            self.input,
            self.output,
            self.in_tangent,
            self.out_tangent,
            self.interpolation,
            self.pre,
            self.post,
            name=self.path,
        )


def read_curve(table: Table, path: str = "", *, warnings: bool = True) -> CurveRecord:
    """Read one curve table: run the curve rules over it and build the normalised view.

    `warnings=False`: only whether the curve is usable matters (its record may then lack the
    warning-level findings): a curve that every error-level rule calls plainly fine is read from
    its plain view, without running any rule (several times faster; `bench/convert.py`)."""
    if not warnings:
        plain = PlainCurve(table)
        if plainly_fine(plain):
            record = _plain_record(plain, path)
            if record is not None:
                return record
    facts = CurveFacts(table, path)
    diagnostics = check_curve(facts)
    record = CurveRecord(path, table, diagnostics)
    if facts.input.is_table:
        record.input = facts.input.items
    output = facts.output
    if output.is_table:
        record.is_scalar = output.scalar
        record.dimension = facts.dimension
        record.output = output.items if output.scalar else _rows_or_items(output)
    for key in ("in_tangent", "out_tangent"):
        tangent = facts.tangent(key)
        if tangent.is_table:
            setattr(record, key, _rows_or_items(tangent))
    interpolation = facts.interpolation
    if interpolation.kind == "string":
        record.interpolation = interpolation.value
    elif interpolation.kind == "table":
        record.interpolation = list(interpolation.items)
    for side in ("pre", "post"):
        behaviour = facts.behaviour(side)
        setattr(record, f"{side}_key", behaviour.key)
        if type(behaviour.value) is str:
            setattr(record, side, behaviour.value)
    return record


def _plain_record(plain: PlainCurve, path: str) -> CurveRecord | None:
    """The record of a curve the error-level rules call plainly fine, read from its plain view
    (the same fields `read_curve` gives; no diagnostics). None when a part is not plainly
    readable after all (a rule set without the type rules): the rules then read it."""
    table = plain.table
    inputs, outputs, dimension = plain.inputs, plain.outputs, plain.dimension
    if type(inputs) is not list or type(outputs) is not tuple or dimension is None:
        return None
    record = CurveRecord(path, table, [], input=inputs, dimension=dimension, is_scalar=outputs[0])
    record.output = outputs[1] if outputs[0] else list(outputs[1])
    for key in ("in_tangent", "out_tangent"):
        rows = plain.tangent(key)
        if rows is None:
            return None
        if rows is not ABSENT:
            setattr(record, key, list(rows))
    interpolation = plain.interpolation
    if interpolation is None:
        return None
    if interpolation is not ABSENT:
        record.interpolation = interpolation if isinstance(interpolation, str) else list(interpolation)
    for side in ("pre", "post"):
        spelling, value = plain.behaviour(side)
        setattr(record, f"{side}_key", spelling)
        if type(value) is str:
            setattr(record, side, value)
    return record


def _rows_or_items(part: RowsFacts) -> list[Any]:
    """Each item as a list of numbers where it is a row, else as it is."""
    return [row if row is not None else item for row, item in zip(part.rows, part.items, strict=True)]


def read_curves(table: Table, *, warnings: bool = True) -> list[CurveRecord]:
    """Every curve of a document, read (usable or not), in document order."""
    return [read_curve(curve, path, warnings=warnings) for path, curve in find_curve_tables(table)]


def curve_from_table(table: Table, path: str = "") -> Curve:
    """The `targetcurves.Curve` of one curve table; raises CurveError (a ValueError carrying
    the findings, like ParseError) when the curve is unusable."""
    return read_curve(table, path, warnings=False).to_curve()


def find_curves(table: Table) -> dict[str, Curve]:
    """Every usable curve of a document by dotted path (unusable ones are left out: lint them,
    or use `read_curves` to see why)."""
    if not isinstance(table, Table):
        raise TypeError(f"find_curves() takes a Table (from targetcurves.load or loads), not {type(table).__name__}")
    curves = {}
    for record in read_curves(table, warnings=False):
        if record.usable:
            curves[record.path] = record.to_curve()
    return curves


# Re-exported: these lived here before the data layer was split into constants, curvepaths and
# curvefacts (kept so that callers need not change).
__all__ = [
    "ALTERNATE_SPELLINGS",
    "BEHAVIOURS",
    "KNOWN_KEYS",
    "is_curve_table",
    "CURVE_KEYS",
    "INTERPOLATIONS",
    "CurveError",
    "CurveFacts",
    "CurveRecord",
    "curve_from_table",
    "find_curve_tables",
    "find_curves",
    "format_path",
    "parse_path",
    "read_curve",
    "read_curves",
]
