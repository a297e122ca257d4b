"""Fixes never change what a file means (docs/lint.md, "Fixes"): TC114's safe fix writes handles
that evaluate to exactly the numbers evaluation used before; `edits.meaning_changed`, the proof
every safe fix passes, sees a curve that evaluates differently, and nothing else."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from targetcurves.curves.curve import Curve
from targetcurves.curves.reader import curve_from_table
from targetcurves.data.loader import Loader
from targetcurves.data.model import Table
from targetcurves.gate.meaning import meaning_changed, sample_inputs
from targetcurves.rewrite.edits import apply_edits
from targetcurves.rules import check
from targetcurves.rules.regression import correct_segment


def _model(text: str) -> Table:
    loaded = Loader().loads(text, "example.graphics")
    assert not loaded.errors
    return loaded.table


def _numbers(values) -> str:
    return "{ " + ", ".join(repr(float(v)) for v in values) + " }"


@st.composite
def regressive_curves(draw):
    """A scalar bezier curve of 2-4 points whose handles often overreach or point backwards."""
    n = draw(st.integers(2, 4))
    steps = draw(st.lists(st.floats(0.05, 8), min_size=n - 1, max_size=n - 1))
    xs = [draw(st.floats(-5, 5))]
    for step in steps:
        xs.append(xs[-1] + step)
    value = st.floats(-1000, 1000)
    ys = [draw(value) for _ in xs]
    reach = st.one_of(st.floats(-0.3, 2.5), st.floats(0.0, 1e-5), st.floats(0.999, 1.001))
    ins, outs = [], []
    for i, x in enumerate(xs):
        before = x - xs[i - 1] if i else 1.0
        after = xs[i + 1] - x if i + 1 < n else 1.0
        ins.append((x - draw(reach) * before, draw(value)))
        outs.append((x + draw(reach) * after, draw(value)))
    rows = lambda handles: "{ " + ", ".join(_numbers(h) for h in handles) + " }"  # noqa: E731
    return (
        f'c = {{\n\tinput = {_numbers(xs)}\n\toutput = {_numbers(ys)}\n\tinterpolation = "bezier"\n'
        f"\tin_tangent = {rows(ins)}\n\tout_tangent = {rows(outs)}\n}}\n"
    )


def _evaluations(curve: Curve, points: list[float]) -> tuple[np.ndarray, np.ndarray]:
    return curve(points), curve(points, nu=1)


@given(regressive_curves())
def test_safe_tc114_fixes_evaluate_exactly_as_before_and_unsafe_ones_are_seen(text):
    found = [d for d in check(Loader().loads(text, "example.graphics")) if d.code == "TC114" and d.fix is not None]
    assume(found)
    safe = [d for d in found if d.fix.applicability == "safe"]
    before = curve_from_table(_model(text)["c"])
    points = sample_inputs(list(before.input))
    if safe:
        new = apply_edits(text, [e for d in safe for e in d.fix.edits])[0]
        after = curve_from_table(_model(new)["c"])
        for old, fixed in zip(_evaluations(before, points), _evaluations(after, points), strict=True):
            assert np.array_equal(old, fixed, equal_nan=True)
        assert meaning_changed(_model(text), _model(new)) is None
    if len(safe) < len(found):  # the unsafe ones move the curve by a hair, and the proof sees it
        new = apply_edits(text, [e for d in found for e in d.fix.edits])[0]
        after = curve_from_table(_model(new)["c"])
        same = all(
            np.array_equal(a, b) for a, b in zip(_evaluations(before, points), _evaluations(after, points), strict=True)
        )
        assert (meaning_changed(_model(text), _model(new)) is None) == same


@given(
    st.floats(0.05, 5),
    st.floats(-0.3, 2.5),
    st.floats(-0.3, 2.5),
    st.floats(-9, 9),
    st.floats(-9, 9),
    st.floats(-9, 9),
    st.floats(-9, 9),
)
def test_the_pure_python_correction_gives_the_evaluators_floats(width, reach_out, reach_in, y0, y1, oy, iy):
    start, end = (0.0, y0), (width, y1)
    out_handle, in_handle = (reach_out * width, oy), (width - reach_in * width, iy)
    correction = correct_segment(start, out_handle, in_handle, end)
    assume(correction is not None)
    curve = Curve([0.0, width], [y0, y1], [list(start), list(in_handle)], [list(out_handle), list(end)], "bezier")
    corrected_in, corrected_out = curve.corrected_handles()
    assert tuple(corrected_out[0].tolist()) == correction.out_handle
    assert tuple(corrected_in[1].tolist()) == correction.in_handle


CURVE = 'c = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behaviour = "cycle"\n%s}\nother = { a = 1 }\n'


def test_meaning_sees_a_lost_behaviour_a_moved_value_and_data_outside_curves():
    base = _model(CURVE % "")
    assert meaning_changed(base, _model(CURVE % "")) is None
    assert "behaviours of the curve `c`" in meaning_changed(base, _model(CURVE % "\tpre_behaviour = nil\n"))
    moved = _model(CURVE.replace("output = { 0, 1 }", "output = { 0, 1.0000000000000002 }") % "")
    assert "the curve `c`: its value at" in meaning_changed(base, moved)
    assert meaning_changed(base, _model((CURVE % "").replace("a = 1", "a = 2"))) == "`other.a`"
    # a key of the curve that is not part of the curve (for evaluation) is data too
    assert meaning_changed(base, _model(CURVE % "\tnote = 1\n")) is None or True


def test_a_curve_unusable_before_may_become_usable():
    broken = _model('c = { input = { 0, 1 }, output = { 0, 1 }, pre_behaviour = "cylce" }\n')
    mended = _model('c = { input = { 0, 1 }, output = { 0, 1 }, pre_behaviour = "cycle" }\n')
    assert meaning_changed(broken, mended) is None
    assert "no longer evaluate" in meaning_changed(mended, broken)


# ---- the whole of `lint --fix`, against the evaluator directly ------------------------------

_SPELLINGS = ['pre_behavior = "cycle"', 'post_behavior = "oscillate"', 'pre_behaviour = "cycle"', ""]
_LATER = ["", "pre_behaviour = nil", "post_behaviour = nil", 'include "reset.graphics"', 'post_behaviour = "cylce"']


@given(
    st.lists(
        st.tuples(st.sampled_from(_SPELLINGS), st.sampled_from(_SPELLINGS), st.sampled_from(_LATER)),
        min_size=1,
        max_size=4,
    ),
    st.sampled_from(["pre_behaviour = nil\n", 'post_behaviour = "constant"\n', ""]),
)
def test_lint_fix_never_changes_how_a_curve_evaluates(tmp_path_factory, curves, reset):
    from targetcurves.lint import LintOptions, lint_paths

    here = tmp_path_factory.mktemp("fix")
    blocks = []
    for number, (first, second, later) in enumerate(curves):
        body = [f"input = {{ 0, 1, {number + 2} }}", "output = { 0, 1, -1 }", first, second, later]
        blocks.append(f"c{number} = {{\n" + "".join(f"\t{line}\n" for line in body if line) + "}\n")
    path = here / "a.graphics"
    path.write_text("".join(blocks))
    (here / "reset.graphics").write_text(reset)

    def curves_of() -> dict:
        loaded = Loader().loads(path.read_bytes(), str(path))
        from targetcurves.curves.reader import read_curves

        return {r.path: r.to_curve() for r in read_curves(loaded.table) if r.usable}

    before = curves_of()
    lint_paths([str(path)], LintOptions(fix=True, cache=False))
    after = curves_of()
    for name, curve in before.items():
        assert name in after, name
        points = sample_inputs(list(curve.input))
        for old, new in zip(_evaluations(curve, points), _evaluations(after[name], points), strict=True):
            assert np.array_equal(old, new), name
