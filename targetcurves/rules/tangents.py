"""The Bezier handles of a curve: present where needed, of the right size, not regressive."""

from __future__ import annotations

from collections.abc import Iterator
from itertools import islice
from operator import itemgetter, le
from typing import TYPE_CHECKING, Any

from ..core.diagnostics import Diagnostic, Edit, Fix
from ..facts.curvefacts import ABSENT
from .base import CurveRule, plain_segment_methods
from .regression import SegmentCorrection, correct_segment, settled_handles

if TYPE_CHECKING:  # pragma: no cover
    from ..facts.curvefacts import CurveFacts, PlainCurve


class UnpairedTangent(CurveRule):
    """`in_tangent` without `out_tangent`, or the reverse.

    A Bezier segment uses the out handle of its first point and the in handle of its last, so
    the two tangent tables come together: give both or neither. The finding is at the key of
    the one that is there.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC102"
    name = "unpaired-tangent"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return (plain.in_tangent is ABSENT) == (plain.out_tangent is ABSENT)

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        has_in = facts.in_tangent.kind != "missing"
        has_out = facts.out_tangent.kind != "missing"
        if has_in != has_out:
            present, absent = ("in_tangent", "out_tangent") if has_in else ("out_tangent", "in_tangent")
            yield self.at(
                facts,
                f"`{present}` without `{absent}`: give both tangent tables or neither",
                facts.key_span(present),
            )


class MissingTangents(CurveRule):
    """A Bezier segment in a curve without tangents.

    A Bezier segment is shaped by the out handle of its first point and the in handle of its
    last, so a curve with a Bezier segment needs `in_tangent` and `out_tangent`. The finding is
    at the `"bezier"` that makes the segment (the curve's interpolation, or the first point
    whose own interpolation is `"bezier"`). A single-point curve has no segment and needs none.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC103"
    name = "missing-tangents"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        if plain.in_tangent is not ABSENT or plain.out_tangent is not ABSENT:
            return True
        segments = plain_segment_methods(plain)
        return segments is not None and "bezier" not in segments

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.has_tangents:
            return  # both present, or unpaired-tangent
        segments = facts.segment_methods
        if not segments or "bezier" not in segments:
            return
        message = "a bezier segment needs handles, but the curve has no `in_tangent` and `out_tangent`"
        if facts.interpolation.kind == "string":
            yield self.at(facts, message, facts.value_span("interpolation"))
            return
        point = segments.index("bezier") + 1
        yield self.at(
            facts,
            f"point {point} starts a bezier segment, but the curve has no `in_tangent` and `out_tangent`",
            facts.item_span("interpolation", point),
        )


class TangentSize(CurveRule):
    """A tangent sub-table without exactly 2·D numbers.

    Each point's handle is a table of 2·D numbers: for each output dimension d, the handle's
    absolute input and output, at positions 2d+1 and 2d+2 (so `{ x, y }` for a scalar curve,
    `{ x1, y1, x2, y2, x3, y3 }` for a 3-dimensional one). The finding is at each sub-table of
    the wrong size; when every sub-table of a table has the same wrong size (tangents written
    for another dimension), once, at the first.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0, 0 }, { 1, 1 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC104"
    name = "tangent-size"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        dimension = plain.dimension
        if not dimension:
            return False
        size = 2 * dimension
        for rows in (plain.in_tangent, plain.out_tangent):
            if rows is None or rows is not ABSENT and not all(map(size.__eq__, map(len, rows))):
                return False
        return True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        output = facts.output
        dimension = facts.dimension
        if (
            not dimension
            or output.mixed
            or not output.scalar
            and output.lengths.count(dimension) != len(output.lengths)
        ):
            return  # the outputs' own dimension is in question: output-dimension reports it
        size = 2 * dimension
        what = (
            "a scalar curve needs 2: the handle's input and output"
            if output.scalar
            else (f"a {dimension}-dimensional curve needs {size}: an input and an output per dimension")
        )
        for key in ("in_tangent", "out_tangent"):
            tangent = facts.tangent(key)
            if not tangent.is_table or tangent.lengths.count(size) == len(tangent.lengths):
                continue
            wrong = [(i, n) for i, n in enumerate(tangent.lengths, 1) if n is not None and n != size]
            if not wrong:
                continue
            rows = [n for n in tangent.lengths if n is not None]
            if len(wrong) > 1 and len(wrong) == len(rows) and len({n for _, n in wrong}) == 1:
                n = wrong[0][1]
                yield self.at(
                    facts,
                    f"every sub-table of `{key}` has {n} number{'s' if n != 1 else ''}, but {what}",
                    facts.item_span(key, wrong[0][0]),
                )
                continue
            for position, n in wrong:
                yield self.at(
                    facts,
                    f"{key} {position} has {n} number{'s' if n != 1 else ''}, but {what}",
                    facts.item_span(key, position),
                )


def _numeral(value: float) -> str:
    """A float as a numeral that reads back exactly (shortest round-trip form)."""
    return repr(float(value))


class RegressiveTangent(CurveRule):
    """A handle that makes the curve run backwards in time.

    A Bezier segment runs backwards (its input decreases for a while, so one input has
    several outputs) when a handle lies on the wrong side of its point, or when the two
    handles together reach too far across the segment. Evaluation corrects such handles, as
    OpenUSD does, so the curve and its USD export agree: a handle on the wrong side collapses
    onto its point, and handles that overreach are shortened by OpenUSD Ts's anti-regression
    rule "Keep Ratio" (both keep their slope and their ratio of lengths, and are shortened
    until the segment has at most a single vertical tangent). The finding is at the input of
    the handle at fault (for an overreach, the longer one); the fix writes the corrected
    handles, so the file says what is evaluated; written with every digit, they evaluate to
    exactly the same numbers, and the fix is safe. Where one handle is far shorter than the
    other, OpenUSD's own result would be corrected again when read, so the fix shortens both a
    little more (typically by a millionth) until they are evaluated as written: that changes
    the curve by a hair, so that fix is unsafe (`--unsafe-fixes`); where even that would move a
    handle by more than a thousandth of the segment (a nearly zero handle that Keep Ratio
    flips to the wrong side), no fix is offered: that segment needs a person.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.5, 1 } }
      out_tangent = { { 1.5, 0 }, { 1, 1 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.5, 1 } }
      out_tangent = { { 0.5, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC114"
    name = "regressive-tangent"
    severity = "warning"
    fixable = True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if not facts.has_tangents or not facts.geometry_ok:
            return
        segments = facts.segment_methods or []
        if "bezier" not in segments:
            return
        xs = facts.input.items
        dimension = facts.dimension
        assert dimension is not None  # geometry_ok
        scalar = facts.output.scalar
        ys: list[Any] = facts.output.items if scalar else facts.output.rows
        ins: list[Any] = facts.in_tangent.rows
        outs: list[Any] = facts.out_tangent.rows
        for d in range(dimension):
            if _handles_inside(xs, ins, outs, 2 * d):
                continue  # the common case, decided in C: every handle within its segment
            for i, method in enumerate(segments):
                if method != "bezier":
                    continue
                x0, x1 = xs[i], xs[i + 1]
                out_row, in_row = outs[i], ins[i + 1]
                ox, ix = out_row[2 * d], in_row[2 * d]
                if x0 <= ox <= x1 and x0 <= ix <= x1:
                    continue
                y0 = ys[i] if scalar else ys[i][d]
                y1 = ys[i + 1] if scalar else ys[i + 1][d]
                correction = correct_segment((x0, y0), (ox, out_row[2 * d + 1]), (ix, in_row[2 * d + 1]), (x1, y1))
                if correction is not None:
                    yield self._finding(facts, i, d, dimension, x1 - x0, correction)

    def _finding(
        self, facts: CurveFacts, i: int, d: int, dimension: int, width: float, c: SegmentCorrection
    ) -> Diagnostic:
        first, second = i + 1, i + 2  # 1-based point numbers
        of_dimension = f" (output dimension {d + 1})" if dimension > 1 else ""
        if c.overreach and not (c.out_backwards or c.in_backwards):
            at_out = c.width_out >= c.width_in
            message = (
                f"the handles of the bezier segment from point {first} to point {second}{of_dimension} reach "
                f"{c.width_out:.3g} and {c.width_in:.3g} of its width, so the curve runs backwards in time; "
                f"evaluation shortens them to {_width(c.out_handle[0] - facts.input.items[i], width)} and "
                f"{_width(facts.input.items[i + 1] - c.in_handle[0], width)} (OpenUSD keep-ratio)"
            )
        else:
            at_out = c.out_backwards
            if at_out:
                side = f"the out handle of point {first}{of_dimension} lies before its point"
            else:
                side = f"the in handle of point {second}{of_dimension} lies after its point"
            message = f"{side}, so the curve runs backwards in time; evaluation moves it onto the point"
            if c.overreach:
                message += " and shortens the other handle"
        span = (
            facts.item_span("out_tangent", first, 2 * d + 1)
            if at_out
            else facts.item_span("in_tangent", second, 2 * d + 1)
        )
        xs = facts.input.items
        rows: list[Any] = facts.output.rows
        ys = {p: facts.output.items[p] if facts.output.scalar else rows[p][d] for p in (i, i + 1)}
        settled = settled_handles((xs[i], ys[i]), (xs[i + 1], ys[i + 1]), c)
        if settled is None:
            message += "; no fix is offered: handles written there would not evaluate the same"
            return self.at(facts, message, span)
        # Safe only when the written handles are exactly those evaluation uses now (then the
        # curve evaluates to the same numbers); on the fringe they are a little shorter: unsafe.
        exact = settled == (tuple(c.out_handle), tuple(c.in_handle))
        applicability = "safe" if exact else "unsafe"
        return self.at(facts, message, span, fix_later=lambda: self._fix(facts, i, d, settled, xs, ys, applicability))

    def _fix(
        self, facts: CurveFacts, i: int, d: int, settled, xs: list, ys: dict, applicability: str = "safe"
    ) -> Fix | None:
        """Edits that write the settled handles (see `settled_handles`) over the handles."""
        edits = []
        for key, point, handle in (("out_tangent", i + 1, settled[0]), ("in_tangent", i + 2, settled[1])):
            row: Any = facts.tangent(key).rows[point - 1]
            if handle == (row[2 * d], row[2 * d + 1]):
                continue
            if handle == (xs[point - 1], ys[point - 1]):  # onto its point: the point's own numerals
                texts = (facts.item_text("input", point), _point_output_text(facts, point, d))
            else:
                texts = (_numeral(handle[0]), _numeral(handle[1]))
            for inner, text, value in zip((2 * d + 1, 2 * d + 2), texts, handle, strict=True):
                span = facts.item_span(key, point, inner)
                if span is None:
                    return None
                if row[inner - 1] != value and span.text != text:
                    edits.append(Edit(span.path, span.start, span.end, text))
        if not edits:
            return None
        if applicability == "safe":
            return Fix("move the handles to where evaluation puts them", tuple(edits))
        return Fix(
            "move the handles to just inside where evaluation puts them (the curve changes by a hair)",
            tuple(edits),
            applicability,
        )


def _handles_inside(xs: list, ins: list, outs: list, column: int) -> bool:
    """x_i <= out handle of point i <= x_{i+1} and x_i <= in handle of point i+1 <= x_{i+1}
    for every segment i: such handles neither point backwards nor overreach."""
    get = itemgetter(column)
    out_x = list(map(get, outs))
    in_x = list(map(get, ins))
    return (
        all(map(le, xs, out_x[:-1]))
        and all(map(le, out_x[:-1], islice(xs, 1, None)))
        and all(map(le, xs, in_x[1:]))
        and all(map(le, in_x[1:], islice(xs, 1, None)))
    )


def _point_output_text(facts: CurveFacts, point: int, d: int) -> str:
    if facts.output.scalar:
        return facts.item_text("output", point)
    return facts.item_text("output", point, d + 1)


def _width(length: float, width: float) -> str:
    return f"{length / width:.3g}"


class UnusedTangents(CurveRule):
    """Tangents on a curve with no Bezier interpolation.

    Handles shape Bezier segments only; on a step or linear curve `in_tangent` and
    `out_tangent` have no effect, which usually means the interpolation was meant to be
    `"bezier"`, or the tangents are left over. A single-point curve whose interpolation is
    `"bezier"` keeps its tangents without a finding: editors write them so, and they take
    effect as soon as a second point is added. The finding is at the first tangent key.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC115"
    name = "unused-tangents"
    severity = "warning"

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.in_tangent.kind == "missing" or facts.out_tangent.kind == "missing":
            return
        interpolation = facts.interpolation
        if interpolation.kind == "wrong-type" or facts.unknown_interpolations:
            return  # what was meant is unclear: wrong-type / unknown-interpolation say so
        if interpolation.kind == "string":
            if interpolation.value == "bezier":
                return
            why = f"the curve's interpolation is {interpolation.value}"
        elif interpolation.kind == "table":
            if "bezier" in interpolation.items:
                return
            why = "no point's interpolation is bezier"
        else:
            why = "the curve's interpolation is linear (the default)"
        first = next(k for k in facts.table if k in ("in_tangent", "out_tangent"))
        yield self.at(facts, f"the tangents have no effect: {why}", facts.key_span(first))
