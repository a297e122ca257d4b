"""TC114 `regressive-tangent`: a handle that makes the curve run backwards in time."""

from __future__ import annotations

from collections.abc import Iterator
from itertools import islice
from operator import itemgetter, le
from typing import TYPE_CHECKING, Any

from ...core.diagnostics import Diagnostic, Edit, Fix
from ..base import CurveRule
from ..regression import SegmentCorrection, correct_segment, settled_handles

if TYPE_CHECKING:  # pragma: no cover
    from ...core.source import Span
    from ...facts.curvefacts import CurveFacts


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

    messages = {
        "overreach": "the handles of the bezier segment from point {first} to point {second}{of_dimension} reach "
        "{width_out:.3g} and {width_in:.3g} of its width, so the curve runs backwards in time; "
        "evaluation shortens them to {out_after:.3g} and {in_after:.3g} (OpenUSD keep-ratio)",
        "out-backwards": "the out handle of point {first}{of_dimension} lies before its point, so the curve runs "
        "backwards in time; evaluation moves it onto the point{and_shortens}",
        "in-backwards": "the in handle of point {second}{of_dimension} lies after its point, so the curve runs "
        "backwards in time; evaluation moves it onto the point{and_shortens}",
        "no-fix": "{message}; no fix is offered: handles written there would not evaluate the same",
    }
    fix_titles = {
        "exact": "move the handles to where evaluation puts them",
        "inside": "move the handles to just inside where evaluation puts them (the curve changes by a hair)",
    }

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
                    yield self._finding(facts, i, d, dimension, (y0, y1), correction)

    def _finding(
        self, facts: CurveFacts, i: int, d: int, dimension: int, outputs: tuple[Any, Any], c: SegmentCorrection
    ) -> Diagnostic:
        """The finding of segment i (0-based) in output dimension d; `outputs`: its points' outputs there."""
        first, second = i + 1, i + 2  # 1-based point numbers
        xs = facts.input.items
        width = xs[i + 1] - xs[i]
        of_dimension = f" (output dimension {d + 1})" if dimension > 1 else ""
        if c.overreach and not (c.out_backwards or c.in_backwards):
            at_out = c.width_out >= c.width_in
            message = self.message(
                "overreach",
                first=first,
                second=second,
                of_dimension=of_dimension,
                width_out=c.width_out,
                width_in=c.width_in,
                out_after=(c.out_handle[0] - facts.input.items[i]) / width,
                in_after=(facts.input.items[i + 1] - c.in_handle[0]) / width,
            )
        else:
            at_out = c.out_backwards
            message = self.message(
                "out-backwards" if at_out else "in-backwards",
                first=first,
                second=second,
                of_dimension=of_dimension,
                and_shortens=" and shortens the other handle" if c.overreach else "",
            )
        # the finding is at the handle's input; its fix edits the handle's two numbers (and
        # finds the second only when its edits are asked for: `_fix`)
        key = "out_tangent" if at_out else "in_tangent"
        span = facts.item_span(key, first if at_out else second, 2 * d + 1)
        ys = {i: outputs[0], i + 1: outputs[1]}
        settled = settled_handles((xs[i], ys[i]), (xs[i + 1], ys[i + 1]), c)
        if settled is None:
            message = self.message("no-fix", message=message)
            return self.at(facts, message, span)
        # Safe only when the written handles are exactly those evaluation uses now (then the
        # curve evaluates to the same numbers); on the fringe they are a little shorter: unsafe.
        exact = settled == (tuple(c.out_handle), tuple(c.in_handle))
        applicability = "safe" if exact else "unsafe"
        return self.at(
            facts,
            message,
            span,
            fix_later=lambda edits: self._fix(facts, i, d, settled, xs, ys, applicability, (key, span), edits=edits),
        )

    def _fix(
        self,
        facts: CurveFacts,
        i: int,
        d: int,
        settled,
        xs: list,
        ys: dict,
        applicability: str = "safe",
        found: tuple[str, Span | None] | None = None,
        *,
        edits: bool = True,
    ) -> Fix | None:
        """Edits that write the settled handles (see `settled_handles`) over the handles;
        `found`: a handle's table and where its input is, already looked up. Without `edits`,
        the fix comes without them: whether there is one is decided the same way, from whether
        the numbers have places (not where)."""
        made: list[Edit] = []
        changed = False
        for key, point, handle in (("out_tangent", i + 1, settled[0]), ("in_tangent", i + 2, settled[1])):
            row: Any = facts.tangent(key).rows[point - 1]
            if handle == (row[2 * d], row[2 * d + 1]):
                continue
            # a number of the handle differs (a handle's numbers are finite: `geometry_ok`)
            changed = True
            inners = (2 * d + 1, 2 * d + 2)
            if not edits:  # only whether the fix could be written is asked, not where
                if not facts.items_placed(key, point, inners):
                    return None
                continue
            if found is not None and found[0] == key:
                first, second = found[1], facts.item_span(key, point, inners[1])
            else:
                first, second = facts.item_spans(key, point, inners)
            if first is None or second is None:
                return None
            if handle == (xs[point - 1], ys[point - 1]):  # onto its point: the point's own numerals
                texts = (facts.item_text("input", point), _point_output_text(facts, point, d))
            else:
                texts = (_numeral(handle[0]), _numeral(handle[1]))
            for n, (value, span) in enumerate(((handle[0], first), (handle[1], second))):
                # A number that differs is written with a numeral that differs (each numeral
                # reads as one number): where the number is the same, nothing is written.
                if row[2 * d + n] != value:
                    made.append(Edit(span.path, span.start, span.end, texts[n]))
        if not changed:
            return None
        if not edits:  # the same for every finding: made once
            titled = _TITLED.get((type(self), applicability))
            if titled is None:
                titled = _TITLED[type(self), applicability] = self._titled_fix(applicability, ())
            return titled
        return self._titled_fix(applicability, tuple(made))

    def _titled_fix(self, applicability: str, edits: tuple[Edit, ...]) -> Fix:
        if applicability == "safe":
            return Fix(self.fix_title("exact"), edits)
        return Fix(self.fix_title("inside"), edits, applicability)


#: a fix without its edits, by rule class and applicability (a Fix does not change once made:
#: every finding shares it)
_TITLED: dict[tuple[type, str], Fix] = {}


def _numeral(value: float) -> str:
    """A float as a numeral that reads back exactly (shortest round-trip form)."""
    return repr(float(value))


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
