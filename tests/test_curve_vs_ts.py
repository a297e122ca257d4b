"""Differential tests: targetcurves.curves.curve.Curve against OpenUSD Ts (usd-core), by the mapping of docs/usd.md#the-spline-mapping.

A Ts spline is built from a curve by the mapping of docs/usd.md#the-spline-mapping (small helper below; the real
converter lives elsewhere) and both are evaluated at knots, midpoints, random points and exact
period boundaries. Agreement: 1e-9 relative to the curve's value range.

Documented differences (docs/curves.md, "Differences from OpenUSD Ts"):
* post = cycle at exactly x = x_{n-1}: docs/curves.md gives y_{n-1} (the range includes its last point);
  Ts evaluates the last knot as the start of the next loop iteration and gives y_0.
* oscillate: where a mirrored position lands exactly on a knot that ends a step segment, docs/curves.md
  gives the value there (step is right-continuous); Ts evaluates the mirror image on its
  left side and gives the step's held value.
* Near-vertical Bezier segments (min dX/dt < 1e-3 of the width; notably every segment Ts's
  Keep Ratio rule corrected, which it leaves 1e-5 short of a vertical, and segments with a
  zero-width handle): Ts's Cardano solve loses precision there (errors up to ~2e-4 of the
  range, the cube root of machine epsilon), and next to zero-width handles it can miss the
  root (one ulp before a knot it returns the segment's start value). There we check ours
  against an exact (mpmath) reference instead, over inputs within a few ulps (the value is
  ill-conditioned next to a vertical tangent).
* Ts raises a verification error where its loop arithmetic lands a rounding error outside the
  knots (x_{n-1} - L < x_0); we clamp into the range.
* A handle straight above or below its point (zero width, non-zero height) is a proper Bezier
  control point in docs/curves.md; Ts stores tangents as width and slope and cannot represent it.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oracle import need_module
from targetcurves.curves.curve import BEHAVIOURS, INTERPOLATIONS, Curve

Ts = need_module("pxr.Ts", "usd-core: OpenUSD Ts is the reference evaluator")
from pxr import Tf  # noqa: E402 - only once need_module found usd-core

mpmath = need_module("mpmath", "exact references for the Ts comparison")

_INTERP = {"step": Ts.InterpHeld, "linear": Ts.InterpLinear, "bezier": Ts.InterpCurve}
_LOOP = {"cycle": Ts.ExtrapLoopReset, "cycle_relative": Ts.ExtrapLoopRepeat, "oscillate": Ts.ExtrapLoopOscillate}
NEAR_VERTICAL = 1e-3  # min of the normalised dX/dt on a segment under which Ts is imprecise


def ts_spline(curve: Curve, d: int = 0):
    """The Ts spline of component d of a curve, by the mapping of docs/usd.md#the-spline-mapping."""
    xs = curve.input
    ys = curve.output if curve.is_scalar else curve.output[:, d]
    n = xs.size
    spline = Ts.Spline()
    spline.SetCurveType(Ts.CurveTypeBezier)
    with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        for i in range(n):
            knot = Ts.Knot()
            knot.SetTime(float(xs[i]))
            knot.SetValue(float(ys[i]))
            knot.SetNextInterpolation(_INTERP[curve.interpolation[i]])
            if curve.out_tangent is not None:
                hx, hy = curve.out_tangent[i, 2 * d : 2 * d + 2]
                w = hx - xs[i]
                if w > 0:  # a backwards handle collapses onto its point: width 0
                    knot.SetPostTanWidth(float(w))
                    knot.SetPostTanSlope(float((hy - ys[i]) / w))
                hx, hy = curve.in_tangent[i, 2 * d : 2 * d + 2]
                w = xs[i] - hx
                if w > 0:
                    knot.SetPreTanWidth(float(w))
                    knot.SetPreTanSlope(float((ys[i] - hy) / w))
            spline.SetKnot(knot)
    for side, behaviour in (("pre", curve.pre), ("post", curve.post)):
        if behaviour == "constant":
            ex = Ts.Extrapolation(Ts.ExtrapHeld)
        elif behaviour == "gradient":
            ex = Ts.Extrapolation(Ts.ExtrapSloped)
            if n > 1:
                a, b = (0, 1) if side == "pre" else (n - 2, n - 1)
                ex.slope = float((ys[b] - ys[a]) / (xs[b] - xs[a]))
        else:
            ex = Ts.Extrapolation(_LOOP[behaviour])
        (spline.SetPreExtrapolation if side == "pre" else spline.SetPostExtrapolation)(ex)
    return spline


def ts_eval(spline, xs) -> np.ndarray:
    """Ts values; NaN where Ts raises (its loop arithmetic can land a rounding error before
    the first knot, and a verification in _GetExtrapolationSlope then fails)."""
    ev = spline.Eval
    out = []
    for x in xs:
        try:
            out.append(ev(float(x)))
        except Tf.ErrorException:
            out.append(math.nan)
    return np.array(out)


# ---------------------------------------------------------------- docs/curves.md-side helpers of the test


def spec_map(curve: Curve, x: float):
    """(mapped x in the range, k, mirrored) by the formulas of docs/curves.md (floats; for classification)."""
    x0, x1 = curve.domain
    L = x1 - x0
    behaviour = curve.pre if x < x0 else curve.post if x > x1 else None
    if behaviour is None or behaviour in ("constant", "gradient") or L == 0:
        return min(max(x, x0), x1), 0, False
    k = math.floor((x - x0) / L)
    r = x - x0 - k * L
    if behaviour == "oscillate" and k % 2:
        return x1 - r, k, True
    return x0 + r, k, False


def segment_min_dxdt(curve: Curve, d: int = 0) -> np.ndarray:
    """Per segment, the minimum over t of the normalised dX/dt (inf for non-Bezier segments)."""
    xs = curve.input
    res = np.full(xs.size - 1, np.inf)
    handles = curve.corrected_handles()
    if handles is None:
        return res
    tin, tout = handles
    tt = np.linspace(0.0, 1.0, 4001)
    for i, m in enumerate(curve.segment_interpolation):
        if m != "bezier":
            continue
        h = xs[i + 1] - xs[i]
        p1 = (tout[i, 2 * d] - xs[i]) / h
        p2 = (tin[i + 1, 2 * d] - xs[i]) / h
        A, B, C = 3 * p1 - 3 * p2 + 1, -6 * p1 + 3 * p2, 3 * p1
        res[i] = np.min((3 * A * tt + 2 * B) * tt + C)
    return res


def exact_bezier(curve: Curve, d: int, x: float) -> float:
    """Bezier value at x in [x_0, x_{n-1}] with mpmath (60 digits), from the corrected handles."""
    mp = mpmath.mp
    mp.dps = 60
    xs = curve.input
    ys = curve.output if curve.is_scalar else curve.output[:, d]
    i = min(int(np.searchsorted(xs, x, "right")) - 1, xs.size - 2)
    tin, tout = curve.corrected_handles()
    P = [
        (mpmath.mpf(float(xs[i])), mpmath.mpf(float(ys[i]))),
        (mpmath.mpf(float(tout[i, 2 * d])), mpmath.mpf(float(tout[i, 2 * d + 1]))),
        (mpmath.mpf(float(tin[i + 1, 2 * d])), mpmath.mpf(float(tin[i + 1, 2 * d + 1]))),
        (mpmath.mpf(float(xs[i + 1])), mpmath.mpf(float(ys[i + 1]))),
    ]

    def bez(t, k):
        s = 1 - t
        return s**3 * P[0][k] + 3 * s * s * t * P[1][k] + 3 * s * t * t * P[2][k] + t**3 * P[3][k]

    lo, hi, target = mpmath.mpf(0), mpmath.mpf(1), mpmath.mpf(float(x))
    for _ in range(200):
        mid = (lo + hi) / 2
        if bez(mid, 0) < target:
            lo = mid
        else:
            hi = mid
    return float(bez((lo + hi) / 2, 1))


def exact_envelope(curve: Curve, d: int, x: float, ulps: int = 8) -> tuple[float, float]:
    """The exact values over inputs within a few ulps of x (of the segment's scale).

    Next to a vertical tangent the value is ill-conditioned (an exact vertical gives
    y - y* ~ (x - x*)^(1/3), so one ulp of x moves it by ~cbrt(eps)); no floating-point
    evaluation does better than the exact value of a nearby input (backward stability)."""
    xs = curve.input
    i = min(int(np.searchsorted(xs, x, "right")) - 1, xs.size - 2)
    scale = max(abs(xs[i]), abs(xs[i + 1]), xs[i + 1] - xs[i])
    dx = ulps * np.spacing(scale)
    lo, hi = max(x - dx, xs[i]), min(x + dx, xs[i + 1])
    vals = [exact_bezier(curve, d, v) for v in (lo, x, hi)]
    return min(vals), max(vals)


def value_range(curve: Curve, d: int = 0) -> float:
    """The extent of the points' and the handles' outputs (1 for a constant curve)."""
    ys = curve.output if curve.is_scalar else curve.output[:, d]
    if curve.in_tangent is not None:
        ys = np.concatenate([ys, curve.in_tangent[:, 2 * d + 1], curve.out_tangent[:, 2 * d + 1]])
    r = float(np.ptp(ys))
    return r if r > 0 else max(1.0, float(np.max(np.abs(ys))))


def query_points(curve: Curve, rng: np.random.Generator, n_random: int = 40) -> np.ndarray:
    xs = curve.input
    x0, x1 = curve.domain
    L = x1 - x0
    pts = [xs, (xs[:-1] + xs[1:]) / 2]
    span = max(L, 1.0)
    pts.append(rng.uniform(x0 - 2.5 * span, x1 + 2.5 * span, n_random))
    if L > 0:
        pts.append(x0 + L * np.arange(-3, 4))  # exact period boundaries (as computed)
        pts.append(x1 + (x0 + 0.37 * L - x0) * np.array([1.0, -1.0]))
        pts.append(np.concatenate([xs - L, xs + L, xs + 2 * L, xs - 2 * L]))  # knots' echoes
    return np.concatenate(pts)


def compare(curve: Curve, d: int, xq: np.ndarray, ours: np.ndarray):
    """Assert agreement with Ts at every query point, with the documented exceptions."""
    spline = ts_spline(curve, d)
    ts = ts_eval(spline, xq)
    R = value_range(curve, d)
    xs = curve.input
    methods = curve.interpolation
    minxp = segment_min_dxdt(curve, d) if xs.size > 1 else np.array([])
    x0, x1 = curve.domain
    ys_d = curve.output if curve.is_scalar else curve.output[:, d]
    loose_checked = 0
    for x, a, b in zip(xq, ours, ts, strict=True):
        tol = 1e-9 * (R + abs(b))
        if xs.size > 1:
            xm, k, mirrored = spec_map(curve, float(x))
            # documented: post=cycle at exactly the last point
            if x == x1 and curve.post == "cycle":
                assert a == (curve.output if curve.is_scalar else curve.output[:, d])[-1]
                continue
            # documented: the same for oscillate when the last segment is a step (Ts: its
            # left side, the held value)
            if x == x1 and curve.post == "oscillate" and methods[-2] == "step":
                assert a == (curve.output if curve.is_scalar else curve.output[:, d])[-1]
                continue
            if math.isnan(b):
                # documented: Ts raised (a loop mapped a hair outside its knots); we clamp
                assert not (x0 < x < x1)
                continue
            # documented: oscillate mirror image landing on a knot that ends a step segment
            if mirrored:
                j = int(np.searchsorted(xs, xm))
                if j < xs.size and j > 0 and abs(xs[j] - xm) <= 1e-12 * max(1.0, abs(xm)) and methods[j - 1] == "step":
                    continue
            # the segments xm may fall in (a loop's rounding can land it an ulp either side
            # of a knot)
            near = 4 * np.spacing(max(abs(x0), abs(x1), x1 - x0, abs(float(x))))
            segs = np.searchsorted(xs, [xm - near, xm + near], "right") - 1
            seg = min(int(np.searchsorted(xs, xm, "right")) - 1, xs.size - 2)
            if np.min(minxp[max(segs[0], 0) : min(segs[1], xs.size - 2) + 1]) < NEAR_VERTICAL:
                # documented: Ts is imprecise on near-vertical segments (~cbrt(eps)), and next
                # to zero-width handles can miss the root altogether (one ulp before a knot
                # it returns the segment's start value); check ours against the exact value
                behaviour = curve.pre if x < x0 else curve.post if x > x1 else None
                at_knot = np.min(np.abs(xs - xm)) <= near
                if (
                    loose_checked < 3
                    and minxp[seg] < NEAR_VERTICAL
                    and not at_knot
                    and behaviour in (None, "cycle", "oscillate", "cycle_relative")
                ):
                    offset = k * (ys_d[-1] - ys_d[0]) if behaviour == "cycle_relative" else 0.0
                    lo, hi = exact_envelope(curve, d, float(xm))
                    slack = 1e-9 * (R + abs(a))  # the loop's own rounding of xm
                    assert lo + offset - slack <= a <= hi + offset + slack, (
                        x,
                        xm,
                        a,
                        lo,
                        hi,
                        offset,
                        slack,
                        curve.input.tolist(),
                        curve.output.tolist(),
                        curve.in_tangent.tolist(),
                        curve.out_tangent.tolist(),
                        curve.interpolation,
                    )
                    loose_checked += 1
                continue
        assert abs(a - b) <= tol, (
            f"x={x!r}: ours {a!r}, Ts {b!r} ({curve!r}, dim {d}) {curve.input.tolist()} {curve.output.tolist()} {curve.in_tangent.tolist() if curve.in_tangent is not None else None} {curve.out_tangent.tolist() if curve.out_tangent is not None else None}"
        )


# ---------------------------------------------------------------- generated curves


@st.composite
def curves(draw, dims=(None,), max_n=7, behaviours=BEHAVIOURS):
    n = draw(st.integers(1, max_n))
    D = draw(st.sampled_from(dims))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n - 1, max_size=n - 1))
    x0 = draw(st.floats(-5.0, 5.0))
    xs = x0 + np.concatenate([[0.0], np.cumsum(gaps)])
    if np.any(np.diff(xs) <= 0):
        xs = x0 + np.arange(n, dtype=float)
    shape = (n,) if D is None else (n, D)
    ys = np.array(
        draw(st.lists(st.floats(-10.0, 10.0), min_size=int(np.prod(shape)), max_size=int(np.prod(shape))))
    ).reshape(shape)
    if draw(st.booleans()):
        methods = draw(st.sampled_from(INTERPOLATIONS))
    else:
        methods = draw(st.lists(st.sampled_from(INTERPOLATIONS), min_size=n, max_size=n))
    Dd = 1 if D is None else D
    fraction = st.one_of(st.sampled_from([0.0, 1.0 / 3.0, -0.2, 1.0, 1.5]), st.floats(-0.5, 2.2))
    fr = np.array(draw(st.lists(fraction, min_size=4 * n * Dd, max_size=4 * n * Dd))).reshape(n, Dd, 4)
    slopes = np.array(draw(st.lists(st.floats(-4.0, 4.0), min_size=2 * n * Dd, max_size=2 * n * Dd))).reshape(n, Dd, 2)
    Y = ys.reshape(n, Dd)
    right = np.append(np.diff(xs), 1.0)
    left = np.insert(np.diff(xs), 0, 1.0)
    tout = np.empty((n, 2 * Dd))
    tin = np.empty((n, 2 * Dd))
    for d in range(Dd):
        hx = xs + fr[:, d, 0] * right
        tout[:, 2 * d] = hx
        tout[:, 2 * d + 1] = Y[:, d] + slopes[:, d, 0] * (hx - xs)
        hx = xs - fr[:, d, 1] * left
        tin[:, 2 * d] = hx
        tin[:, 2 * d + 1] = Y[:, d] + slopes[:, d, 1] * (hx - xs)
    pre = draw(st.sampled_from(behaviours))
    post = draw(st.sampled_from(behaviours))
    return Curve(xs, ys, tin, tout, methods, pre, post)


@given(curves(), st.integers(0, 2**32 - 1))
def test_scalar_curves_agree_with_ts(curve, seed):
    xq = query_points(curve, np.random.default_rng(seed))
    compare(curve, 0, xq, curve(xq))


@settings(max_examples=max(10, settings().max_examples // 4))
@given(curves(dims=(2, 3), max_n=5), st.integers(0, 2**32 - 1))
def test_each_component_agrees_with_ts(curve, seed):
    xq = query_points(curve, np.random.default_rng(seed), n_random=20)
    ours = curve(xq)
    for d in range(curve.dim):
        compare(curve, d, xq, ours[:, d])


# ---------------------------------------------------------------- every pre/post combination

_CURVE_KINDS = {
    "linear": {"interpolation": "linear"},
    "mixed": {"interpolation": ["bezier", "step", "linear", "bezier", "linear"]},
    "bezier": {"interpolation": "bezier"},
}


def _five_points(kind: str, pre: str, post: str) -> Curve:
    xs = [0.0, 1.0, 2.5, 3.0, 4.0]
    ys = [0.0, 2.0, -1.0, 0.5, 3.0]
    tout = [[0.4, 1.0], [1.9, 4.0], [2.7, -2.0], [3.6, 2.0], [4.5, 3.0]]
    tin = [[-0.5, 0.0], [0.7, 1.0], [1.6, -0.2], [2.8, 0.4], [3.3, 1.0]]
    return Curve(xs, ys, tin, tout, pre=pre, post=post, **_CURVE_KINDS[kind])


@pytest.mark.parametrize("kind", sorted(_CURVE_KINDS))
@pytest.mark.parametrize("pre,post", list(itertools.product(BEHAVIOURS, BEHAVIOURS)))
def test_every_behaviour_combination(kind, pre, post):
    curve = _five_points(kind, pre, post)
    xq = np.concatenate([np.linspace(-13.0, 17.0, 301), query_points(curve, np.random.default_rng(7))])
    compare(curve, 0, xq, curve(xq))


# ---------------------------------------------------------------- named edge cases


@pytest.mark.parametrize("behaviour", BEHAVIOURS)
def test_single_point_curve(behaviour):
    curve = Curve(
        [0.58333301544189453],
        [0.0],
        [[0.58333301544189453, 0.0]],
        [[0.58333301544189453, 0.0]],
        "bezier",
        behaviour,
        behaviour,
    )
    xq = np.array([-10.0, 0.0, 0.58333301544189453, 0.6, 100.0])
    compare(curve, 0, xq, curve(xq))
    curve = Curve([2.0], [7.5], pre=behaviour, post=behaviour)
    compare(curve, 0, xq, curve(xq))


@pytest.mark.parametrize("pre,post", list(itertools.product(BEHAVIOURS, BEHAVIOURS)))
@pytest.mark.parametrize("interpolation", INTERPOLATIONS)
def test_two_point_curve(pre, post, interpolation):
    curve = Curve([1.0, 3.0], [2.0, -1.0], [[0.0, 2.0], [2.2, 0.0]], [[1.5, 3.0], [4.0, 0.0]], interpolation, pre, post)
    xq = np.concatenate([np.arange(-7.0, 12.0, 0.5), query_points(curve, np.random.default_rng(3))])
    compare(curve, 0, xq, curve(xq))


@pytest.mark.parametrize("behaviour", ["cycle", "oscillate", "cycle_relative"])
def test_exact_period_boundaries(behaviour):
    curve = Curve([0.0, 1.0, 2.0], [0.0, 1.0, 5.0], pre=behaviour, post=behaviour)
    xq = np.arange(-8.0, 9.0)  # every knot echo, exactly
    compare(curve, 0, xq, curve(xq))
    expected = {
        "cycle": [0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 5, 1, 0, 1, 0, 1, 0],
        "oscillate": [0, 1, 5, 1, 0, 1, 5, 1, 0, 1, 5, 1, 0, 1, 5, 1, 0],
        "cycle_relative": [-20, -19, -15, -14, -10, -9, -5, -4, 0, 1, 5, 6, 10, 11, 15, 16, 20],
    }[behaviour]
    assert curve(xq).tolist() == expected


def test_cycle_at_last_point_follows_spec_not_ts():
    curve = Curve([0.0, 1.0, 2.0], [0.0, 1.0, 5.0], post="cycle")
    assert curve(2.0) == 5.0  # docs/curves.md: x = x_{n-1} gives y_{n-1}
    assert ts_spline(curve).Eval(2.0) == 0.0  # Ts: the start of the next iteration
    assert curve(4.0) == 0.0 and ts_spline(curve).Eval(4.0) == 0.0


def test_oscillate_mirror_on_step_knot_follows_spec_not_ts():
    curve = Curve([0.0, 1.0, 2.0], [0.0, 1.0, 5.0], interpolation="step", pre="oscillate", post="oscillate")
    spline = ts_spline(curve)
    # x = 3 mirrors to 1, a knot that ends a step segment: docs/curves.md evaluates f(1) = 1
    assert curve(3.0) == 1.0
    assert spline.Eval(3.0) == 0.0  # Ts: the left side of the knot, the held y_0
    # mirrors onto x_{n-1} (k odd, r = 0): docs/curves.md gives y_{n-1}; Ts the held y_{n-2}
    for x in (-2.0, 2.0, 6.0):
        assert curve(x) == 5.0 and spline.Eval(x) == 1.0
    assert curve(-1.0) == 1.0 and spline.Eval(-1.0) == 0.0
    assert curve(4.0) == 0.0 and spline.Eval(4.0) == 0.0  # k even: no mirror, both agree


def test_keep_ratio_correction_matches_ts_and_is_exact():
    # out handle reaching twice the segment, in handle half of it: regressive
    curve = Curve([0.0, 1.0], [0.0, 1.0], [[0.0, 0.0], [0.5, 1.0]], [[2.0, 2.0], [1.0, 1.0]], "bezier")
    (corr,) = curve.regressive_segments()
    assert corr.overreach and not corr.out_backwards and not corr.in_backwards
    # Ts's authoring-time Keep Ratio gives the same widths as the eval-time rule we mirror
    spline = Ts.Spline()
    spline.SetCurveType(Ts.CurveTypeBezier)
    with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionKeepRatio):
        for t, v, pw, ps, qw, qs in [(0.0, 0.0, 0.0, 0.0, 2.0, 1.0), (1.0, 1.0, 0.5, 0.0, 0.0, 0.0)]:
            k = Ts.Knot()
            k.SetTime(t)
            k.SetValue(v)
            k.SetNextInterpolation(Ts.InterpCurve)
            k.SetPreTanWidth(pw)
            k.SetPreTanSlope(ps)
            k.SetPostTanWidth(qw)
            k.SetPostTanSlope(qs)
            spline.SetKnot(k)
    knots = list(spline.GetKnots().values())
    assert corr.out_handle[0] == pytest.approx(knots[0].GetPostTanWidth(), abs=1e-15)
    assert 1.0 - corr.in_handle[0] == pytest.approx(knots[1].GetPreTanWidth(), abs=1e-15)
    assert corr.out_handle[0] == pytest.approx(4.0 / 3.0 - 1e-5, abs=1e-15)
    xq = np.linspace(0.0, 1.0, 41)
    ours = curve(xq)
    for x, a in zip(xq[::5], ours[::5], strict=True):
        assert a == pytest.approx(exact_bezier(curve, 0, float(x)), abs=1e-13)
    assert np.max(np.abs(ours - ts_eval(ts_spline(curve), xq))) < 1e-4  # Ts's own error


def test_backwards_handle_collapses_like_ts_zero_width():
    curve = Curve([0.0, 1.0], [0.0, 1.0], [[0.0, 0.0], [1.3, 5.0]], [[-0.5, 3.0], [1.0, 1.0]], "bezier")
    corr = curve.regressive_segments()
    assert [(c.out_backwards, c.in_backwards) for c in corr] == [(True, True)]
    assert corr[0].out_handle == (0.0, 0.0) and corr[0].in_handle == (1.0, 1.0)
    xq = np.linspace(0.0, 1.0, 11)
    compare(curve, 0, xq, curve(xq))
    np.testing.assert_allclose(curve(xq), xq, atol=1e-15)  # both collapsed: the chord


def test_vertical_handle_is_spec_bezier_not_representable_in_ts():
    # out handle straight above its point: a proper control point in docs/curves.md
    curve = Curve([0.0, 1.0], [0.0, 0.0], [[0.0, 0.0], [2.0 / 3.0, 0.0]], [[0.0, 3.0], [1.0, 0.0]], "bezier")
    x = 0.25
    assert curve(x) == pytest.approx(exact_bezier(curve, 0, x), abs=1e-13)
    assert curve(x) > 0.5  # the handle pulls the curve up; Ts (width 0, height 0) would give ~0


def test_derivatives_agree_with_ts():
    curve = _five_points("mixed", "gradient", "cycle_relative")
    spline = ts_spline(curve)
    xq = np.array([0.3, 0.5, 1.7, 2.2, 2.9, 3.5, 3.9, -1.0, -3.3, 5.5, 9.7, 6.1])
    ours = curve(xq, nu=1)
    ts = np.array([spline.EvalDerivative(float(x)) for x in xq])
    np.testing.assert_allclose(ours, ts, rtol=1e-9, atol=1e-9)
    curve = _five_points("bezier", "oscillate", "oscillate")
    spline = ts_spline(curve)
    xq = np.array([-3.7, -0.2, 4.3, 6.2, 9.1, 1.3])
    ours = curve(xq, nu=1)
    ts = np.array([spline.EvalDerivative(float(x)) for x in xq])
    np.testing.assert_allclose(ours, ts, rtol=1e-9, atol=1e-9)


@given(
    st.one_of(st.just(0.0), st.floats(0.0, 3.0)),
    st.one_of(st.just(0.0), st.floats(0.0, 3.0)),
    st.floats(-3.0, 3.0),
    st.floats(-3.0, 3.0),
    st.floats(0.1, 3.0),
    st.floats(-5.0, 5.0),
)
def test_corrected_handles_match_ts_keep_ratio(w1, w2, s1, s2, h, x0):
    """Our corrected handles equal what Ts's Keep Ratio de-regression writes.

    Spline.AdjustRegressiveTangents under the Keep Ratio authoring mode runs the same
    Ts_RegressionPreventerBatchAccess::ProcessSegment(..., KeepRatio) that _EvalBezier runs
    at evaluation time, and exposes the resulting widths and slopes."""
    x1 = x0 + h
    curve = Curve(
        [x0, x1],
        [0.0, 1.0],
        [[x0, 0.0], [x1 - w2 * h, 1.0 - w2 * h * s2]],
        [[x0 + w1 * h, w1 * h * s1], [x1, 1.0]],
        "bezier",
    )
    spline = ts_spline(curve)
    # the same verdict (TC114 reports exactly what Ts would change)
    assert spline.HasRegressiveTangents() == any(c.overreach for c in curve.regressive_segments())
    with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionKeepRatio):
        spline.AdjustRegressiveTangents()
    k0, k1 = spline.GetKnots().values()
    cin, cout = curve.corrected_handles()
    assert cout[0, 0] - x0 == pytest.approx(k0.GetPostTanWidth(), rel=1e-13, abs=1e-14)
    assert x1 - cin[1, 0] == pytest.approx(k1.GetPreTanWidth(), rel=1e-13, abs=1e-14)
    assert cout[0, 1] == pytest.approx(k0.GetPostTanWidth() * k0.GetPostTanSlope(), rel=1e-13, abs=1e-14)
    assert 1.0 - cin[1, 1] == pytest.approx(k1.GetPreTanWidth() * k1.GetPreTanSlope(), rel=1e-13, abs=1e-14)
