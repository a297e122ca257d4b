"""targetcurves.curves.curve.Curve: docs/curves.md semantics, properties, validation, API."""

from __future__ import annotations

import bisect
import math
import re

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from targetcurves.curves.curve import BEHAVIOURS, INTERPOLATIONS, Curve

# ---------------------------------------------------------------- generators


@st.composite
def curve_data(draw, dims=(None,), min_n=2, max_n=7, methods=INTERPOLATIONS, fractions=None, behaviours=BEHAVIOURS):
    """Keyword arguments of a Curve; handles as (fraction of the neighbouring gap, slope)."""
    n = draw(st.integers(min_n, max_n))
    D = draw(st.sampled_from(dims))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n - 1, max_size=n - 1))
    x0 = draw(st.floats(-5.0, 5.0))
    xs = x0 + np.concatenate([[0.0], np.cumsum(gaps)])
    assume(np.all(np.diff(xs) > 0))
    Dd = 1 if D is None else D
    ys = np.array(draw(st.lists(st.floats(-10.0, 10.0), min_size=n * Dd, max_size=n * Dd))).reshape(n, Dd)
    if draw(st.booleans()):
        interpolation = draw(st.sampled_from(methods))
    else:
        interpolation = draw(st.lists(st.sampled_from(methods), min_size=n, max_size=n))
    if fractions is None:
        fractions = st.one_of(st.sampled_from([0.0, 1.0 / 3.0, -0.2, 1.0, 1.5]), st.floats(-0.5, 2.2))
    fr = np.array(draw(st.lists(fractions, min_size=2 * n * Dd, max_size=2 * n * Dd))).reshape(n, Dd, 2)
    sl = np.array(draw(st.lists(st.floats(-4.0, 4.0), min_size=2 * n * Dd, max_size=2 * n * Dd))).reshape(n, Dd, 2)
    right = np.append(np.diff(xs), 1.0)
    left = np.insert(np.diff(xs), 0, 1.0)
    tout = np.empty((n, 2 * Dd))
    tin = np.empty((n, 2 * Dd))
    for d in range(Dd):
        hx = xs + fr[:, d, 0] * right
        tout[:, 2 * d], tout[:, 2 * d + 1] = hx, ys[:, d] + sl[:, d, 0] * (hx - xs)
        hx = xs - fr[:, d, 1] * left
        tin[:, 2 * d], tin[:, 2 * d + 1] = hx, ys[:, d] + sl[:, d, 1] * (hx - xs)
    return {
        "input": xs,
        "output": ys[:, 0] if D is None else ys,
        "in_tangent": tin,
        "out_tangent": tout,
        "interpolation": interpolation,
        "pre": draw(st.sampled_from(behaviours)),
        "post": draw(st.sampled_from(behaviours)),
    }


def make(data, **changes) -> Curve:
    return Curve(**{**data, **changes})


def away_from_knots(curve: Curve, x: np.ndarray, frac: float = 1e-6) -> np.ndarray:
    """x with the points within frac*L of a knot (or of a knot's echo) removed."""
    xs = curve.input
    x0, x1 = curve.domain
    L = x1 - x0
    r = np.mod(x - x0, L) + x0
    dist = np.min(np.abs(r[:, None] - xs[None, :]), axis=1)
    return x[dist > frac * L]


def value_range(curve: Curve) -> float:
    ys = np.asarray(curve.output, dtype=float).ravel()
    if curve.in_tangent is not None:
        ys = np.concatenate([ys, curve.in_tangent[:, 1::2].ravel(), curve.out_tangent[:, 1::2].ravel()])
    r = float(np.ptp(ys))
    return r if r > 0 else 1.0


# ---------------------------------------------------------------- a slow, independent reference


def reference_value(curve: Curve, x: float, d: int = 0) -> float:
    """docs/curves.md, point by point in plain Python (Bezier by bisection, on the corrected
    handles, which test_curve_vs_ts checks against Ts)."""
    xs = [float(v) for v in curve.input]
    out = np.asarray(curve.output, dtype=float)
    ys = [float(v) for v in (out if out.ndim == 1 else out[:, d])]
    n = len(xs)
    if n == 1:
        return ys[0]
    x0, x1 = xs[0], xs[-1]
    L = x1 - x0
    offset = 0.0
    if x < x0 or x > x1:
        b = curve.pre if x < x0 else curve.post
        if b == "constant":
            return ys[0] if x < x0 else ys[-1]
        if b == "gradient":
            if x < x0:
                return ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x - x0)
            return ys[-1] + (ys[-1] - ys[-2]) / (xs[-1] - xs[-2]) * (x - x1)
        k = math.floor((x - x0) / L)
        r = x - x0 - k * L
        x = x1 - r if b == "oscillate" and k % 2 else x0 + r
        if b == "cycle_relative":
            offset = k * (ys[-1] - ys[0])
    if x >= x1:
        return ys[-1] + offset
    i = bisect.bisect_right(xs, x) - 1
    m = curve.segment_interpolation[i]
    if m == "step":
        return ys[i] + offset
    if m == "linear":
        return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i]) + offset
    tin, tout = curve.corrected_handles()
    P = [
        (xs[i], ys[i]),
        tuple(tout[i, 2 * d : 2 * d + 2]),
        tuple(tin[i + 1, 2 * d : 2 * d + 2]),
        (xs[i + 1], ys[i + 1]),
    ]

    def bez(t, k):
        s = 1 - t
        return s * s * s * P[0][k] + 3 * s * s * t * P[1][k] + 3 * s * t * t * P[2][k] + t * t * t * P[3][k]

    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if bez(mid, 0) < x:
            lo = mid
        else:
            hi = mid
    return bez(0.5 * (lo + hi), 1) + offset


# ---------------------------------------------------------------- properties


@given(curve_data(min_n=1))
def test_values_at_knots_equal_outputs(data):
    curve = make(data)
    np.testing.assert_array_equal(curve(curve.input), curve.output)


@given(curve_data(dims=(None, 2, 3)), st.integers(0, 2**32 - 1))
def test_matches_reference_evaluator(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    rng = np.random.default_rng(seed)
    xq = away_from_knots(curve, rng.uniform(x0 - 2.5 * L, x1 + 2.5 * L, 25))
    got = curve(xq).reshape(xq.size, -1)
    tol = 1e-7 * value_range(curve)  # bisection in float near steep parts
    for d in range(curve.dim):
        ref = np.array([reference_value(curve, float(x), d) for x in xq])
        np.testing.assert_allclose(got[:, d], ref, rtol=1e-9, atol=tol)


@given(curve_data(behaviours=("cycle",)), st.integers(0, 2**32 - 1))
def test_cycle_is_periodic(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    r = away_from_knots(curve, x0 + np.random.default_rng(seed).uniform(0, L, 20), 1e-4)
    base = curve(r)
    for k in (-2, -1, 1, 2, 5):
        np.testing.assert_allclose(curve(r + k * L), base, rtol=1e-9, atol=1e-6 * value_range(curve))


@given(curve_data(behaviours=("oscillate",)), st.integers(0, 2**32 - 1))
def test_oscillate_mirrors(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    s = away_from_knots(curve, x0 + np.random.default_rng(seed).uniform(0, L, 20), 1e-4) - x0
    tol = 1e-6 * value_range(curve)
    np.testing.assert_allclose(curve(x1 + s), curve(x1 - s), rtol=1e-9, atol=tol)
    np.testing.assert_allclose(curve(x0 - s), curve(x0 + s), rtol=1e-9, atol=tol)
    # and the period of an oscillation is 2L
    np.testing.assert_allclose(curve(x0 + s + 2 * L), curve(x0 + s), rtol=1e-9, atol=tol)


@given(curve_data(behaviours=("cycle_relative",)), st.integers(0, 2**32 - 1))
def test_cycle_relative_adds_the_rise_per_period(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    y = curve.output
    rise = y[-1] - y[0]
    r = away_from_knots(curve, x0 + np.random.default_rng(seed).uniform(0, L, 20), 1e-4)
    base = curve(r)
    for k in (-3, -1, 1, 2):
        np.testing.assert_allclose(
            curve(r + k * L), base + k * rise, rtol=1e-9, atol=1e-6 * value_range(curve) * (1 + abs(k))
        )


@given(curve_data(behaviours=("gradient",)), st.lists(st.floats(1e-3, 50.0), min_size=1, max_size=10))
def test_gradient_is_the_end_line(data, dist):
    curve = make(data)
    xs, ys = curve.input, curve.output
    d = np.array(dist)
    s0 = (ys[1] - ys[0]) / (xs[1] - xs[0])
    s1 = (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    np.testing.assert_allclose(curve(xs[0] - d), ys[0] - s0 * d, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(curve(xs[-1] + d), ys[-1] + s1 * d, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(curve(xs[0] - d, nu=1), s0, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(curve(xs[-1] + d, nu=1), s1, rtol=1e-12, atol=1e-15)


@given(curve_data(methods=("linear",)), st.integers(0, 2**32 - 1))
def test_linear_segments_stay_between_their_ends(data, seed):
    curve = make(data, interpolation="linear")
    xs, ys = curve.input, curve.output
    rng = np.random.default_rng(seed)
    for i in range(xs.size - 1):
        x = rng.uniform(xs[i], xs[i + 1], 10)
        v = curve(x)
        lo, hi = min(ys[i], ys[i + 1]), max(ys[i], ys[i + 1])
        assert np.all(v >= lo - 1e-12 * (1 + abs(lo))) and np.all(v <= hi + 1e-12 * (1 + abs(hi)))
        np.testing.assert_allclose(
            v, ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i]), rtol=1e-12, atol=1e-12
        )


@given(curve_data(dims=(None, 2)), st.integers(0, 2**32 - 1))
def test_bezier_with_handles_on_the_chord_at_thirds_is_linear(data, seed):
    xs = data["input"]
    ys = np.asarray(data["output"], dtype=float)
    Y = ys.reshape(xs.size, -1)
    D = Y.shape[1]
    h = np.diff(xs)
    tout = np.zeros((xs.size, 2 * D))
    tin = np.zeros((xs.size, 2 * D))
    for d in range(D):
        slope = np.diff(Y[:, d]) / h
        tout[:-1, 2 * d] = xs[:-1] + h / 3
        tout[:-1, 2 * d + 1] = Y[:-1, d] + slope * h / 3
        tin[1:, 2 * d] = xs[1:] - h / 3
        tin[1:, 2 * d + 1] = Y[1:, d] - slope * h / 3
        tout[-1, 2 * d], tin[0, 2 * d] = xs[-1], xs[0]
        tout[-1, 2 * d + 1], tin[0, 2 * d + 1] = Y[-1, d], Y[0, d]
    bez = Curve(xs, ys, tin, tout, "bezier", data["pre"], data["post"])
    lin = Curve(xs, ys, interpolation="linear", pre=data["pre"], post=data["post"])
    x0, x1 = bez.domain
    L = x1 - x0
    xq = np.random.default_rng(seed).uniform(x0 - 2 * L, x1 + 2 * L, 50)
    np.testing.assert_allclose(bez(xq), lin(xq), rtol=1e-12, atol=1e-12 * value_range(lin))
    np.testing.assert_allclose(bez(xq, nu=1), lin(xq, nu=1), rtol=1e-9, atol=1e-9)


@given(curve_data(methods=("step",)), st.integers(0, 2**32 - 1))
def test_step_is_piecewise_constant_and_right_continuous(data, seed):
    curve = make(data, interpolation="step")
    xs, ys = curve.input, curve.output
    rng = np.random.default_rng(seed)
    for i in range(xs.size - 1):
        x = np.concatenate([[xs[i]], rng.uniform(xs[i], xs[i + 1], 10), [np.nextafter(xs[i + 1], -np.inf)]])
        np.testing.assert_array_equal(curve(x), ys[i])
        np.testing.assert_array_equal(curve(x, nu=1), 0.0)
    assert curve(xs[-1]) == ys[-1]


@given(curve_data(dims=(None, 2)), st.integers(0, 2**32 - 1))
def test_vectorised_and_scalar_evaluation_agree(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    xq = np.concatenate(
        [np.random.default_rng(seed).uniform(x0 - 2 * L, x1 + 2 * L, 30), curve.input, [np.inf, -np.inf]]
    )
    vec = curve(xq)
    even = xq[: xq.size // 2 * 2]
    grid = curve(even.reshape(2, -1))
    np.testing.assert_array_equal(grid.reshape((even.size,) + vec.shape[1:]), vec[: even.size])
    for x, v in zip(xq, vec, strict=True):
        one = curve(float(x))
        if curve.is_scalar:
            assert isinstance(one, float)
        else:
            assert isinstance(one, np.ndarray) and one.shape == (curve.dim,)
        np.testing.assert_array_equal(one, v)
    for nu in (0, 1):
        np.testing.assert_array_equal(curve(xq, nu=nu)[::3], curve(xq[::3], nu=nu))


@given(curve_data(fractions=st.floats(0.05, 0.9)), st.integers(0, 2**32 - 1))
def test_derivative_agrees_with_finite_difference(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    xq = away_from_knots(curve, np.random.default_rng(seed).uniform(x0 - 2 * L, x1 + 2 * L, 30), 1e-3)
    hstep = 1e-6 * L
    fd = (curve(xq + hstep) - curve(xq - hstep)) / (2 * hstep)
    d = curve(xq, nu=1)
    np.testing.assert_allclose(d, fd, rtol=1e-4, atol=1e-4 * (1 + value_range(curve) / L))


@given(curve_data(dims=(2, 3)), st.integers(0, 2**32 - 1))
def test_d_dimensional_equals_per_component_scalar_curves(data, seed):
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    xq = np.concatenate([np.random.default_rng(seed).uniform(x0 - 2 * L, x1 + 2 * L, 40), curve.input])
    got = curve(xq)
    dgot = curve(xq, nu=1)
    assert got.shape == (xq.size, curve.dim)
    for d in range(curve.dim):
        comp = Curve(
            data["input"],
            np.asarray(data["output"])[:, d],
            data["in_tangent"][:, 2 * d : 2 * d + 2],
            data["out_tangent"][:, 2 * d : 2 * d + 2],
            data["interpolation"],
            data["pre"],
            data["post"],
        )
        R = value_range(comp)
        np.testing.assert_allclose(got[:, d], comp(xq), rtol=1e-12, atol=1e-12 * R)
        np.testing.assert_allclose(dgot[:, d], comp(xq, nu=1), rtol=1e-9, atol=1e-9 * R)


@settings(max_examples=20)
@given(curve_data(max_n=30), st.integers(0, 2**32 - 1))
def test_large_arrays_match_small_ones(data, seed):
    # several chunks, random and sorted order
    curve = make(data)
    x0, x1 = curve.domain
    L = x1 - x0
    xq = np.random.default_rng(seed).uniform(x0 - L, x1 + L, 40000)
    big = curve(xq)
    np.testing.assert_array_equal(big[:500], curve(xq[:500]))
    order = np.argsort(xq)
    np.testing.assert_array_equal(curve(xq[order]), big[order])


# ---------------------------------------------------------------- named cases


def test_spec_example_single_point():
    t = [[0.58333301544189453, 0.0]]
    curve = Curve([0.58333301544189453], [0.0], t, t, "bezier", "cycle", "cycle")
    assert curve(0.0) == 0.0 and curve(1e9) == 0.0
    assert curve.n_points == 1 and curve.domain == (0.58333301544189453, 0.58333301544189453)
    assert curve.segment_interpolation == ()


@pytest.mark.parametrize("behaviour", BEHAVIOURS)
def test_single_point_is_constant(behaviour):
    curve = Curve([2.0], [[1.5, -2.0]], pre=behaviour, post=behaviour)
    xq = np.array([-1e6, 1.9, 2.0, 2.1, 1e6])
    np.testing.assert_array_equal(curve(xq), np.tile([1.5, -2.0], (5, 1)))
    np.testing.assert_array_equal(curve(xq, nu=1), 0.0)


def test_sample_values_table():
    """The sample table of docs/curves.md."""
    xs, ys = [0.0, 1.0, 2.0], [0.0, 1.0, 5.0]
    xq = [-2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 4.5]
    table = {
        "constant": [0, 0, 0, 0, 0, 0.5, 1, 3, 5, 5, 5, 5, 5],
        "gradient": [-2, -1.5, -1, -0.5, 0, 0.5, 1, 3, 5, 7, 9, 13, 15],
        "cycle": [0, 0.5, 1, 3, 0, 0.5, 1, 3, 5, 0.5, 1, 0, 0.5],
        "oscillate": [5, 3, 1, 0.5, 0, 0.5, 1, 3, 5, 3, 1, 0, 0.5],
        "cycle_relative": [-5, -4.5, -4, -2, 0, 0.5, 1, 3, 5, 5.5, 6, 10, 10.5],
    }
    for behaviour, expected in table.items():
        curve = Curve(xs, ys, pre=behaviour, post=behaviour)
        assert curve(xq).tolist() == expected, behaviour
    step = Curve(xs, ys, interpolation="step")
    assert step([0.0, 0.5, 0.999, 1.0, 1.5, 2.0]).tolist() == [0, 0, 0, 1, 1, 5]


def test_last_point_belongs_to_the_range():
    curve = Curve([0.0, 1.0, 2.0], [0.0, 1.0, 5.0], interpolation="step", post="cycle")
    assert curve(2.0) == 5.0  # x = x_{n-1} gives y_{n-1}, whatever the behaviour
    assert curve(np.nextafter(2.0, 3.0)) == 0.0
    assert curve(4.0) == 0.0  # the period boundaries x_0 + kL give y_0


def test_derivative_conventions():
    curve = Curve([0.0, 1.0, 3.0], [0.0, 2.0, 3.0], pre="gradient", post="oscillate")
    assert curve(0.5, nu=1) == 2.0
    assert curve(1.0, nu=1) == 0.5  # at a knot: the right-hand derivative
    assert curve(0.0, nu=1) == 2.0
    assert curve(-1.0, nu=1) == 2.0
    # at x_{n-1}, the right-hand side is the post behaviour: oscillate runs back
    assert curve(3.0, nu=1) == -0.5
    assert curve(3.5, nu=1) == -0.5
    assert Curve([0.0, 1.0], [0.0, 2.0])(1.0, nu=1) == 0.0  # constant after the last point
    assert Curve([0.0, 1.0], [0.0, 2.0], post="cycle")(1.0, nu=1) == 2.0


def test_nan_and_infinities():
    curve = Curve([0.0, 1.0], [1.0, 3.0], pre="gradient", post="constant")
    out = curve([np.nan, np.inf, -np.inf, 0.5])
    assert math.isnan(out[0]) and out[1] == 3.0 and out[2] == -np.inf and out[3] == 2.0
    cyc = Curve([0.0, 1.0], [1.0, 3.0], pre="cycle", post="cycle")
    assert np.all(np.isnan(cyc([np.inf, -np.inf, np.nan])))
    flat = Curve([0.0, 1.0], [1.0, 1.0], pre="gradient", post="gradient")
    assert flat([np.inf, -np.inf]).tolist() == [1.0, 1.0]


def test_shapes():
    scalar = Curve([0.0, 1.0], [0.0, 1.0])
    vec = Curve([0.0, 1.0], [[0.0, 1.0, 2.0], [1.0, 2.0, 3.0]])
    assert isinstance(scalar(0.5), float) and scalar(np.float64(0.5)) == 0.5
    assert scalar(np.zeros((2, 3))).shape == (2, 3)
    assert scalar([]).shape == (0,)
    assert vec(0.5).shape == (3,) and vec(np.zeros((4, 5))).shape == (4, 5, 3)
    assert vec.dim == 3 and not vec.is_scalar and scalar.is_scalar and scalar.dim == 1
    one = Curve([0.0, 1.0], [[0.0], [1.0]])
    assert not one.is_scalar and one(0.5).shape == (1,)


def test_properties_and_repr():
    tin = [[0.0, 0.0], [0.7, 1.0], [1.8, 2.0]]
    tout = [[0.3, 0.0], [1.2, 1.0], [2.0, 2.0]]
    curve = Curve([0, 1, 2], [0, 1, 2], tin, tout, ["bezier", "step", "linear"], "cycle", "gradient", name="curve_0")
    assert curve.name == "curve_0"
    assert curve.n_points == 3 and curve.segment_interpolation == ("bezier", "step")
    assert curve.interpolation == ("bezier", "step", "linear")
    assert (curve.pre, curve.post) == ("cycle", "gradient")
    assert curve.domain == (0.0, 2.0)
    np.testing.assert_array_equal(curve.in_tangent, tin)
    for arr in (curve.input, curve.output, curve.in_tangent, curve.out_tangent):
        with pytest.raises(ValueError):
            arr[0] = 1.0  # read-only
    cin, cout = curve.corrected_handles()
    np.testing.assert_array_equal(cin, tin)
    np.testing.assert_array_equal(cout, tout)
    assert curve.regressive_segments() == ()
    assert "curve_0" in repr(curve) and "n_points=3" in repr(curve)
    assert Curve([0, 1], [0, 1]).corrected_handles() is None


def test_regressive_segments_report_and_fix():
    # dim 0 fine; dim 1: out handle backwards, in handle overreaching past the start
    tin = [[0.0, 0.0, 0.0, 0.0], [0.6, 1.0, -0.5, 2.0]]
    tout = [[0.3, 0.2, -0.2, 1.0], [1.0, 1.0, 1.0, 1.0]]
    curve = Curve([0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], tin, tout, "bezier")
    (corr,) = curve.regressive_segments()
    assert corr.segment == 0 and corr.dim == 1
    assert corr.out_backwards and corr.overreach and not corr.in_backwards
    assert corr.out_handle == (0.0, 0.0)
    # Keep Ratio with a zero-width start: the end width becomes 1 - 1e-5, the slope kept
    assert corr.in_handle[0] == pytest.approx(1.0 - (1.0 - 1e-5), abs=1e-15)
    slope = (1.0 - 2.0) / (1.0 - -0.5)
    assert corr.in_handle[1] == pytest.approx(1.0 - (1.0 - 1e-5) * slope, abs=1e-14)
    cin, cout = curve.corrected_handles()
    assert tuple(cin[1, 2:]) == corr.in_handle and tuple(cout[0, 2:]) == corr.out_handle
    # writing the corrected handles back gives the same curve, with nothing left to correct
    fixed = Curve([0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], cin, cout, "bezier")
    assert fixed.regressive_segments() == ()
    xq = np.linspace(-0.5, 1.5, 101)
    np.testing.assert_allclose(fixed(xq), curve(xq), rtol=0, atol=1e-13)
    # and the evaluation runs forwards: values are a function of x (monotone X(t))
    assert np.all(np.isfinite(curve(xq)))


def test_near_vertical_and_vertical_segments_are_exact_enough():
    # an exact vertical tangent at t = 1/2 (widths 1 and 1: allowed, not regressive)
    curve = Curve([0.0, 1.0], [0.0, 1.0], [[0.0, 0.0], [0.0, 1.0]], [[1.0, 0.0], [1.0, 1.0]], "bezier")
    assert curve.regressive_segments() == ()
    xq = np.linspace(0.0, 1.0, 1001)
    v = curve(xq)
    assert np.all(np.diff(v) >= 0)
    # x(t) = 4 (t - 1/2)^3 + 1/2, y(t) = 3t^2 - 2t^3: check against the closed form
    t = 0.5 + np.cbrt((xq - 0.5) / 4.0)
    np.testing.assert_allclose(v, 3 * t**2 - 2 * t**3, atol=1e-5)  # conditioning: cbrt(eps)
    far = np.abs(xq - 0.5) > 1e-3
    np.testing.assert_allclose(v[far], (3 * t**2 - 2 * t**3)[far], atol=1e-12)


def test_clustered_knots_fall_back_to_searchsorted():
    xs = np.concatenate([np.arange(50) * 1e-9, [1.0, 1000.0]])
    ys = np.sin(np.arange(xs.size))
    curve = Curve(xs, ys)
    xq = np.concatenate(
        [xs, np.random.default_rng(0).uniform(0, 1000.0, 200), np.random.default_rng(1).uniform(0, 5e-8, 200)]
    )
    ref = np.array([reference_value(curve, float(x)) for x in xq])
    np.testing.assert_allclose(curve(xq), ref, rtol=1e-12, atol=1e-12)


def test_many_points():
    rng = np.random.default_rng(4)
    n = 3000
    xs = np.cumsum(rng.uniform(0.1, 1.0, n))
    ys = rng.normal(size=n)
    h = np.append(np.diff(xs), 1.0)
    hl = np.insert(np.diff(xs), 0, 1.0)
    tout = np.stack([xs + rng.uniform(0, 0.6, n) * h, ys + rng.normal(size=n) * 0.3], axis=1)
    tin = np.stack([xs - rng.uniform(0, 0.6, n) * hl, ys + rng.normal(size=n) * 0.3], axis=1)
    curve = Curve(xs, ys, tin, tout, "bezier", "cycle", "oscillate")
    xq = rng.uniform(xs[0] - 10, xs[-1] + 10, 300)
    ref = np.array([reference_value(curve, float(x)) for x in xq])
    np.testing.assert_allclose(curve(xq), ref, rtol=0, atol=1e-9)


# ---------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"input": [], "output": []}, "TC110 the curve has no points"),
        ({"input": [0, 1, 1], "output": [0, 1, 2]}, "strictly increasing"),
        ({"input": [0, 2, 1], "output": [0, 1, 2]}, "strictly increasing"),
        ({"input": [0, np.nan], "output": [0, 1]}, "finite"),
        ({"input": [0, 1], "output": [0, np.inf]}, "finite"),
        ({"input": [0, 1], "output": [0, 1, 2]}, "3"),
        ({"input": [[0, 1]], "output": [0]}, "input 1 is a table, not a number"),
        ({"input": [0, 1], "output": [[0, 1], [2]]}, "output 2 has 1 number"),
        ({"input": [0, 1], "output": np.zeros((2, 0))}, "the outputs are empty tables"),
        ({"input": ["a", 1], "output": [0, 1]}, "not a number"),
        ({"input": [True, False], "output": [0, 1]}, "a boolean"),
        ({"input": "01", "output": [0, 1]}, "string"),
        ({"input": [0, 1], "output": [0, 1], "interpolation": "cubic"}, "unknown interpolation"),
        ({"input": [0, 1], "output": [0, 1], "interpolation": ["linear"]}, "has 1 entry but `input` has 2"),
        (
            {"input": [0, 1], "output": [0, 1], "interpolation": ["linear", 3]},
            "interpolation 2 is a number, not a string",
        ),
        ({"input": [0, 1], "output": [0, 1], "pre": "cyclic"}, "unknown pre_behaviour"),
        ({"input": [0, 1], "output": [0, 1], "post": None}, "`post_behaviour` must be a string"),
        ({"input": [0, 1], "output": [0, 1], "interpolation": "bezier"}, "TC103 a bezier segment needs handles"),
        ({"input": [0, 1], "output": [0, 1], "in_tangent": [[0, 0], [1, 1]]}, "`in_tangent` without `out_tangent`"),
        (
            {"input": [0, 1], "output": [0, 1], "in_tangent": [[0, 0], [1, 1]], "out_tangent": [[0, 0, 0], [1, 1, 1]]},
            "has 3 numbers, but a scalar curve needs 2",
        ),
        (
            {
                "input": [0, 1],
                "output": [[0, 1], [1, 1]],
                "in_tangent": [[0, 0], [1, 1]],
                "out_tangent": [[0, 0], [1, 1]],
            },
            "a 2-dimensional curve needs 4",
        ),
        (
            {"input": [0, 1], "output": [0, 1], "in_tangent": [[0, 0], [1, np.nan]], "out_tangent": [[0, 0], [1, 1]]},
            "finite",
        ),
    ],
)
def test_invalid_arguments_raise_value_error(kwargs, message):
    """The rules judge `Curve`'s arguments (the same findings as lint gives for the table)."""
    with pytest.raises(ValueError, match=re.escape(message)):
        Curve(**kwargs)


def test_invalid_evaluation_arguments():
    curve = Curve([0, 1], [0, 1])
    with pytest.raises(ValueError):
        curve(0.5, nu=2)
    with pytest.raises(ValueError):
        curve("x")
    with pytest.raises(ValueError):
        curve(0.5, nu=True)


@pytest.mark.parametrize(
    "xs",
    [
        np.cumsum(np.random.default_rng(0).uniform(0.5, 1.5, 40)),
        1e6 + np.cumsum(np.random.default_rng(1).uniform(1e-3, 2e-3, 30)),
        np.array([-1e-300, 0.0, 1e-300, 1.0]),
        np.concatenate([[0.0], np.cumsum(np.random.default_rng(2).exponential(1.0, 60))]),
    ],
)
def test_cell_search_is_exact(xs):
    """The O(1) bucket search equals np.searchsorted(..., "right") - 1, also at bucket edges."""
    curve = Curve(xs, np.zeros(xs.size))
    curve(xs[0])  # build the tables
    bp = curve._bp
    pts = [bp, np.nextafter(bp, -np.inf), np.nextafter(bp, np.inf)]
    if curve._bucket is not None:
        lo, inv, table, _ = curve._bucket
        edges = lo + np.arange(table.size) / inv
        pts += [edges, np.nextafter(edges, -np.inf), np.nextafter(edges, np.inf)]
    pts.append(np.random.default_rng(5).uniform(bp[0], bp[-1], 5000))
    x = np.clip(np.concatenate(pts), bp[0], bp[-1])
    from targetcurves.curves.curve import _Work

    got = curve._search(x, _Work(x.size)).copy()
    np.testing.assert_array_equal(got, np.searchsorted(bp, x, "right") - 1)
