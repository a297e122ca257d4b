"""Hovers: a curve's facts, declaration (docs/schema.md) and picture on its key, the meaning of a behaviour or interpolation
name on its string, and a rule's summary on a code in a `noqa` comment."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..core.source import Span
from ..curves.reader import read_curve
from ..data.model import Table
from ..facts.constants import BEHAVIOURS, INTERPOLATIONS
from ..facts.declared import CurveDeclaration
from ..facts.paths import find_curve_tables, parse_path
from ..facts.spacing import evenly_spaced
from ..lint import registry
from .documents import LintState

if TYPE_CHECKING:
    from ..curves.curve import Curve

#: what each name means (docs/curves.md, "Interpolation" and "Outside the range: behaviours")
MEANINGS = {
    "step": "interpolation `step`: the value of a point holds until the next point is reached (right-continuous)",
    "linear": "interpolation `linear`: a straight line from each point to the next",
    "bezier": "interpolation `bezier`: a cubic Bezier from each point to the next, through the out handle of the "
    "point and the in handle of the next (`out_tangent`, `in_tangent`: absolute positions)",
    "constant": "behaviour `constant`: the first value before the curve, the last value after it",
    "gradient": "behaviour `gradient`: the straight line through the first two points (before) or the last two "
    "(after), whatever their interpolation; with one point, constant",
    "cycle": "behaviour `cycle`: the curve repeats, period x_(n-1) - x_0",
    "oscillate": "behaviour `oscillate`: as `cycle`, but every other period runs backwards",
    "cycle_relative": "behaviour `cycle_relative`: the curve repeats, each period offset by y_(n-1) - y_0 "
    "(an angle that keeps turning)",
}

_STRING = re.compile(r'"(?:[^"\\\r\n]|\\.)*"')
_NOQA_CODES = re.compile(r"--\s*(?:targetcurves\s*:\s*)?noqa\s*:(?P<codes>[^\r\n]*)", re.IGNORECASE)
_BEHAVIOUR_VALUE = re.compile(r"\b(?:pre|post)_behaviou?r\s*=\s*\Z")
_INTERPOLATION_VALUE = re.compile(r"\binterpolation\s*=\s*(?:\{[^{}]*)?\Z")
_TOKEN = re.compile(r"[A-Za-z]+[0-9]+|[a-z0-9]+(?:-[a-z0-9]+)+")


@dataclass(frozen=True)
class CurveKey:
    """A curve of the document, by the span of the key it is written under."""

    start: int
    end: int
    path: str
    table: Table


def curve_keys(state: LintState) -> list[CurveKey]:
    """The curves written in the document itself, with their keys' offsets (kept per version)."""
    cached = state.cache.get("curve_keys")
    if isinstance(cached, list):
        return cached
    found: list[CurveKey] = []
    loaded = state.loaded
    if loaded is not None and loaded.documents:
        top = next(iter(loaded.documents))
        for path, table in find_curve_tables(loaded.table):
            span = _key_span(loaded.table, path)
            if span is not None and os.path.realpath(span.path) == top:
                found.append(CurveKey(span.start, span.end, path, table))
    state.cache["curve_keys"] = found
    return found


def _key_span(top: Table, dotted: str) -> Span | None:
    try:
        keys = parse_path(dotted)
    except ValueError:
        return None
    if not keys:
        return None
    table = top
    for key in keys[:-1]:
        table = table.get(key)
        if type(table) is not Table:
            return None
    return table.key_span(keys[-1]) or table.entry_span(keys[-1])


def _g(value: float) -> str:
    return f"{value:.6g}"


def declaration_lines(declaration: CurveDeclaration) -> list[str]:
    """Markdown: what the project declares the curve means (docs/schema.md): its description,
    what it drives, its input, dimension and range, and the table(s) that say so."""
    lines = []
    if declaration.description:
        lines += [declaration.description, ""]
    usd = declaration.usd
    if usd is not None:
        prim = usd.prim_type or ("Xform" if usd.attribute.startswith("xformOp:") else None)
        on = f" of a `{prim}`" if prim else ""
        scale = f", outputs × {_g(usd.scale)}" if usd.scale != 1.0 else ""
        lines.append(f"- drives: `{usd.attribute}`{on} in USD{scale}")
    lines.append(
        "- input: " + ("untimed (not seconds: no animation in USD)" if declaration.untimed else "time (seconds)")
    )
    if declaration.dimension is not None:
        lines.append(f"- declared dimension: {declaration.dimension}")
    if declaration.output_range is not None:
        ranges = ", ".join(f"{_g(low)} … {_g(high)}" for low, high in declaration.output_range)
        lines.append(f"- declared range: {ranges}")
    tables = []
    for table in [declaration, *declaration.origins.values()]:
        shown = f'`curves."{table.pattern}"` ({_where(table)})'
        if shown not in tables:
            tables.append(shown)
    lines.append(f"- declared by {', '.join(tables)}")
    return lines


def _where(table: CurveDeclaration) -> str:
    if table.file is None:
        return "the command line"
    name = os.path.basename(table.file)
    return f"{name}:{table.line}" if table.line is not None else name


def curve_hover(curve_key: CurveKey, declaration: CurveDeclaration | None = None) -> str:
    """Markdown: path, its declaration (when the project declares it), points, dimension,
    interpolation, behaviours, ranges, and the picture."""
    record = read_curve(curve_key.table, curve_key.path)
    lines = [f"**curve** `{curve_key.path}`", ""]
    if declaration is not None:
        lines += [*declaration_lines(declaration), ""]
    points = record.point_count
    lines.append(f"- points: {points if points is not None else '?'}")
    if record.dimension is not None:
        lines.append(f"- dimension: {record.dimension}{' (scalar)' if record.is_scalar else ''}")
    methods = record.interpolation
    if isinstance(methods, list):
        shown = ", ".join(sorted(set(map(str, methods[: max((points or 1) - 1, 1)]))))
        lines.append(f"- interpolation: per point ({shown})")
    else:
        lines.append(f"- interpolation: {methods}")
    lines.append(f"- behaviours: {record.pre} before, {record.post} after")
    if not record.usable:
        first = record.errors[0]
        lines += ["", f"not drawn: {first.code} {first.message}"]
        return "\n".join(lines)
    from .picture import draw

    curve = record.to_curve()
    picture = draw(curve)
    x0, x1 = (float(v) for v in curve.domain)
    lines.append(f"- input range: {_g(x0)} … {_g(x1)}")
    for d, (low, high) in enumerate(output_ranges(curve)):
        label = "output range" if curve.dim == 1 else f"output range [{d + 1}]"
        lines.append(f"- {label}: {_g(low)} … {_g(high)}")
    lines += ["", f"![the curve {curve_key.path}]({picture.data_uri()})"]
    return "\n".join(lines)


#: how many evenly spaced inputs (besides the knots) an output range is taken over
RANGE_SAMPLES = 512


def output_ranges(curve: Curve) -> list[tuple[float, float]]:
    """(lowest, highest) value of each output dimension over the input range, from the
    evaluator at the knots and RANGE_SAMPLES inputs between them."""
    import numpy as np

    x0, x1 = (float(v) for v in curve.domain)
    xs = np.union1d(evenly_spaced(x0, x1, RANGE_SAMPLES), np.asarray(curve.input, dtype=float))
    ys = np.asarray(curve(xs), dtype=float).reshape(len(xs), curve.dim)
    return [(float(ys[:, d].min()), float(ys[:, d].max())) for d in range(curve.dim)]


def inlay_label(curve_key: CurveKey) -> str | None:
    """` 3 points · 0…2 → 0…10`: what a curve spans, shown after its key; None when it is
    not usable (its findings say why)."""
    record = read_curve(curve_key.table, curve_key.path)
    if not record.usable:
        return None
    curve = record.to_curve()
    x0, x1 = (float(v) for v in curve.domain)
    outputs = ", ".join(f"{_g(low)}…{_g(high)}" for low, high in output_ranges(curve))
    points = curve.n_points
    return f"{points} point{'s' if points != 1 else ''} · {_g(x0)}…{_g(x1)} → {outputs}"


def string_at(line: str, column: int) -> tuple[int, int, str] | None:
    """(start, end, value) of the one-line string literal around a column of a line."""
    for match in _STRING.finditer(line):
        if match.start() <= column <= match.end():
            return match.start(), match.end(), match.group()[1:-1]
    return None


def name_hover(value: str, before: str) -> str | None:
    """What a behaviour or interpolation name means, when the string is the value of such a
    key (`before`: the line up to the string)."""
    meaning = MEANINGS.get(value)
    if meaning is None:
        return None
    pattern = _BEHAVIOUR_VALUE if value in BEHAVIOURS else _INTERPOLATION_VALUE
    if not pattern.search(before):
        return None
    kind = "interpolations" if value in INTERPOLATIONS else "behaviours"
    names = INTERPOLATIONS if value in INTERPOLATIONS else BEHAVIOURS
    return f"{meaning}\n\nThe {kind}: {', '.join(f'`{n}`' for n in names)}."


def noqa_code_at(line: str, column: int) -> tuple[int, int, str] | None:
    """(start, end, code) of a rule code or name under a column, inside a `noqa` comment."""
    match = _NOQA_CODES.search(line)
    if match is None:
        return None
    base = match.start("codes")
    for token in _TOKEN.finditer(match["codes"]):
        start, end = base + token.start(), base + token.end()
        if start <= column <= end:
            code = registry.code_of(token.group())
            return (start, end, code) if code is not None else None
    return None


def rule_hover(code: str) -> str:
    info = registry.info(code)
    fixable = " · fixable" if info.fixable else ""
    return f"**{code}** `{info.name}` ({info.severity}{fixable})\n\n{info.summary}"
