"""Curves at the edges of floating point: one validity, decided by the rules.

The property (issue 18, "One validity"): over documents pushed to the float limits (values near
±1.8e308, subnormals, huge handles, every behaviour and method), when lint finds no error every
command (`eval`, `convert` to JSON and USD, `curves`, the plot's data) and the API succeed with
finite values over the range the commands show (docs/curves.md#near-the-float-limits), and
where USD cannot hold a number its converter says so with its own code (TC803), exit 1, never
an internal error; when lint finds an error, `eval` and `convert` exit 1 naming the same codes.
Then the evaluator near the limits against the same curve scaled down by powers of two.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from targetcurves import Curve
from targetcurves.cli import main
from targetcurves.curves.reader import find_curves
from targetcurves.data.loader import loads
from targetcurves.facts.spacing import evenly_spaced
from targetcurves.plot import default_range, sample_inputs
from targetcurves.rules import check
from targetcurves.rules.limits.tc117_value_overflow import range_ends

MAX = sys.float_info.max
EDGES = [MAX, 1.7e308, 1e308, 8.99e307, 1e300, 2.0**1020, 1.0, 0.5, 2.2250738585072014e-308, 1e-310, 5e-324, 0.0]
edge = st.sampled_from([*EDGES, *(-v for v in EDGES if v)]) | st.floats(
    -MAX, MAX, allow_nan=False, allow_infinity=False
)
BEHAVIOURS = ["constant", "gradient", "cycle", "oscillate", "cycle_relative"]


@st.composite
def edge_documents(draw: st.DrawFn) -> str:
    xs = sorted(draw(st.lists(edge, min_size=1, max_size=4, unique_by=float)))
    n = len(xs)
    dim = draw(st.sampled_from([0, 1, 2]))  # 0: a scalar curve
    rows = [[draw(edge) for _ in range(max(dim, 1))] for _ in xs]
    method = draw(st.sampled_from(["linear", "step", "bezier"]))
    lines = ["input = { " + ", ".join(map(repr, xs)) + " }"]
    shown = [repr(r[0]) if dim == 0 else "{ " + ", ".join(map(repr, r)) + " }" for r in rows]
    lines.append("output = { " + ", ".join(shown) + " }")
    lines.append(f'interpolation = "{method}"')
    if method == "bezier":
        for key in ("in_tangent", "out_tangent"):
            handles = [[draw(edge) for _ in range(2 * max(dim, 1))] for _ in range(n)]
            lines.append(f"{key} = {{ " + ", ".join("{ " + ", ".join(map(repr, h)) + " }" for h in handles) + " }")
    for side in ("pre", "post"):
        lines.append(f'{side}_behaviour = "{draw(st.sampled_from(BEHAVIOURS))}"')
    return "\n".join(lines) + "\n"


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(list(argv))
    return status, out.getvalue(), err.getvalue()


def shown_inputs(xs: list[float]) -> list[float]:
    """Where the commands show a curve: its knots, their midpoints, and a grid over its range
    and one period each side (the range ends included)."""
    low, high = (float(v) for v in range_ends(xs))
    middles = [a / 2 + b / 2 for a, b in zip(xs, xs[1:], strict=False)]
    return sorted({*xs, *middles, *evenly_spaced(low, high, 9)})


@settings(max_examples=60)
@given(edge_documents())
def test_lint_clean_edge_curves_work_everywhere_and_errors_are_refused_alike(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "edge.curve"
        path.write_text(text, encoding="utf-8")
        file = str(path)
        errors = sorted({d.code for d in check(_loaded(text, file)) if d.severity == "error"})
        if errors:
            for argv in (("eval", file, "--at", "0"), ("convert", file, "--to", "curves-json", "-o", file + ".json")):
                status, _, err = run(*argv)
                assert status == 1, (argv[0], err)
                assert sorted(set(re.findall(r"\bTC\d{3}\b", err))) == errors, (argv[0], err)
            return
        [curve] = find_curves(loads(text, file)).values()
        xs = [float(x) for x in curve.input]
        at = shown_inputs(xs)
        values = np.asarray(curve(np.array(at)))
        assert np.isfinite(values).all(), (at, values)
        for x in at:
            status, out, err = run("eval", file, "--format", "json", f"--at={x!r}")
            assert status == 0, err
            assert None not in np.ravel(json.loads(out)["output"]).tolist(), (x, out)
        assert run("curves", file)[0] == 0
        status, _, err = run("convert", file, "--to", "curves-json", "-o", file + ".json")
        assert status == 0, err
        status, _, err = run("convert", file, "--to", "usda", "-o", file + ".usda")
        assert status == 0 or (status == 1 and set(re.findall(r"\bTC\d{3}\b", err)) == {"TC803"}), err
        assert "internal error" not in err
        low, high = default_range(curve)
        assert math.isfinite(low) and math.isfinite(high)
        plotted = np.asarray(curve(sample_inputs(curve, low, high, samples=64)))
        assert np.isfinite(plotted).all()


def _loaded(text: str, file: str):
    from targetcurves.data.loader import Loader

    return Loader().loads(text, file)


def test_the_issues_curves_evaluate_where_they_are_finite() -> None:
    # a span beyond the floats, a cycle at the largest float, Bezier handles at ±1e308
    assert Curve([-1e308, 1e308], [0, 1])([-1e308, 0.0, 1e308]).tolist() == [0.0, 0.5, 1.0]
    cycled = Curve([0, 1], [1.7e308, -1.7e308], post="cycle")
    assert cycled([0.5, 1.0, 1.5, 2.25]).tolist() == [0.0, -1.7e308, 0.0, 0.85e308]
    bezier = Curve([0, 1], [0, 1], [[0, 0], [0.7, 1e308]], [[0.3, -1e308], [1, 1]], "bezier")
    # symmetric handles: at x = 0.5, t = 0.5 and the value is 1/8 (exact up to the cancellation
    # of ±3/8 * 1e308: a relative 1e-16 of the curve's reach)
    assert abs(bezier(0.5) - 0.125) < 1e-15 * 1e308
    assert np.isfinite(bezier(np.linspace(0, 1, 101))).all()


def test_a_value_that_truly_overflows_names_its_input_and_the_behaviour() -> None:
    curve = Curve([0, 1], [0, 1e307], post="gradient", pre="cycle_relative")
    with pytest.raises(
        ValueError, match=r"value at x = 100\.0 is beyond the largest float: the post behaviour `gradient`"
    ):
        curve([0.5, 100.0])
    with pytest.raises(ValueError, match=r"x = -1e\+300 .* the pre behaviour `cycle_relative`"):
        curve(-1e300)


def test_a_slope_beyond_the_floats_still_extrapolates_finite_values() -> None:
    curve = Curve([0, 1e-300], [0, 1e308], pre="gradient")  # slope 1e608
    assert curve([-1e-301, -1e-300]).tolist() == pytest.approx([-1e307, -1e308], rel=1e-15)


@settings(max_examples=60)
@given(
    st.lists(st.floats(-1, 1, allow_nan=False), min_size=2, max_size=5, unique=True).map(sorted),
    st.data(),
    st.sampled_from(["linear", "bezier"]),
    st.sampled_from(BEHAVIOURS),
    st.integers(1018, 1023),
    st.integers(1010, 1023),
)
def test_near_the_limits_a_curve_evaluates_as_its_scaled_down_copy(xs, data, method, post, ex, ey) -> None:
    """Scaling by powers of two is exact: the curve at 2^ex, 2^ey evaluates as the one at 1, 1
    does, scaled (to the rounding of the evaluation: 1e-13 of the outputs' reach)."""
    n = len(xs)
    ys = data.draw(st.lists(st.floats(-0.9, 0.9), min_size=n, max_size=n))
    tangents = {}
    if method == "bezier":
        # handles within a third of the neighbouring segments, of some width: no correction,
        # no vertical tangent (next to one, one ulp of x moves the value a lot)
        gaps = [min(b - a for a, b in zip(xs, xs[1:], strict=False))] * n
        ins = [
            [x - data.draw(st.floats(0.05, 0.33)) * g, data.draw(st.floats(-0.9, 0.9))]
            for x, g in zip(xs, gaps, strict=True)
        ]
        outs = [
            [x + data.draw(st.floats(0.05, 0.33)) * g, data.draw(st.floats(-0.9, 0.9))]
            for x, g in zip(xs, gaps, strict=True)
        ]
        tangents = {"in_tangent": ins, "out_tangent": outs}
    small = Curve(xs, ys, interpolation=method, pre="constant", post=post, **tangents)
    sx, sy = 2.0**ex, 2.0**ey
    scaled = {k: [[h[0] * sx, h[1] * sy] for h in v] for k, v in tangents.items()}
    # (inside the range only: outside, `gradient` may leave the floats, which TC117 refuses)
    big = Curve.construct_fast([x * sx for x in xs], [y * sy for y in ys], interpolation=method, post=post, **scaled)
    at = np.array(evenly_spaced(xs[0], xs[-1], 33))
    reach = max(abs(y) for y in ys + [h[1] for v in tangents.values() for h in v]) or 1.0
    expected = np.asarray(small(at)) * sy
    got = np.asarray(big(at * sx))
    assert np.all(np.abs(got - expected) <= 1e-13 * reach * sy)


def test_a_complex_number_is_not_a_number_here() -> None:
    from targetcurves.facts.curvefacts import CurveError

    with pytest.raises(CurveError, match=r"TC109 input 2 is a complex number \(`1j`\), not a number"):
        Curve([0, 1j], [0, 1])


def test_the_first_evaluation_takes_memory_proportional_to_the_points() -> None:
    """docs/curves.md#precision-and-speed: the tables of a general Bezier curve are built in
    chunks, about 2 KB a point at the peak (was 6 KB); the bound here is generous."""
    import tracemalloc

    n = 100_000
    rng = np.random.default_rng(7)
    xs = np.cumsum(rng.uniform(0.5, 1.5, n))
    ys = rng.normal(size=n)
    gaps_after, gaps_before = np.append(np.diff(xs), 1.0), np.insert(np.diff(xs), 0, 1.0)
    out_x, in_x = xs + rng.uniform(0.05, 0.9, n) * gaps_after, xs - rng.uniform(0.05, 0.9, n) * gaps_before
    tout = np.stack([out_x, ys + rng.normal(size=n) * (out_x - xs)], axis=1)
    tin = np.stack([in_x, ys + rng.normal(size=n) * (in_x - xs)], axis=1)
    curve = Curve.construct_fast(xs, ys, tin, tout, "bezier")
    tracemalloc.start()
    try:
        curve(xs[:1])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak / n < 4000, f"{peak / n:.0f} bytes per point"


@pytest.mark.parametrize(
    "text",
    [
        "input = { -1e308, 1e308 }\noutput = { 0, 1 }\n",
        'input = { 0, 1 }\noutput = { 1.7e308, -1.7e308 }\npost_behaviour = "cycle"\n',
        'input = { 0, 1 }\noutput = { 0, 1 }\ninterpolation = "bezier"\n'
        "in_tangent = { { 0, 0 }, { 0.7, 1e308 } }\nout_tangent = { { 0.3, -1e308 }, { 1, 1 } }\n",
    ],
)
def test_plot_says_why_a_curve_wider_than_its_axes_is_not_drawn(text, tmp_path, monkeypatch) -> None:
    pytest.importorskip("matplotlib", reason="plot needs matplotlib (the plot extra)")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "wide.curve").write_text(text, encoding="utf-8")
    status, _, err = run("plot", "wide.curve", "-o", "wide.svg")
    assert status == 0, err
    svg = (tmp_path / "wide.svg").read_text(encoding="utf-8")
    assert "cannot be drawn" in svg and "beyond the largest float" in svg
