"""Setting a curve up for evaluation: the piecewise data `targetcurves.curves.curve.Curve`
evaluates, built and checked from its points (docs/curves.md).

What the arguments stand for as a file would hold them (`curve_table`, for the rules); the
powers of two that bring a curve near the float limits into range (`scale`); the handle
correction (`corrected_handles`, with `targetcurves.facts.keepratio`); and, on the first
evaluation, the tables (`build_tables`): the power form of every segment, the cells of the
general Bezier segments with a certified guess of t(x) each (`refined_cells`, `certified`), and
the O(1) cell search (`make_bucket`). The evaluation itself is `curve.py`'s.

numpy only; no scipy, no usd-core.
"""

from __future__ import annotations

import math
from typing import Any, Final, NamedTuple

import numpy as np

from ..core.diagnostics import Diagnostic
from ..data.model import Table
from ..facts.curvefacts import CurveError
from ..facts.keepratio import correct_handles
from ..rules import get_rule

# A Bezier segment is treated as a polynomial in x when its input handles sit at 1/3 and 2/3
# of the segment to within this fraction of the segment width, or within 4 ulps of the inputs
# but never more than _HERMITE_MAX of the width (the t error is below half of it).
_HERMITE_TOL = 1e-14
_HERMITE_MAX = 1e-12
# Collinear control points (the segment is a straight line): allowed deviation of a handle
# from the chord, relative to the segment's value extent.
_COLLINEAR_TOL = 1e-14

_GUESS_DEGREE = 5  # quintic Hermite guess of t(x) in a general Bezier cell
_INITIAL_CELLS = 4  # cells per general Bezier segment before refinement
_MAX_DEPTH = 8  # bisections of a cell before it is left "hard"
_SAMPLES = 16  # interior samples that certify a cell's guess
_NEWTON_STEPS = 2  # Newton steps after the guess (1 or 2: the certified bound follows)
_NEWTON_TOL = 1e-16  # required bound on the t error after the Newton steps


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


_MAX: Final = float(np.finfo(float).max)
# Inputs below 2^1020 leave room for every difference, period and loop hop of the evaluation;
# values below 2^1017 for the power-form coefficients of a Bezier segment (at most 12 times
# the largest value) and the behaviours' sums (docs/curves.md#near-the-float-limits).
_X_LIMIT: Final = 1020
_Y_LIMIT: Final = 1017


def scale(limit: int, *parts: np.ndarray | None) -> float:
    """The power of two (at most 1) that brings every number of `parts` below 2^limit."""
    largest = max((float(np.max(np.abs(p), initial=0.0)) for p in parts if p is not None), default=0.0)
    exponent = math.frexp(largest)[1]  # largest < 2^exponent
    return math.ldexp(1.0, limit - exponent) if exponent > limit else 1.0


def solve_monotone(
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
    """t in [0, 1] with A t^3 + B t^2 + C t = s (normalised segment: x(0) = 0, x(1) = 1), in
    chunks of _CERTIFY_CHUNK (the iteration's temporaries stay small)."""
    t = np.empty(s.shape)
    for start in range(0, s.size, _CERTIFY_CHUNK):
        part = slice(start, start + _CERTIFY_CHUNK)
        sp = s[part]
        tp = solve_monotone(A[part], B[part], C[part], -sp, np.clip(sp, 0.0, 1.0), 0.0, 1.0)
        tp = np.where(sp <= 0.0, 0.0, tp)
        t[part] = np.where(sp >= 1.0, 1.0, tp)
    return t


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


#: cells certified at once: the samples' temporaries (about 20 arrays of 16 floats a cell) stay
#: within a few MB, whatever the curve's size (docs/curves.md#precision-and-speed: memory)
_CERTIFY_CHUNK = 4096


def certified(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, sa: np.ndarray, sb: np.ndarray, ta: np.ndarray, tb: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`_certify` over the cells in chunks of _CERTIFY_CHUNK (the same results)."""
    if A.size <= _CERTIFY_CHUNK:
        return _certify(A, B, C, sa, sb, ta, tb)
    passed = np.empty(A.size, dtype=bool)
    coefs = np.empty((A.size, _GUESS_DEGREE + 1))
    for s in range(0, A.size, _CERTIFY_CHUNK):
        part = slice(s, s + _CERTIFY_CHUNK)
        passed[part], coefs[part] = _certify(A[part], B[part], C[part], sa[part], sb[part], ta[part], tb[part])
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
                p, _ = certified(A, B, C, sa, sb, tab[: cs.size], tab[cs.size :])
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


class Group:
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


class Tables:
    """What `build_tables` builds: the cell starts `bp` (the last: x_{n-1}) and the next start
    of each (`nxt`), the value polynomials in t per dimension (`Yt`), or in u = x - cell start
    when every segment is a polynomial in x (`P`), the dimension groups that share a t solve,
    and the bucket table of the cell search."""

    bp: np.ndarray
    nxt: np.ndarray
    Yt: list[tuple[np.ndarray, ...]]
    P: list[tuple[np.ndarray, ...]] | None
    groups: list[Group]
    bucket: tuple[float, float, np.ndarray, int] | None
    poly_only: bool


def build_tables(
    xs: np.ndarray,
    Y: np.ndarray,
    seg_interp: tuple[str, ...],
    bez: np.ndarray,
    handles: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None,
) -> Tables:
    """The evaluation tables of a curve (scaled inputs `xs`, outputs `Y` (n, D), the methods of
    its segments, its Bezier segments `bez` and their corrected handles): the cells, their
    value polynomials, the guesses of t(x) and the O(1) cell search."""
    D = Y.shape[1]
    tables = Tables()
    h = np.diff(xs)
    ya, yb, yc, yd, XA, XB, XC, general = segment_coefficients(xs, Y, h, seg_interp, bez, handles)

    Yt = [np.stack([yd[:, d], yc[:, d], yb[:, d], ya[:, d]], axis=1) for d in range(D)]  # (S, 4) low..high
    gs = np.flatnonzero(general)
    tables.poly_only = gs.size == 0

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
    tables.bp = np.append(bp, xs[-1])
    tables.nxt = np.append(tables.bp[1:], np.inf)
    hc = h[cseg]

    # Y tables per dim, per cell (Y(t) coefficients, low..high); terminal: constant
    tables.Yt = []
    for d in range(D):
        T = np.zeros((N, 4))
        T[:-1] = Yt[d][cseg]
        T[-1, 0] = Y[-1, d]
        tables.Yt.append(tuple(np.ascontiguousarray(T[:, k]) for k in range(4)))

    tables.P = None
    if tables.poly_only:
        # polynomial in u = x - cell start: p_k = Yt_k / h^k (zero stays zero; on absurdly
        # short segments, where that overflows, the t form below is used instead)
        hh = np.append(hc, 1.0)
        P = []
        with np.errstate(all="ignore"):
            for Td in tables.Yt:
                powers = [Td[0]]
                for k in range(1, 4):
                    c = Td[k]
                    for _ in range(k):
                        c = c / hh
                    powers.append(np.where(Td[k] == 0, 0.0, c))
                P.append(tuple(np.ascontiguousarray(c) for c in powers))
        if all(np.all(np.isfinite(c)) for pd in P for c in pd):
            tables.P = P
            tables.groups = []
    if tables.P is None:
        tables.groups = []
        is_gen_cell = general[cseg]
        cells = N - 1
        for g in groups:
            d = g[0]
            grp = Group()
            grp.dims = list(g)
            # the guess's coefficients in x units, one array a power (the terminal cell: t = u),
            # built a chunk of cells at a time: memory proportional to the cells
            columns = [np.zeros(N) for _ in range(_GUESS_DEGREE + 1)]
            columns[1][-1] = 1.0
            hard = np.zeros(N, dtype=bool)
            for start in range(0, cells, _CERTIFY_CHUNK):
                part = slice(start, min(start + _CERTIFY_CHUNK, cells))
                pseg, psa, psb = cseg[part], csa[part], csb[part]
                A, B, C = XA[pseg, d], XB[pseg, d], XC[pseg, d]
                ta = _solve_normalised(A, B, C, psa)
                tb = _solve_normalised(A, B, C, psb)
                passed, coefs = _certify(A, B, C, psa, psb, ta, tb)
                du = (psb - psa) * hc[part]
                with np.errstate(all="ignore"):
                    Gc = coefs.copy()
                    for k in range(1, _GUESS_DEGREE + 1):
                        Gc[:, k:] /= du[:, None]
                # cells too short (the guess's coefficients in x units overflow) or too long
                # for it (they underflow, losing their digits: spans beyond ~1e60): the fallback
                lost = (coefs != 0) & (np.abs(Gc) < np.finfo(float).tiny * 2.0**52)
                unfit = ~np.all(np.isfinite(Gc), axis=1) | np.any(lost, axis=1)
                Gc[unfit] = 0.0
                hard[part] = (~passed & is_gen_cell[part]) | unfit
                for k, column in enumerate(columns):
                    column[part] = Gc[:, k]
            if dropped_segs.size:
                hard[:-1] |= np.isin(cseg, dropped_segs) & is_gen_cell
            grp.g = tuple(columns)
            a = np.append(XA[cseg, d] * hc, 0.0)
            b = np.append(XB[cseg, d] * hc, 0.0)
            c = np.append(XC[cseg, d] * hc, 1.0)
            dd = np.append(xs[cseg] - bp, 0.0)
            grp.a, grp.b, grp.c, grp.d = a, b, c, dd
            grp.a3, grp.b2 = 3.0 * a, 2.0 * b
            grp.hard = hard
            grp.hard_any = bool(hard.any())
            tables.groups.append(grp)
    tables.bucket = make_bucket(tables.bp)
    return tables


def corrected_handles(
    xs: np.ndarray, Y: np.ndarray, tin: np.ndarray, tout: np.ndarray, bi: np.ndarray
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, ...], np.ndarray, np.ndarray]:
    """Collapse backwards handles, then Ts's eval-time Keep Ratio de-regression, for the
    Bezier segments `bi` (all dimensions at once): `targetcurves.facts.keepratio`, the one
    implementation lint rule TC114 uses too (Ts_RegressionPreventerBatchAccess::
    ProcessSegment(..., KeepRatio), called by _EvalBezier in pxr/base/ts/eval.cpp). Returns
    the corrected handles (P1x, P1y, P2x, P2y), the record of the corrections (`bi`, out
    backwards, in backwards, regressive, then the handles) and the whole tangent tables with
    the corrected handles in them."""
    done = correct_handles(
        xs[bi][:, None], Y[bi], xs[bi + 1][:, None], Y[bi + 1],
        tout[bi, 0::2], tout[bi, 1::2], tin[bi + 1, 0::2], tin[bi + 1, 1::2],
        np,
    )  # fmt: skip
    ohx, ohy, ihx, ihy = done.out_x, done.out_y, done.in_x, done.in_y
    out_back, in_back, regressive = done.out_backwards, done.in_backwards, done.regressive
    record = (bi, out_back, in_back, regressive, ohx, ohy, ihx, ihy)
    cin = tin.copy()
    cout = tout.copy()
    cout[bi, 0::2], cout[bi, 1::2] = ohx, ohy
    cin[bi + 1, 0::2], cin[bi + 1, 1::2] = ihx, ihy
    return (ohx, ohy, ihx, ihy), record, cin, cout


def make_bucket(bp: np.ndarray) -> tuple[float, float, np.ndarray, int] | None:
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
