"""What a file means, and the proof that two loads of it mean the same (`meaning_changed`).

The proof a safe lint fix must pass, as black's `assert_equivalent` is for black: what a file
means is its curves as evaluated and the rest of its data model, so two loads mean the same when
every curve that evaluates before evaluates to exactly the same numbers after (value and slope,
at every knot, every midpoint and on a grid around the curve), no curve comes or goes, and
everything outside the curves is equal. Comparing the data models alone misses a rename that a
later `nil` (or an included one) undoes.

Pure Python at import; numpy (the evaluator) is imported only when a curve's table changed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..curves.reader import CurveRecord, read_curve
from ..data.model import Table, same_value
from ..facts.paths import find_curve_tables
from .differences import first_difference, shown

if TYPE_CHECKING:
    import numpy as np

    from ..curves.curve import Curve

#: Samples on each side of a curve's span, in widths of the span, and steps across the whole.
_REACH = 2.5
_STEPS = 96


def meaning_changed(before: Table, after: Table) -> str | None:
    """How `after` means something else than `before`, in words, or None when it means the
    same: every curve usable before is usable after and evaluates identically (`curve_changed`),
    no curve comes or goes, and the data outside the curves is equal. A curve that was unusable
    before (an error-level finding) has no evaluation to keep: fixing its error is allowed to
    make it usable. numpy is imported only when a curve's table changed."""
    outside = first_difference(before, after, curves_apart=True)
    if outside is not None:
        return shown(outside)
    curves_after = dict(find_curve_tables(after))
    for path, table in find_curve_tables(before):
        other = curves_after.pop(path, None)
        if other is None:
            return f"the curve `{path}`, which would be gone"
        if not same_value(table, other):
            problem = curve_changed(path, table, other)
            if problem is not None:
                return problem
    for path in curves_after:
        return f"`{path}`, which would become a curve"
    return None


def curve_changed(path: str, before: Table, after: Table) -> str | None:
    """How one curve evaluates differently after, in words (None: exactly the same numbers at
    every knot, midpoint and grid point, for the value and the slope)."""
    old, new = _record(before, path), _record(after, path)
    if not old.usable:
        return None
    if not new.usable:
        return f"the curve `{path}`, which would no longer evaluate ({new.errors[0].message})"
    if (old.pre, old.post) != (new.pre, new.post):
        return f"the behaviours of the curve `{path}` ({old.pre}/{old.post} would become {new.pre}/{new.post})"
    # Two short cuts, each a proof: the same numbers read (a key renamed, say) evaluate the same
    # without numpy; the same points, methods and corrected handles (what evaluation is built
    # from) evaluate the same without building the evaluation tables (a TC114 fix).
    shape = ("input", "output", "interpolation", "is_scalar")
    if all(_same_numbers(getattr(old, k), getattr(new, k)) for k in (*shape, "in_tangent", "out_tangent")):
        return None
    first, second = old.to_curve(), new.to_curve()
    if all(_same_numbers(getattr(old, k), getattr(new, k)) for k in shape):
        handles, others = first.corrected_handles(), second.corrected_handles()
        if handles is not None and others is not None and all(map(_same_array, handles, others)):
            return None
    points = sample_inputs(list(old.input or []) + list(new.input or []))
    for nu in (0, 1):
        a = _evaluated(first, points, nu)
        b = _evaluated(second, points, nu)
        if isinstance(a, str) or isinstance(b, str):
            if a != b:
                return f"the curve `{path}` (evaluation: {a if isinstance(a, str) else b})"
            continue
        for x, row, other in zip(points, a, b, strict=True):
            if len(row) != len(other) or not all(map(same_value, row, other)):
                what = "value" if nu == 0 else "slope"
                return (
                    f"the curve `{path}`: its {what} at {x!r} would be {_shown_row(other)} instead of {_shown_row(row)}"
                )
    return None


def _record(table: Table, path: str) -> CurveRecord:
    """The curve read for evaluation (the rules' fast path when it is plainly well formed)."""
    return read_curve(table, path, warnings=False)


def _same_numbers(a: object, b: object) -> bool:
    """Equal as evaluation reads them: numbers by value as floats (1 is 1.0; -0.0 is not 0.0),
    lists item by item, anything else by equality."""
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(map(_same_numbers, a, b))
    if (
        isinstance(a, (int, float))
        and isinstance(b, (int, float))
        and not isinstance(a, bool)
        and not isinstance(b, bool)
    ):
        return same_value(float(a), float(b))
    return a == b


def _same_array(a: np.ndarray, b: np.ndarray) -> bool:
    """Two arrays with the same shape, type and bits (-0.0 is not 0.0)."""
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def sample_inputs(knots: list[float]) -> list[float]:
    """Where two versions of a curve are compared: every knot, every midpoint, and an even grid
    from 2.5 spans before the first knot to 2.5 after the last (the behaviours repeat there)."""
    xs = sorted({float(x) for x in knots})
    if not xs:
        return []
    low, high = xs[0], xs[-1]
    width = high - low or 1.0
    start, stop = low - _REACH * width, high + _REACH * width
    grid = [start + (stop - start) * k / _STEPS for k in range(_STEPS + 1)]
    middles = [0.5 * (a + b) for a, b in zip(xs, xs[1:], strict=False)]
    return sorted(set(xs + middles + grid))


def _evaluated(curve: Curve, points: list[float], nu: int) -> list[list[float]] | str:
    """The curve at the points, a row of Python floats per point; the error's text when
    evaluation fails."""
    try:
        values = curve(points, nu=nu)
    except (ValueError, ArithmeticError) as error:
        return f"{type(error).__name__}: {error}"
    rows: list[list[float]] = values.reshape(len(points), -1).tolist()
    return rows


def _shown_row(row: list[float]) -> str:
    return repr(row[0]) if len(row) == 1 else "(" + ", ".join(map(repr, row)) + ")"


__all__ = ["curve_changed", "meaning_changed", "sample_inputs"]
