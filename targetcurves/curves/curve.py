"""The numeric curve model and its exact, vectorised evaluator (docs/curves.md).

A :class:`Curve` validates its points once, corrects regressive Bezier handles with the rule
OpenUSD's Ts library applies when it evaluates a spline, and precomputes per-segment tables
(on the first evaluation), in the manner of ``scipy.interpolate.PPoly``: evaluating is then
vectorised numpy.

How evaluation works (see docs/curves.md for the semantics):

* The curve's input range is cut into *cells*: one per step, linear or "hermite-equivalent"
  segment (a Bezier segment whose input handles sit at 1/3 and 2/3, or whose four control points
  are collinear: its value is a cubic, or a straight line, in x), several per other Bezier
  segment, plus one zero-width cell at the last point. A cell is found in O(1) by a uniform
  bucket table with a few exact corrections (equivalent to ``np.searchsorted(..., "right")``).
* In a general Bezier cell, t with X(t) = x is found by a polynomial guess of t(x) fitted at
  construction, then two Newton steps. The guess of every cell is certified: its sampled
  error E must satisfy ``K (K E^2)^2 <= 1e-16`` with ``K = max|X''| / (2 min X')`` (the Newton
  error bound), else the cell is split, and a cell still failing at the depth limit (next to a
  vertical tangent) is marked *hard*: queries landing in it are solved by a bracketed
  Newton-bisection iteration to machine precision instead. The answer is exact to ~1e-15 of t.
* Queries are processed in cache-sized chunks; dimensions share the cell search, and dimensions
  whose input handles agree share the t solve.

numpy only; no scipy, no usd-core.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Final, NamedTuple

import numpy as np

from ..core.diagnostics import Diagnostic
from ..data.model import Table
from ..facts.constants import BEHAVIOURS, INTERPOLATIONS
from ..facts.curvefacts import CurveError, CurveFacts
from ..facts.keepratio import correct_handles
from ..facts.methods import point_methods, segment_methods
from ..rules import check_curve, get_rule, plainly_fine

__all__ = ["BEHAVIOURS", "INTERPOLATIONS", "Curve", "CurveError", "HandleCorrection", "curve_table"]


# A Bezier segment is treated as a polynomial in x when its input handles sit at 1/3 and 2/3
# of the segment to within this fraction of the segment width, or within 4 ulps of the inputs
# but never more than _HERMITE_MAX of the width (the t error is below half of it).
_HERMITE_TOL = 1e-14
_HERMITE_MAX = 1e-12
# Collinear control points (the segment is a straight line): allowed deviation of a handle
# from the chord, relative to the segment's value extent.
_COLLINEAR_TOL = 1e-14

_CHUNK = 16384  # queries per block: keeps the temporaries in L1/L2
_GUESS_DEGREE = 5  # quintic Hermite guess of t(x) in a general Bezier cell
_INITIAL_CELLS = 4  # cells per general Bezier segment before refinement
_MAX_DEPTH = 8  # bisections of a cell before it is left "hard"
_SAMPLES = 16  # interior samples that certify a cell's guess
_NEWTON_STEPS = 2  # Newton steps after the guess (1 or 2: the certified bound follows)
_NEWTON_TOL = 1e-16  # required bound on the t error after the Newton steps
# ``take`` with ``out=`` in its default mode ("raise") buffers the output to avoid partial writes,
# which nearly doubles its cost here; every index the evaluator gathers with is a valid cell (or
# bucket) by construction, so the hot path gathers in "clip" mode (same result, no buffer).
_CLIP: Final = "clip"


def curve_table(
    input: Any,
    output: Any,
    in_tangent: Any = None,
    out_tangent: Any = None,
    interpolation: Any = "linear",
    pre: Any = "constant",
    post: Any = "constant",
) -> Table:
    """The curve table (`targetcurves.data.model.Table`) that `Curve`'s arguments stand for, as a
    file would hold it, for the rules to judge (numpy arrays become nested tables)."""
    table = Table()
    for key, value in (
        ("input", input),
        ("output", output),
        ("in_tangent", in_tangent),
        ("out_tangent", out_tangent),
        ("interpolation", interpolation),
        ("pre_behaviour", pre),
        ("post_behaviour", post),
    ):
        if value is None and key in ("interpolation", "pre_behaviour", "post_behaviour"):
            raise CurveError("", [Diagnostic(get_rule("wrong-type").code, f"`{key}` must be a string, not None")])
        if value is not None:
            table.set(key, _table_value(value))
    return table


def _table_value(value: Any) -> Any:
    """A value as a table holds it: sequences and arrays become Tables, numpy scalars numbers."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fiu" and value.ndim <= 2:  # numbers: no element needs converting
            items = value.tolist()
            return Table(items) if value.ndim == 1 else Table.from_rows(items)
        value = value.tolist()
    elif isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return Table([_table_value(item) for item in value])
    return value


class HandleCorrection(NamedTuple):
    """A Bezier segment (and output dimension) whose handles were corrected for evaluation.

    ``out_backwards``: the out handle of point ``segment`` lay before its point (collapsed onto
    it). ``in_backwards``: the in handle of point ``segment + 1`` lay after its point (collapsed).
    ``overreach``: the handles were shortened by Ts's anti-regression "Keep Ratio" rule.
    ``out_handle`` / ``in_handle``: the corrected absolute handles (input, output) as used.
    """

    segment: int
    dim: int
    out_backwards: bool
    in_backwards: bool
    overreach: bool
    out_handle: tuple[float, float]
    in_handle: tuple[float, float]


class NotNumbersError(TypeError, ValueError):
    """Numbers were expected and something else came (None, a string): a TypeError, and a
    ValueError as the API's invalid arguments have always been."""


def _float_array(value: Any, what: str) -> np.ndarray:
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{what} must be numbers, not a string")  # noqa: TRY004 - the API's error
    try:
        arr = np.array(value, dtype=float)
    except OverflowError:  # a Python int beyond any float: 10**400
        raise ValueError(f"{what} must contain only finite numbers (one is too large for a float)") from None
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must contain only numbers ({exc})") from None
    probe = np.asarray(value)
    if probe.dtype == bool:
        raise ValueError(f"{what} must contain numbers, not booleans")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must contain only finite numbers")
    return arr


def _shown(value: Any) -> str:
    """A value in a message as Python writes it: numpy's scalars as the Python value they hold."""
    if isinstance(value, np.generic):
        value = value.item()
    return repr(value)


def _inputs(x: Any) -> np.ndarray:
    """The inputs of an evaluation as floats: numbers or arrays of them, nothing else (a string
    or None is a TypeError, not a number parsed or a NaN made up)."""
    if x is None or isinstance(x, (str, bytes)):
        raise NotNumbersError(f"x must be a number or an array of numbers, not {type(x).__name__}")
    probe = np.asarray(x)
    if probe.dtype.kind in "iuf":
        return probe.astype(float, copy=False)
    if probe.dtype.kind == "O":
        odd = [v for v in probe.ravel() if v is None or isinstance(v, (str, bytes, bool))]
        if odd:
            raise NotNumbersError(f"x must be numbers, not {type(odd[0]).__name__}")
        try:
            return np.asarray(x, dtype=float)
        except OverflowError:
            raise ValueError("x must be finite numbers (one is too large for a float)") from None
        except (TypeError, ValueError) as exc:
            raise NotNumbersError(f"x must be numbers ({exc})") from None
    names = {"b": "booleans", "U": "strings", "S": "bytes", "c": "complex numbers"}
    kind = names.get(probe.dtype.kind, str(probe.dtype))
    raise NotNumbersError(f"x must be numbers, not {kind}")


_MAX: Final = float(np.finfo(float).max)
# Inputs below 2^1020 leave room for every difference, period and loop hop of the evaluation;
# values below 2^1017 for the power-form coefficients of a Bezier segment (at most 12 times
# the largest value) and the behaviours' sums (docs/curves.md#near-the-float-limits).
_X_LIMIT: Final = 1020
_Y_LIMIT: Final = 1017


def _scale(limit: int, *parts: np.ndarray | None) -> float:
    """The power of two (at most 1) that brings every number of `parts` below 2^limit."""
    largest = max((float(np.max(np.abs(p), initial=0.0)) for p in parts if p is not None), default=0.0)
    exponent = math.frexp(largest)[1]  # largest < 2^exponent
    return math.ldexp(1.0, limit - exponent) if exponent > limit else 1.0


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr, dtype=float)
    arr.flags.writeable = False
    return arr


def _solve_monotone(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, t: np.ndarray, lo: Any, hi: Any, max_iter: int = 200
) -> np.ndarray:
    """Solve ((a t + b) t + c) t + d = 0 for t in [lo, hi], the cubic non-decreasing there.

    Vectorised bracketed Newton-bisection: a Newton step that leaves the bracket is replaced by
    a bisection, and every sixth step bisects anyway, so the bracket always shrinks. Converges
    to machine precision (the loop runs on the unconverged elements only).
    """
    a = np.asarray(a, dtype=float)
    shape = a.shape
    a = a.ravel()
    b = np.broadcast_to(b, shape).ravel()
    c = np.broadcast_to(c, shape).ravel()
    d = np.broadcast_to(d, shape).ravel()
    lo = np.array(np.broadcast_to(lo, shape), dtype=float).ravel()
    hi = np.array(np.broadcast_to(hi, shape), dtype=float).ravel()
    t = np.array(np.broadcast_to(t, shape), dtype=float).ravel()
    bad = ~np.isfinite(t)
    t[bad] = 0.5 * (lo[bad] + hi[bad])
    np.clip(t, lo, hi, out=t)
    result = t.copy()
    idx = np.arange(t.size)
    with np.errstate(all="ignore"):
        for it in range(max_iter):
            if idx.size == 0:
                break
            f = ((a * t + b) * t + c) * t + d
            fp = (3.0 * a * t + 2.0 * b) * t + c
            lo = np.where(f < 0, t, lo)
            hi = np.where(f > 0, t, hi)
            tn = t - f / fp
            ok = (tn > lo) & (tn < hi)
            if it % 6 == 5:
                ok[:] = False
            tn = np.where(ok, tn, 0.5 * (lo + hi))
            done = (
                (f == 0)
                | (np.abs(tn - t) <= 1e-16 * np.maximum(1.0, np.abs(t)))
                | (hi - lo <= 2.3e-16 * np.maximum(1.0, np.abs(tn)))
            )
            final = np.where(f == 0, t, tn)
            result[idx[done]] = final[done]
            keep = ~done
            idx = idx[keep]
            a, b, c, d, lo, hi, t = a[keep], b[keep], c[keep], d[keep], lo[keep], hi[keep], tn[keep]
        if idx.size:
            result[idx] = t
    return result.reshape(shape)


def _hermite_quintic(
    f0: np.ndarray, f1: np.ndarray, d0: np.ndarray, d1: np.ndarray, s0: np.ndarray, s1: np.ndarray
) -> np.ndarray:
    """Coefficients c0..c5 (last axis) of the quintic on z in [0, 1] with the given values,
    first and second derivatives at 0 and 1."""
    c0, c1, c2 = f0, d0, 0.5 * s0
    A = f1 - c0 - c1 - c2
    B = d1 - c1 - 2.0 * c2
    C = s1 - 2.0 * c2
    c3 = 10.0 * A - 4.0 * B + 0.5 * C
    c4 = -15.0 * A + 7.0 * B - C
    c5 = 6.0 * A - 3.0 * B + 0.5 * C
    return np.stack([c0, c1, c2, c3, c4, c5], axis=-1)


def _hermite_cubic(f0: np.ndarray, f1: np.ndarray, d0: np.ndarray, d1: np.ndarray) -> np.ndarray:
    """Coefficients c0..c3 (last axis) of the cubic on z in [0, 1] with the given values and
    first derivatives at 0 and 1."""
    A = f1 - f0 - d0
    B = d1 - d0
    return np.stack([f0, d0, 3.0 * A - B, B - 2.0 * A], axis=-1)


def _horner(coefs: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Evaluate sum coefs[..., k] z^k (coefs on the last axis)."""
    r: np.ndarray = coefs[..., -1] * np.ones_like(z)
    for k in range(coefs.shape[-1] - 2, -1, -1):
        r = r * z + coefs[..., k]
    return r


def _solve_normalised(A: np.ndarray, B: np.ndarray, C: np.ndarray, s: np.ndarray) -> np.ndarray:
    """t in [0, 1] with A t^3 + B t^2 + C t = s (normalised segment: x(0) = 0, x(1) = 1)."""
    t = _solve_monotone(A, B, C, -s, np.clip(s, 0.0, 1.0), 0.0, 1.0)
    t = np.where(s <= 0.0, 0.0, t)
    return np.where(s >= 1.0, 1.0, t)


def _certify(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, sa: np.ndarray, sb: np.ndarray, ta: np.ndarray, tb: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Fit and certify the guess of t(s) on cells [sa, sb] of normalised segments
    x(t) = A t^3 + B t^2 + C t (x and s in units of the segment width), t(sa) = ta, t(sb) = tb.

    The guess is the quintic Hermite interpolant of t(s) (values, dt/ds, d2t/ds2 at the cell's
    ends); its error E is sampled at points chosen in t (so that their s needs no solve). Two
    Newton steps then leave at most K (K E^2)^2 with K = max|x''| / (2 min x') over the
    t-interval widened by E. Returns (passed, coefficients in z = (s - sa)/(sb - sa)).
    """
    grid = np.linspace(0.0, 1.0, _SAMPLES + 2)[1:-1]
    ds = sb - sa
    with np.errstate(all="ignore"):
        xpa = (3.0 * A * ta + 2.0 * B) * ta + C
        xpb = (3.0 * A * tb + 2.0 * B) * tb + C
        xppa = 6.0 * A * ta + 2.0 * B
        xppb = 6.0 * A * tb + 2.0 * B
        # dt/ds = 1/x', d2t/ds2 = -x''/x'^3; in z: times ds, ds^2
        if _GUESS_DEGREE == 5:
            coefs = _hermite_quintic(ta, tb, ds / xpa, ds / xpb, -xppa / xpa**3 * ds * ds, -xppb / xpb**3 * ds * ds)
        else:
            coefs = _hermite_cubic(ta, tb, ds / xpa, ds / xpb)
        ends_ok = (xpa > 0) & (xpb > 0) & np.all(np.isfinite(coefs), axis=-1)
        linear = np.zeros_like(coefs)
        linear[:, 0] = ta
        linear[:, 1] = tb - ta
        coefs = np.where(ends_ok[:, None], coefs, linear)
        tt = ta[:, None] + (tb - ta)[:, None] * grid[None, :]
        A2, B2, C2 = A[:, None], B[:, None], C[:, None]
        ss = ((A2 * tt + B2) * tt + C2) * tt
        z = (ss - sa[:, None]) / ds[:, None]
        err = np.max(np.abs(_horner(coefs[:, None, :], z) - tt), axis=1)
        E = 2.0 * err + 4e-16
        lo, hi = ta - E, tb + E
        # min of x' = 3A t^2 + 2B t + C over [lo, hi]; max |x''| (linear) at the ends
        m1 = np.minimum((3.0 * A * lo + 2.0 * B) * lo + C, (3.0 * A * hi + 2.0 * B) * hi + C)
        tv = np.where(A > 0, -B / (3.0 * A), np.nan)
        inside = (A > 0) & (tv > lo) & (tv < hi)
        m1 = np.where(inside, np.minimum(m1, (3.0 * A * tv + 2.0 * B) * tv + C), m1)
        M2 = np.maximum(np.abs(6.0 * A * lo + 2.0 * B), np.abs(6.0 * A * hi + 2.0 * B))
        K = M2 / (2.0 * m1)
        e1 = K * E * E
        bound = e1 if _NEWTON_STEPS == 1 else K * e1 * e1
        passed = ends_ok & (m1 > 0) & np.isfinite(err) & (K * E <= 0.5) & (bound <= _NEWTON_TOL)
    return passed, coefs


def segment_coefficients(
    xs: np.ndarray,
    Y: np.ndarray,
    h: np.ndarray,
    seg_interp: tuple[str, ...],
    bi: np.ndarray,
    handles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The power-form coefficients of every segment and dimension: Y(t) = ya t^3 + yb t^2 + yc t
    + yd, and X(t)/h - x_i = XA t^3 + XB t^2 + XC t (t itself but in a general Bezier segment),
    and which segments are general (X not linear in t). `bi`: the Bezier segments, `handles`:
    their corrected handles (P1x, P1y, P2x, P2y)."""
    S, D = h.size, Y.shape[1]
    interp = np.array(seg_interp)
    is_lin = interp == "linear"
    y0, y1 = Y[:-1], Y[1:]
    # power-form coefficients of Y(t) per segment and dim: Y = ya t^3 + yb t^2 + yc t + yd
    ya = np.zeros((S, D))
    yb = np.zeros((S, D))
    yc = np.where(is_lin[:, None], y1 - y0, 0.0)
    yd = y0.copy()
    # normalised X(t)/h - x_i per segment and dim (linear: t)
    XA = np.zeros((S, D))
    XB = np.zeros((S, D))
    XC = np.ones((S, D))
    general = np.zeros(S, dtype=bool)

    if bi.size:
        assert handles is not None  # corrected in _setup for every Bezier segment
        P1x, P1y, P2x, P2y = handles
        xa_, xb_ = xs[bi][:, None], xs[bi + 1][:, None]
        hb = h[bi][:, None]
        ya0, ya1 = Y[bi], Y[bi + 1]
        # collinear: both handles on the chord -> a straight line in x
        chord = (ya1 - ya0) / hb
        dev1 = np.abs(P1y - (ya0 + chord * (P1x - xa_)))
        dev2 = np.abs(P2y - (ya0 + chord * (P2x - xa_)))
        extent = np.maximum.reduce([np.abs(ya1 - ya0), np.abs(P1y - ya0), np.abs(P2y - ya0)])
        scale = extent + 4 * np.finfo(float).eps * np.maximum(np.abs(ya0), np.abs(ya1))
        line = (dev1 <= _COLLINEAR_TOL * scale) & (dev2 <= _COLLINEAR_TOL * scale)
        # handles at 1/3 and 2/3 up to the rounding of the coordinates (a few ulps of the
        # inputs, at most 1e-12 of the width): X(t) is then linear to within that
        ulp = 4.0 * np.spacing(np.maximum(np.abs(xa_), np.abs(xb_))) / hb
        tol = np.clip(ulp, _HERMITE_TOL, _HERMITE_MAX)
        dev1 = np.abs((P1x - xa_) - hb / 3.0) / hb
        dev2 = np.abs((xb_ - P2x) - hb / 3.0) / hb
        herm = (dev1 <= tol) & (dev2 <= tol)
        # Bezier power form (as Ts's _Cubic::FromPoints)
        by_a = -ya0 + 3 * P1y - 3 * P2y + ya1
        by_b = 3 * ya0 - 6 * P1y + 3 * P2y
        by_c = -3 * ya0 + 3 * P1y
        ya[bi] = np.where(line, 0.0, by_a)
        yb[bi] = np.where(line, 0.0, by_b)
        yc[bi] = np.where(line, ya1 - ya0, by_c)
        gen = ~(line | herm)
        p1n = (P1x - xa_) / hb
        p2n = (P2x - xa_) / hb
        XA[bi] = np.where(gen, 3 * p1n - 3 * p2n + 1.0, 0.0)
        XB[bi] = np.where(gen, -6 * p1n + 3 * p2n, 0.0)
        XC[bi] = np.where(gen, 3 * p1n, 1.0)
        general[bi] = np.any(gen, axis=1)
    return ya, yb, yc, yd, XA, XB, XC, general


def dimension_groups(XA: np.ndarray, XB: np.ndarray, XC: np.ndarray, gs: np.ndarray) -> list[list[int]]:
    """Groups of dimensions whose X(t) is the same in every general segment `gs` (they share
    the t solve)."""
    D = XA.shape[1]
    groups: list[list[int]] = []
    keys: dict[bytes, int] = {}
    for d in range(D):
        key = np.stack([XA[gs, d], XB[gs, d], XC[gs, d]]).tobytes()
        if key in keys:
            groups[keys[key]].append(d)
        else:
            keys[key] = len(groups)
            groups.append([d])
    return groups


def refined_cells(
    general: np.ndarray, gs: np.ndarray, groups: list[list[int]], XA: np.ndarray, XB: np.ndarray, XC: np.ndarray
) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
    """The cells (segment, sa, sb) in normalised segment coordinates: one per segment that is
    not general, and for the general ones `_INITIAL_CELLS` each, bisected until the guess of
    t(x) in every cell is certified (or the depth or the budget is spent)."""
    cell_seg = [np.flatnonzero(~general)]
    cell_sa = [np.zeros(cell_seg[0].size)]
    cell_sb = [np.ones(cell_seg[0].size)]
    if gs.size:
        m0 = _INITIAL_CELLS
        cs = np.repeat(gs, m0)
        sa = np.tile(np.arange(m0) / m0, gs.size)
        sb = np.tile(np.arange(1, m0 + 1) / m0, gs.size)
        budget = 32 * gs.size + 4096
        for depth in range(_MAX_DEPTH + 1):
            ok = np.ones(cs.size, dtype=bool)
            for g in groups:
                d = g[0]
                A, B, C = XA[cs, d], XB[cs, d], XC[cs, d]
                tab = _solve_normalised(
                    np.concatenate([A, A]), np.concatenate([B, B]), np.concatenate([C, C]), np.concatenate([sa, sb])
                )
                p, _ = _certify(A, B, C, sa, sb, tab[: cs.size], tab[cs.size :])
                ok &= p
            total = sum(x.size for x in cell_seg) + cs.size
            if depth == _MAX_DEPTH or total + np.count_nonzero(~ok) > budget:
                ok[:] = True
            cell_seg.append(cs[ok])
            cell_sa.append(sa[ok])
            cell_sb.append(sb[ok])
            bad = ~ok
            if not bad.any():
                break
            mid = 0.5 * (sa[bad] + sb[bad])
            cs = np.concatenate([cs[bad], cs[bad]])
            sa, sb = np.concatenate([sa[bad], mid]), np.concatenate([mid, sb[bad]])
    return cell_seg, cell_sa, cell_sb


class _Work:
    """Preallocated per-call work buffers for one chunk."""

    __slots__ = ("a", "a3", "b", "b1", "b2", "c", "d", "f1", "f2", "f3", "i1", "j", "r", "t", "u")
    a: np.ndarray
    a3: np.ndarray
    b: np.ndarray
    b1: np.ndarray
    b2: np.ndarray
    c: np.ndarray
    d: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    f3: np.ndarray
    i1: np.ndarray
    j: np.ndarray
    r: np.ndarray
    t: np.ndarray
    u: np.ndarray

    def __init__(self, k: int) -> None:
        self.j = np.empty(k, dtype=np.intp)
        self.i1 = np.empty(k, dtype=np.intp)
        self.b1 = np.empty(k, dtype=bool)
        for name in ("f1", "f2", "f3", "u", "r", "t", "a", "b", "c", "a3", "b2", "d"):
            setattr(self, name, np.empty(k))


class _Group:
    """Dimensions that share X(t) in every cell (and so the t solve)."""

    __slots__ = ("a", "a3", "b", "b2", "c", "d", "dims", "g", "hard", "hard_any")
    a: np.ndarray
    a3: np.ndarray
    b: np.ndarray
    b2: np.ndarray
    c: np.ndarray
    d: np.ndarray
    #: the output dimensions of the group
    dims: list[int]
    #: the guess's polynomial coefficients per cell, low to high
    g: tuple[np.ndarray, ...]
    hard: np.ndarray
    hard_any: bool


class Curve:
    """A Targetware curve: points, interpolation, handles and out-of-range behaviours.

    ``input``: n numbers, strictly increasing (n >= 1). ``output``: shape (n,) for a scalar
    curve or (n, D) for a D-dimensional one. ``in_tangent`` / ``out_tangent``: None or shape
    (n, 2*D): the absolute handle positions, per dimension d the pair (input, output) at columns
    2d, 2d+1. ``interpolation``: "step", "linear", "bezier", or a sequence of n of them (point
    i's method governs segment i). ``pre`` / ``post``: "constant", "gradient", "cycle",
    "oscillate", "cycle_relative".

    ``Curve(...)`` asks the curve rules (docs/rules/) whether the arguments are a valid curve,
    exactly as `targetcurves lint` would for the same table: an error-level finding raises
    ``CurveError`` (a ``ValueError`` carrying the findings). ``Curve.construct_fast(...)``
    builds without asking, for data the rules have already accepted (a usable
    ``CurveRecord``).

    ``curve(x, nu=0)`` evaluates (``nu=1``: the first derivative); see docs/curves.md.
    The class is a thin shell over functions of plain arrays: handle correction is
    `targetcurves.facts.keepratio.correct_handles`; on first evaluation `segment_coefficients`,
    `dimension_groups` and `refined_cells` build the tables, `_make_bucket` the O(1) cell
    search; `_search`, `_solve_t` and `_core` evaluate in cache-sized chunks.
    """

    # Set by _setup, and by _build_tables on first evaluation.
    _D: int
    _handles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None
    _corr_arrays: tuple[np.ndarray, ...] | None
    _Yt: list[tuple[np.ndarray, ...]]
    _P: list[tuple[np.ndarray, ...]] | None
    _groups: list[_Group]
    _bucket: tuple[float, float, np.ndarray, int] | None

    def __init__(
        self,
        input: Any,
        output: Any,
        in_tangent: Any = None,
        out_tangent: Any = None,
        interpolation: str | Sequence[str] = "linear",
        pre: str = "constant",
        post: str = "constant",
        *,
        name: str | None = None,
    ) -> None:
        table = curve_table(input, output, in_tangent, out_tangent, interpolation, pre, post)
        if not plainly_fine(table):
            errors = [d for d in check_curve(CurveFacts(table, name or "")) if d.severity == "error"]
            if errors:
                raise CurveError(name or "", errors)
        self._setup(input, output, in_tangent, out_tangent, interpolation, pre, post, name)

    @classmethod
    def construct_fast(
        cls,
        input: Any,
        output: Any,
        in_tangent: Any = None,
        out_tangent: Any = None,
        interpolation: str | Sequence[str] = "linear",
        pre: str = "constant",
        post: str = "constant",
        *,
        name: str | None = None,
    ) -> Curve:
        """A curve from arguments the rules have already accepted, without asking them again
        (as scipy's ``PPoly.construct_fast``). Arguments that are not a valid curve give
        undefined results: use ``Curve(...)`` for anything not read by `targetcurves.curves.reader`."""
        curve = cls.__new__(cls)
        curve._setup(input, output, in_tangent, out_tangent, interpolation, pre, post, name)
        return curve

    def _setup(
        self,
        input: Any,
        output: Any,
        in_tangent: Any,
        out_tangent: Any,
        interpolation: str | Sequence[str],
        pre: str,
        post: str,
        name: str | None,
    ) -> None:
        xs = np.array(input, dtype=float)
        n = xs.size
        ys = np.array(output, dtype=float)
        scalar = ys.ndim == 1
        Y = ys[:, None] if scalar else ys
        D = Y.shape[1]
        methods = point_methods(interpolation, n)
        tin = tout = None
        if in_tangent is not None:
            tin = np.array(in_tangent, dtype=float)
            tout = np.array(out_tangent, dtype=float)
        seg_interp = tuple(segment_methods(interpolation, n))

        self._name = name
        self._xs = _readonly(xs)
        self._ys = _readonly(ys)
        self._scalar = scalar
        self._D = D
        self._n = n
        self._methods = tuple(methods)
        self._seg_interp = seg_interp
        self._pre = pre
        self._post = post
        self._tin = None if tin is None else _readonly(tin)
        self._tout = None if tout is None else _readonly(tout)
        self._domain = (float(xs[0]), float(xs[-1]))
        # Near the float limits the curve is evaluated scaled by powers of two, exact but for
        # subnormals (docs/curves.md#near-the-float-limits): from here on every x and y is scaled.
        handle_x = handle_y = None
        if tin is not None and tout is not None:
            handle_x, handle_y = (np.concatenate([tin[:, k::2], tout[:, k::2]]) for k in (0, 1))
        self._sx = _scale(_X_LIMIT, xs, handle_x)
        self._sy = _scale(_Y_LIMIT, Y, handle_y)
        if self._sx != 1.0 or self._sy != 1.0:
            xs, Y = xs * self._sx, Y * self._sy
            if tin is not None and tout is not None:
                factors = np.tile([self._sx, self._sy], D)
                tin, tout = tin * factors, tout * factors
        self._Xs = xs
        self._Y = np.ascontiguousarray(Y, dtype=float)
        self._Tin, self._Tout = tin, tout
        self._x0 = float(xs[0])
        self._x1 = float(xs[-1])
        self._L = self._x1 - self._x0
        #: the largest value a scaled evaluation inside the range may round to (None: unscaled)
        self._ceiling = _MAX * self._sy if self._sy != 1.0 else None
        with np.errstate(all="ignore"):
            if n > 1:
                self._rise_pre, self._run_pre = Y[1] - Y[0], float(xs[1] - xs[0])
                self._rise_post, self._run_post = Y[-1] - Y[-2], float(xs[-1] - xs[-2])
            else:
                self._rise_pre = self._rise_post = np.zeros(D)
                self._run_pre = self._run_post = 1.0
            self._slope_pre = self._rise_pre / self._run_pre
            self._slope_post = self._rise_post / self._run_post
        self._delta = Y[-1] - Y[0]
        self._corrections: tuple[HandleCorrection, ...] = ()
        self._cin: np.ndarray | None = None
        self._cout: np.ndarray | None = None
        self._corr_arrays = None
        self._bez = np.flatnonzero(np.array(seg_interp, dtype=object) == "bezier") if n > 1 else np.zeros(0, int)
        with np.errstate(all="ignore"):
            self._handles = self._correct_handles(self._bez) if self._bez.size else None
        # the evaluation tables are built on first evaluation (see _build): a linter that only
        # validates curves, or asks for their corrected handles, does not pay for them
        self._built = n == 1

    # ------------------------------------------------------------------ construction

    def _build(self) -> None:
        with np.errstate(all="ignore"):  # absurdly short segments overflow harmlessly
            self._build_tables()

    def _build_tables(self) -> None:
        xs, Y, D = self._Xs, self._Y, self._D
        h = np.diff(xs)
        ya, yb, yc, yd, XA, XB, XC, general = segment_coefficients(xs, Y, h, self._seg_interp, self._bez, self._handles)

        Yt = [np.stack([yd[:, d], yc[:, d], yb[:, d], ya[:, d]], axis=1) for d in range(D)]  # (S, 4) low..high
        gs = np.flatnonzero(general)
        self._poly_only = gs.size == 0

        groups = dimension_groups(XA, XB, XC, gs)
        cell_seg, cell_sa, cell_sb = refined_cells(general, gs, groups, XA, XB, XC)
        cseg = np.concatenate(cell_seg)
        csa = np.concatenate(cell_sa)
        csb = np.concatenate(cell_sb)
        order = np.lexsort((csa, cseg))
        cseg, csa, csb = cseg[order], csa[order], csb[order]
        bp = xs[cseg] + csa * h[cseg]
        bp[csa == 0] = xs[cseg[csa == 0]]
        # cells must start strictly before the next one (rounding on tiny segments)
        nxt_start = np.append(bp[1:], xs[-1])
        later_min = np.minimum.accumulate(nxt_start[::-1])[::-1]
        valid = bp < later_min
        dropped_segs = np.unique(cseg[~valid])
        cseg, csa, csb, bp = cseg[valid], csa[valid], csb[valid], bp[valid]
        # the terminal cell: x == x_{n-1}
        N = cseg.size + 1
        self._bp = np.append(bp, xs[-1])
        self._nxt = np.append(self._bp[1:], np.inf)
        hc = h[cseg]

        # Y tables per dim, per cell (Y(t) coefficients, low..high); terminal: constant
        self._Yt = []
        for d in range(D):
            T = np.zeros((N, 4))
            T[:-1] = Yt[d][cseg]
            T[-1, 0] = Y[-1, d]
            self._Yt.append(tuple(np.ascontiguousarray(T[:, k]) for k in range(4)))

        self._P = None
        if self._poly_only:
            # polynomial in u = x - cell start: p_k = Yt_k / h^k (zero stays zero; on absurdly
            # short segments, where that overflows, the t form below is used instead)
            hh = np.append(hc, 1.0)
            P = []
            with np.errstate(all="ignore"):
                for Td in self._Yt:
                    powers = [Td[0]]
                    for k in range(1, 4):
                        c = Td[k]
                        for _ in range(k):
                            c = c / hh
                        powers.append(np.where(Td[k] == 0, 0.0, c))
                    P.append(tuple(np.ascontiguousarray(c) for c in powers))
            if all(np.all(np.isfinite(c)) for pd in P for c in pd):
                self._P = P
                self._groups = []
        if self._P is None:
            self._groups = []
            is_gen_cell = general[cseg]
            for g in groups:
                d = g[0]
                A, B, C = XA[cseg, d], XB[cseg, d], XC[cseg, d]
                ta = _solve_normalised(A, B, C, csa)
                tb = _solve_normalised(A, B, C, csb)
                passed, coefs = _certify(A, B, C, csa, csb, ta, tb)
                hard = ~passed & is_gen_cell
                if dropped_segs.size:
                    hard |= np.isin(cseg, dropped_segs) & is_gen_cell
                du = (csb - csa) * hc
                grp = _Group()
                grp.dims = list(g)
                G = np.zeros((N, _GUESS_DEGREE + 1))
                with np.errstate(all="ignore"):
                    Gc = coefs.copy()
                    for k in range(1, _GUESS_DEGREE + 1):
                        Gc[:, k:] /= du[:, None]
                # cells too short (the guess's coefficients in x units overflow) or too long for
                # it (they underflow, losing their digits: spans beyond ~1e60): the fallback
                lost = (coefs != 0) & (np.abs(Gc) < np.finfo(float).tiny * 2.0**52)
                unfit = ~np.all(np.isfinite(Gc), axis=1) | np.any(lost, axis=1)
                Gc[unfit] = 0.0
                hard |= unfit
                G[:-1] = Gc
                G[-1, 1] = 1.0
                grp.g = tuple(np.ascontiguousarray(G[:, k]) for k in range(_GUESS_DEGREE + 1))
                a = np.append(A * hc, 0.0)
                b = np.append(B * hc, 0.0)
                c = np.append(C * hc, 1.0)
                dd = np.append(xs[cseg] - bp, 0.0)
                grp.a, grp.b, grp.c, grp.d = a, b, c, dd
                grp.a3, grp.b2 = 3.0 * a, 2.0 * b
                grp.hard = np.append(hard, False)
                grp.hard_any = bool(hard.any())
                self._groups.append(grp)
        self._bucket = self._make_bucket(self._bp)
        self._built = True

    def _correct_handles(self, bi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Collapse backwards handles, then Ts's eval-time Keep Ratio de-regression, for the
        Bezier segments `bi` (all dimensions at once): `targetcurves.facts.keepratio`, the one
        implementation lint rule TC114 uses too (Ts_RegressionPreventerBatchAccess::
        ProcessSegment(..., KeepRatio), called by _EvalBezier in pxr/base/ts/eval.cpp)."""
        xs, Y = self._Xs, self._Y
        tin, tout = np.asarray(self._Tin), np.asarray(self._Tout)
        done = correct_handles(
            xs[bi][:, None], Y[bi], xs[bi + 1][:, None], Y[bi + 1],
            tout[bi, 0::2], tout[bi, 1::2], tin[bi + 1, 0::2], tin[bi + 1, 1::2],
            np,
        )  # fmt: skip
        ohx, ohy, ihx, ihy = done.out_x, done.out_y, done.in_x, done.in_y
        out_back, in_back, regressive = done.out_backwards, done.in_backwards, done.regressive
        # record
        self._corr_arrays = (bi, out_back, in_back, regressive, ohx, ohy, ihx, ihy)
        cin = tin.copy()
        cout = tout.copy()
        cout[bi, 0::2], cout[bi, 1::2] = ohx, ohy
        cin[bi + 1, 0::2], cin[bi + 1, 1::2] = ihx, ihy
        if self._sx != 1.0 or self._sy != 1.0:  # as given: unscaled
            factors = np.tile([self._sx, self._sy], self._D)
            cin, cout = cin / factors, cout / factors
        self._cin, self._cout = _readonly(cin), _readonly(cout)
        return ohx, ohy, ihx, ihy

    @staticmethod
    def _make_bucket(bp: np.ndarray) -> tuple[float, float, np.ndarray, int] | None:
        """A uniform table that finds the cell of x in O(1): j = table[floor((x - lo) * inv)],
        then K exact corrections ``j += x >= next_start[j]``. None when the cells are too
        clustered for a small K and table (np.searchsorted is used then).

        floor((x - lo) * inv) is computed with a rounding error far below ``margin`` (in x);
        so x lies within [g_c - margin, g_{c+1} + margin] for the bucket c it lands in, and the
        table holds the cell at g_c - margin (a lower bound), K the most cells a bucket spans.
        The table has M + 1 entries: x = x_{n-1} lands in bucket M, no clipping is needed.
        """
        N = bp.size
        lo, hi = float(bp[0]), float(bp[-1])
        span = hi - lo
        if N < 2 or not span > 0:
            return None
        margin = 1e-12 * span + 8.0 * float(np.spacing(max(abs(lo), abs(hi))))
        best = None
        for M in (2 * N, 4 * N, 8 * N, 16 * N, 32 * N):
            if M > 1 << 16 and best is not None:
                break
            inv = M / span
            if not np.isfinite(inv) or margin * inv > 0.25:
                break
            g = lo + np.arange(M + 2, dtype=float) / inv
            table = np.maximum(np.searchsorted(bp, g[:-1] - margin, "right") - 1, 0)
            top = np.minimum(np.searchsorted(bp, g[1:] + margin, "right") - 1, N - 1)
            K = int(np.max(top - table))
            if best is None or best[-1] > K:
                best = (lo, float(inv), table.astype(np.intp), K)
            if K <= 1:
                break
        if best is None or best[-1] > 4:
            return None
        return best

    # ------------------------------------------------------------------ properties

    @property
    def name(self) -> str | None:
        return self._name

    @property
    def input(self) -> np.ndarray:
        """The points' inputs, shape (n,) (read-only)."""
        return self._xs

    @property
    def output(self) -> np.ndarray:
        """The points' outputs, shape (n,) or (n, D) (read-only)."""
        return self._ys

    @property
    def dim(self) -> int:
        """D, the number of output dimensions (1 for a scalar curve)."""
        return self._D

    @property
    def is_scalar(self) -> bool:
        return self._scalar

    @property
    def n_points(self) -> int:
        return self._n

    @property
    def interpolation(self) -> tuple[str, ...]:
        """The per-point methods, n entries (the last one is never used)."""
        return self._methods

    @property
    def segment_interpolation(self) -> tuple[str, ...]:
        """The method of each of the n-1 segments."""
        return self._seg_interp

    @property
    def pre(self) -> str:
        return self._pre

    @property
    def post(self) -> str:
        return self._post

    @property
    def in_tangent(self) -> np.ndarray | None:
        """The in handles as given, shape (n, 2D), or None (read-only)."""
        return self._tin

    @property
    def out_tangent(self) -> np.ndarray | None:
        """The out handles as given, shape (n, 2D), or None (read-only)."""
        return self._tout

    @property
    def domain(self) -> tuple[float, float]:
        """(x_0, x_{n-1})."""
        return self._domain

    def corrected_handles(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(in_tangent, out_tangent) as used for evaluation, shape (n, 2D) each, or None.

        Handles of Bezier segments are corrected (backwards handles collapsed onto their point,
        overreaching ones shortened by Ts's Keep Ratio rule); handles no Bezier segment uses
        are returned as given.
        """
        if self._tin is None or self._tout is None:
            return None
        if self._cin is None or self._cout is None:
            return self._tin, self._tout
        return self._cin, self._cout

    def regressive_segments(self) -> tuple[HandleCorrection, ...]:
        """The Bezier segments (per output dimension) whose handles needed correction."""
        if self._corrections or self._corr_arrays is None:
            return self._corrections
        bi, out_back, in_back, regressive, ohx, ohy, ihx, ihy = self._corr_arrays
        any_ = out_back | in_back | regressive
        sx, sy = self._sx, self._sy
        result = []
        for s, d in zip(*np.nonzero(any_), strict=True):
            result.append(
                HandleCorrection(
                    int(bi[s]),
                    int(d),
                    bool(out_back[s, d]),
                    bool(in_back[s, d]),
                    bool(regressive[s, d]),
                    (float(ohx[s, d]) / sx, float(ohy[s, d]) / sy),
                    (float(ihx[s, d]) / sx, float(ihy[s, d]) / sy),
                )
            )
        self._corrections = tuple(result)
        return self._corrections

    def __repr__(self) -> str:
        interp = self._methods[0] if len(set(self._methods[:-1] or self._methods)) == 1 else "mixed"
        kind = "scalar" if self._scalar else f"dim={self._D}"
        nm = f"name={self._name!r}, " if self._name is not None else ""
        return (
            f"Curve({nm}n_points={self._n}, {kind}, interpolation={interp!r}, "
            f"domain=({self._domain[0]!r}, {self._domain[1]!r}), pre={self._pre!r}, post={self._post!r})"
        )

    # ------------------------------------------------------------------ evaluation

    def __call__(self, x: Any, nu: int = 0) -> Any:
        """Evaluate at x (a number or an array of any shape); ``nu=1``: the first derivative.

        A number gives a float (scalar curve) or a length-D array; an array of shape s gives
        shape s (scalar curve) or s + (D,).
        """
        if nu not in (0, 1) or isinstance(nu, bool):
            raise ValueError(f"nu must be 0 or 1, got {nu!r}")
        xa = _inputs(x)
        flat = np.ascontiguousarray(xa).ravel()
        sx, sy = self._sx, self._sy
        with np.errstate(over="ignore"):  # an overflow is the ValueError below
            res = self._evaluate(flat if sx == 1.0 else flat * sx, nu)
            if sy != 1.0 or (nu and sx != 1.0):
                res *= (1.0 / sy) if nu == 0 else (sx / sy)
        # (a derivative may be infinite: a vertical tangent; a value never, at a finite input)
        if nu == 0 and not np.isfinite(res).all():
            self._refuse_overflow(flat, res)
        if self._scalar:
            res = res[:, 0]
            if xa.ndim == 0:
                return float(res[0])
            return res.reshape(xa.shape)
        if xa.ndim == 0:
            return res[0]
        return res.reshape(xa.shape + (self._D,))

    def _refuse_overflow(self, x: np.ndarray, res: np.ndarray) -> None:
        """Raise the ValueError that says at which input the value leaves the floats, and why
        (only a behaviour can take a curve there: inside its range it stays within its points
        and handles)."""
        bad = np.flatnonzero(~np.isfinite(res).all(axis=1) & np.isfinite(x))
        if not bad.size:
            return
        at = float(x[bad[0]])
        x0, x1 = self._domain
        if at < x0:
            why = f"the pre behaviour `{self._pre}` takes the curve there"
        elif at > x1:
            why = f"the post behaviour `{self._post}` takes the curve there"
        else:  # pragma: no cover - a value inside the range is bounded by the curve's numbers
            why = "inside the curve's range (please report it)"
        raise ValueError(f"the curve's value at x = {at!r} is beyond the largest float: {why}")

    def _evaluate(self, x: np.ndarray, nu: int) -> np.ndarray:
        m, D = x.size, self._D
        out = np.empty((m, D))
        if m == 0:
            return out
        if not self._built:
            self._build()
        if self._n == 1:
            out[:] = 0.0 if nu else self._Y[0]
            out[np.isnan(x)] = np.nan
            return out
        x0, x1 = self._x0, self._x1
        xmin, xmax = x.min(), x.max()
        if xmin >= x0 and (xmax <= x1 if nu == 0 else xmax < x1):
            self._core(x, out, nu, None)
            self._bound(out, nu)
            return out

        nan = np.isnan(x)
        pre = x < x0
        post = (x > x1) if nu == 0 else (x >= x1)
        xe = np.where(nan, x0, x)
        fix: list[tuple[np.ndarray, str, Any]] = []  # (indices, kind, payload)
        left: np.ndarray | None = None
        negate: np.ndarray | None = None
        L = self._L
        for is_pre, mask, behaviour in ((True, pre, self._pre), (False, post, self._post)):
            idx = np.flatnonzero(mask & ~nan)
            if idx.size == 0:
                continue
            xi = x[idx]
            if behaviour in ("constant", "gradient"):
                xe[idx] = x0 if is_pre else x1
                slope = self._slope_pre if is_pre else self._slope_post
                if behaviour == "constant" or not np.any(slope != 0):
                    if nu:
                        fix.append((idx, "set", np.zeros(D)))
                else:
                    if nu:
                        fix.append((idx, "set", slope))
                    else:
                        fix.append((idx, "gradient_pre" if is_pre else "gradient_post", (xi, slope)))
                continue
            # loops, with Ts's arithmetic (pxr/base/ts/eval.cpp, _LoopResolver::_DoExtrap)
            with np.errstate(all="ignore"):
                if is_pre:
                    q = (x0 - xi) / L
                    tr = np.trunc(q)
                    iters = np.where(tr == q, tr, tr + 1.0)
                    hop = iters
                else:
                    q = (xi - x1) / L
                    tr = np.trunc(q)
                    iters = tr + 1.0
                    hop = -iters
                xm = xi + hop * L
                if behaviour == "oscillate":
                    odd = np.fmod(hop, 2.0) != 0
                    xm = np.where(odd, x0 + (L - (xm - x0)), xm)
                    if nu:
                        if left is None or negate is None:
                            left = np.zeros(m, dtype=bool)
                            negate = np.zeros(m, dtype=bool)
                        left[idx[odd]] = True
                        negate[idx[odd]] = True
                elif behaviour == "cycle_relative" and nu == 0:
                    fix.append((idx, "add", -(hop[:, None] * self._delta[None, :])))
            badm = ~np.isfinite(xm)
            if badm.any():
                nan[idx[badm]] = True
                xm[badm] = x0
            xe[idx] = np.clip(xm, x0, x1)
        self._core(xe, out, nu, left)
        self._bound(out, nu)
        for idx, kind, payload in fix:
            if kind == "set":
                out[idx] = payload
            elif kind == "add":
                out[idx] += payload
            else:
                xi, slope = payload
                pre_side = kind == "gradient_pre"
                nz = np.flatnonzero(slope != 0)
                sub = out[np.ix_(idx, nz)]
                # Ts _ExtrapolateLinear: value - slope * (time_knot - time) (before; after, +)
                away = ((x0 - xi) if pre_side else (xi - x1))[:, None]
                step = slope[nz][None, :] * away
                if not np.isfinite(step).all():  # a slope beyond floats: the rise times the runs
                    rise, run = (self._rise_pre, self._run_pre) if pre_side else (self._rise_post, self._run_post)
                    step = np.where(np.isfinite(step), step, rise[nz][None, :] * (away / run))
                out[np.ix_(idx, nz)] = sub - step if pre_side else sub + step
        if negate is not None:
            out[negate] = -out[negate]
        if nan.any():
            out[nan] = np.nan
        return out

    def _bound(self, out: np.ndarray, nu: int) -> None:
        """Values inside the range of a scaled curve kept from rounding past the largest float
        once unscaled (the true values lie within the curve's numbers, all finite)."""
        if nu == 0 and self._ceiling is not None:
            np.clip(out, -self._ceiling, self._ceiling, out=out)

    def _search(self, x: np.ndarray, w: _Work) -> np.ndarray:
        """Cell index of each x in [x_0, x_{n-1}]: the last cell start <= x (into w.j)."""
        k = x.size
        j = w.j[:k]
        bk = self._bucket
        if bk is None:
            j[:] = np.searchsorted(self._bp, x, "right")
            j -= 1
            return j
        lo, inv, table, K = bk
        c = np.subtract(x, lo, out=w.f1[:k])
        c *= inv
        ci = w.i1[:k]
        np.copyto(ci, c, casting="unsafe")  # truncation = floor: c >= 0
        table.take(ci, mode=_CLIP, out=j)
        if K:
            nxt, tmp, ge = self._nxt, w.f1[:k], w.b1[:k]
            for _ in range(K):
                nxt.take(j, mode=_CLIP, out=tmp)
                np.greater_equal(x, tmp, out=ge)
                j += ge
        return j

    def _solve_t(self, grp: _Group, j: np.ndarray, u: np.ndarray, w: _Work) -> np.ndarray:
        k = j.size
        t, tmp = w.t[:k], w.f1[:k]
        g = grp.g
        g[-1].take(j, mode=_CLIP, out=t)
        for q in range(len(g) - 2, -1, -1):
            t *= u
            t += g[q].take(j, mode=_CLIP, out=tmp)
        if grp.hard_any:
            hi = np.flatnonzero(grp.hard.take(j, mode=_CLIP))
            start = t.take(hi)  # the guess: exact at a segment's start (t = 0, f = 0)
        # two Newton steps on X(t) - x
        aj, bj, cj = (
            grp.a.take(j, mode=_CLIP, out=w.a[:k]),
            grp.b.take(j, mode=_CLIP, out=w.b[:k]),
            grp.c.take(j, mode=_CLIP, out=w.c[:k]),
        )
        du = grp.d.take(j, mode=_CLIP, out=w.d[:k])
        du -= u
        f, fp = w.f2[:k], w.f3[:k]
        with np.errstate(divide="ignore", invalid="ignore"):
            for _ in range(_NEWTON_STEPS):
                np.multiply(aj, t, out=fp)  # a t
                np.add(fp, bj, out=f)  # a t + b
                fp += f
                fp += f  # 3a t + 2b
                fp *= t
                fp += cj  # X'(t)
                f *= t
                f += cj
                f *= t
                f += du  # X(t) - x
                f /= fp
                t -= f
        np.clip(t, 0.0, 1.0, out=t)
        if grp.hard_any and hi.size:
            jj = j.take(hi)
            t[hi] = _solve_monotone(
                grp.a.take(jj), grp.b.take(jj), grp.c.take(jj), grp.d.take(jj) - u.take(hi), start, 0.0, 1.0
            )
        return t

    def _core(self, x: np.ndarray, out: np.ndarray, nu: int, left: np.ndarray | None) -> None:
        """Evaluate at x in [x_0, x_{n-1}] (finite) into out (m, D), in cache-sized chunks."""
        m = x.size
        bp = self._bp
        w = _Work(min(m, _CHUNK))
        for s in range(0, m, _CHUNK):
            e = min(m, s + _CHUNK)
            k = e - s
            xc = x[s:e]
            j = self._search(xc, w)
            if left is not None:
                lc = left[s:e]
                back = lc & (j > 0) & (xc == bp.take(j))
                j -= back
            u = bp.take(j, mode=_CLIP, out=w.u[:k])
            np.subtract(xc, u, out=u)
            tmp = w.f2[:k]
            if self._P is not None:
                for d, P in enumerate(self._P):
                    dest = out[s:e, d]
                    r = w.r[:k]
                    if nu == 0:
                        P[3].take(j, mode=_CLIP, out=r)
                        r *= u
                        r += P[2].take(j, mode=_CLIP, out=tmp)
                        r *= u
                        r += P[1].take(j, mode=_CLIP, out=tmp)
                        r *= u
                        np.add(r, P[0].take(j, mode=_CLIP, out=tmp), out=dest)
                    else:
                        dest[:] = (3.0 * P[3].take(j) * u + 2.0 * P[2].take(j)) * u + P[1].take(j)
                continue
            for grp in self._groups:
                t = self._solve_t(grp, j, u, w)
                if nu:
                    dxdt = (grp.a3.take(j) * t + grp.b2.take(j)) * t + grp.c.take(j)
                for d in grp.dims:
                    Yt = self._Yt[d]
                    dest = out[s:e, d]
                    if nu == 0:
                        r = w.r[:k]
                        Yt[3].take(j, mode=_CLIP, out=r)
                        r *= t
                        r += Yt[2].take(j, mode=_CLIP, out=tmp)
                        r *= t
                        r += Yt[1].take(j, mode=_CLIP, out=tmp)
                        r *= t
                        np.add(r, Yt[0].take(j, mode=_CLIP, out=tmp), out=dest)
                    else:
                        dest[:] = self._deriv(grp, Yt, j, t, dxdt)

    @staticmethod
    def _deriv(grp: _Group, Yt: tuple[np.ndarray, ...], j: np.ndarray, t: np.ndarray, dxdt: np.ndarray) -> np.ndarray:
        y3, y2, y1 = Yt[3].take(j), Yt[2].take(j), Yt[1].take(j)
        dydt = (3.0 * y3 * t + 2.0 * y2) * t + y1
        with np.errstate(divide="ignore", invalid="ignore"):
            r: np.ndarray = dydt / dxdt
            bad = np.flatnonzero(np.isnan(r))
            if bad.size:
                # 0/0 where X'(t) = Y'(t) = 0 (a handle on its point): l'Hopital
                jb, tb = j[bad], t[bad]
                a, b = grp.a.take(jb), grp.b.take(jb)
                r2 = (6.0 * y3[bad] * tb + 2.0 * y2[bad]) / (6.0 * a * tb + 2.0 * b)
                r3 = y3[bad] / a
                r[bad] = np.where(np.isnan(r2), r3, r2)
        return r
