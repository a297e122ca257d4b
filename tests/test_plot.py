"""Plots: read the figure back (Line2D data, patches, texts) and check it against the curve."""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from oracle import need_module

matplotlib = need_module("matplotlib", "the plot extra")
matplotlib.use("Agg")

from targetcurves.curves.curve import Curve  # noqa: E402
from targetcurves.plot import (  # noqa: E402
    INSTALL_HINT,
    Marker,
    MatplotlibMissing,
    default_range,
    plot_curve_findings,
    plot_curves,
    plot_findings,
)

ELEVATOR = dict(
    input=[-1, 0, 1],
    output=[-25, 0, 20],
    in_tangent=[[-1, -25], [-1 / 3, 0], [2 / 3, 20]],
    out_tangent=[[-2 / 3, -25], [1 / 3, 0], [1, 20]],
    interpolation="bezier",
)
# segment 0: the out handle of point 0 overreaches to x = 1.6 (beyond point 1): regressive
REGRESSIVE = dict(
    input=[0, 1, 2],
    output=[0, 1, 0],
    in_tangent=[[0, 0], [0.2, 1.5], [1.5, 0.5]],
    out_tangent=[[1.6, 0.8], [1.5, 1.2], [2, 0]],
    interpolation="bezier",
    post="gradient",
)


def lines(ax) -> dict:
    return {line.get_gid(): line for line in ax.get_lines() if line.get_gid()}


def patches(ax) -> dict:
    return {p.get_gid(): p for p in ax.patches if p.get_gid()}


def texts(ax) -> dict:
    return {t.get_gid(): t.get_text() for t in ax.texts if t.get_gid()}


def visible_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_lines()]


def only_axes(fig):
    (ax,) = visible_axes(fig)
    return ax


CURVES = {
    "bezier": Curve(**ELEVATOR, pre="gradient", post="oscillate"),
    "step": Curve(
        [0, 0.45, 0.5, 1], [0, 1, 0, 0], interpolation=["step", "linear", "step", "step"], pre="cycle", post="cycle"
    ),
    "relative": Curve([0, 0.1], [0, 360], pre="cycle_relative", post="cycle_relative"),
    "vector": Curve([0, 2, 3], [[0, 0, 1], [0.5, 0.4, 0.7], [1, -1, 0]], pre="oscillate", post="cycle"),
    "regressive": Curve(**REGRESSIVE),
    "single": Curve([0.5], [2.0], pre="cycle", post="gradient"),
}


# ----------------------------------------------------------------------------- the curve itself


@pytest.mark.parametrize("name", sorted(CURVES))
def test_drawn_curve_is_the_evaluator_output(name):
    curve = CURVES[name]
    ax = only_axes(plot_curves({name: curve}))
    found = lines(ax)
    for d in range(curve.dim):
        for role in ("pre", "curve", "post"):
            line = found[f"{role}:{d}"]
            x = np.asarray(line.get_xdata(), dtype=float)
            y = np.asarray(line.get_ydata(), dtype=float)
            assert x.size >= 1 and np.all(np.diff(x) > 0)
            expected = np.asarray(curve(x), dtype=float).reshape(x.size, -1)[:, d]
            np.testing.assert_array_equal(y, expected)


@pytest.mark.parametrize("name", sorted(CURVES))
def test_pieces_cover_the_range_and_meet_at_the_ends(name):
    curve = CURVES[name]
    lo, hi = default_range(curve)
    x0, x1 = curve.domain
    found = lines(only_axes(plot_curves({name: curve})))
    pre, inside, post = (found[f"{r}:0"].get_xdata() for r in ("pre", "curve", "post"))
    assert pre[0] == lo and pre[-1] == x0
    assert inside[0] == x0 and inside[-1] == x1
    assert post[0] == x1 and post[-1] == hi
    assert found["pre:0"].get_linestyle() == "--" and found["curve:0"].get_linestyle() == "-"


def test_every_knot_and_its_cycled_images_are_sampled_exactly():
    curve = CURVES["step"]
    found = lines(only_axes(plot_curves({"step": curve})))
    inside = found["curve:0"].get_xdata()
    for knot in curve.input:
        assert knot in inside
    # the step from 0 to 1 at 0.45 is drawn upright: the float just below, then the knot
    below = np.nextafter(0.45, -np.inf)
    i = list(inside).index(0.45)
    assert inside[i - 1] == below
    assert found["curve:0"].get_ydata()[i - 1] == 0.0 and found["curve:0"].get_ydata()[i] == 1.0
    # in the cycled post region the step at the knot's image (1.45) is drawn upright too: two
    # samples a few floats apart, either side of the jump (the cycle's arithmetic may move the
    # jump by a float or two, hence the neighbours)
    post, values = found["post:0"].get_xdata(), found["post:0"].get_ydata()
    jumps = np.flatnonzero((values[:-1] == 0.0) & (values[1:] > 0.999))
    gaps = post[jumps + 1] - post[jumps]
    near = np.abs(post[jumps] - 1.45) < 1e-12
    assert near.any() and np.all(gaps[near] < 1e-12)


def test_oscillate_images_are_sampled_in_mirrored_periods():
    curve = Curve([0, 0.3, 1], [0, 1, 0], interpolation=["step", "step", "step"], post="oscillate")
    found = lines(only_axes(plot_curves({"c": curve}, range=(0, 2))))
    post = found["post:0"].get_xdata()
    # the period after the last point runs backwards: the knot 0.3 appears at 2 - 0.3 = 1.7
    mirrored = 1.0 + (1.0 - 0.3)
    assert np.min(np.abs(post - mirrored)) <= 4e-16


def test_many_periods_fall_back_to_the_grid_and_the_knots():
    curve = Curve([0, 1e-3], [0, 1], pre="cycle", post="cycle")
    found = lines(only_axes(plot_curves({"c": curve}, range=(-1e4, 1e4), samples=500)))
    total = sum(found[f"{r}:0"].get_xdata().size for r in ("pre", "curve", "post"))
    assert 500 <= total < 600  # 10^7 periods: their knots are not all sampled


def test_draws_into_a_given_figure():
    from matplotlib.figure import Figure

    figure = Figure()
    assert plot_curves({"b": CURVES["bezier"]}, figure=figure) is figure
    assert "curve:0" in lines(only_axes(figure))


# ----------------------------------------------------------------------------- knots and handles


def test_knots_are_the_points():
    curve = CURVES["vector"]
    found = lines(only_axes(plot_curves({"v": curve})))
    for d in range(3):
        knots = found[f"knots:{d}"]
        assert knots.get_linestyle() == "None" and knots.get_marker() == "o"
        np.testing.assert_array_equal(knots.get_xdata(), [0, 2, 3])
        np.testing.assert_array_equal(knots.get_ydata(), np.asarray(curve.output)[:, d])


def test_handles_run_from_the_knot_to_the_handle_position():
    found = lines(only_axes(plot_curves({"elevator": CURVES["bezier"]})))
    expected = {
        "handle:0:0:out": ([-1, -2 / 3], [-25, -25]),
        "handle:0:1:in": ([0, -1 / 3], [0, 0]),
        "handle:0:1:out": ([0, 1 / 3], [0, 0]),
        "handle:0:2:in": ([1, 2 / 3], [20, 20]),
    }
    handles = {gid: line for gid, line in found.items() if gid.startswith("handle:")}
    assert set(handles) == set(expected)  # the first point's in handle and last out handle are unused
    for gid, (x, y) in expected.items():
        np.testing.assert_allclose(handles[gid].get_xdata(), x, rtol=0, atol=1e-15)
        np.testing.assert_allclose(handles[gid].get_ydata(), y, rtol=0, atol=1e-15)
    assert not any(gid.startswith("authored:") for gid in found)


def test_handles_of_each_dimension_use_their_own_pair():
    curve = Curve(
        [0, 1],
        [[0, 10], [1, 20]],
        in_tangent=[[0, 0, 0, 10], [0.7, 0.9, 0.6, 25]],
        out_tangent=[[0.25, 0.1, 0.3, 5], [1, 1, 1, 20]],
        interpolation="bezier",
    )
    found = lines(only_axes(plot_curves({"c": curve})))
    np.testing.assert_array_equal(found["handle:1:0:out"].get_xdata(), [0, 0.3])
    np.testing.assert_array_equal(found["handle:1:0:out"].get_ydata(), [10, 5])
    np.testing.assert_array_equal(found["handle:0:1:in"].get_xdata(), [1, 0.7])
    np.testing.assert_array_equal(found["handle:0:1:in"].get_ydata(), [1, 0.9])


def test_regressive_handles_are_drawn_as_written_and_as_corrected():
    curve = CURVES["regressive"]
    found = lines(only_axes(plot_curves({"r": curve})))
    authored = found["authored:0:0:out"]
    np.testing.assert_array_equal(authored.get_xdata(), [0, 1.6])
    np.testing.assert_array_equal(authored.get_ydata(), [0, 0.8])
    assert authored.get_linestyle() == ":"
    used = found["handle:0:0:out"]
    hx, hy = used.get_xdata()[1], used.get_ydata()[1]
    assert 0 < hx < 1.6  # shortened, so that the curve no longer runs backwards
    assert hy / hx == pytest.approx(0.8 / 1.6)  # Keep Ratio keeps the handle's slope
    _, cout = curve.corrected_handles()
    assert (hx, hy) == (cout[0, 0], cout[0, 1])
    # the handles of segment 1 were not regressive: no authored copy
    assert "authored:0:1:out" not in found and "authored:0:2:in" not in found


# ----------------------------------------------------------------------------- behaviours


def test_behaviour_regions_span_the_default_range():
    curve = CURVES["vector"]  # domain 0..3: one period each side
    ax = only_axes(plot_curves({"v": curve}))
    regions = patches(ax)
    pre, post = regions["region:pre"], regions["region:post"]
    assert (pre.get_x(), pre.get_width()) == (-3, 3)
    assert (post.get_x(), post.get_width()) == (3, 3)
    assert ax.get_xlim() == (-3, 6)
    labels = texts(ax)
    assert labels["label:pre"] == "pre: oscillate" and labels["label:post"] == "post: cycle"


def test_behaviour_regions_span_a_requested_range():
    curve = CURVES["relative"]
    ax = only_axes(plot_curves({"r": curve}, range=(-0.35, 0.42)))
    regions = patches(ax)
    assert regions["region:pre"].get_x() == -0.35
    assert regions["region:pre"].get_x() + regions["region:pre"].get_width() == 0
    assert regions["region:post"].get_x() == 0.1
    assert regions["region:post"].get_x() + regions["region:post"].get_width() == pytest.approx(0.42, abs=1e-15)
    found = lines(ax)
    assert found["pre:0"].get_xdata()[0] == -0.35 and found["post:0"].get_xdata()[-1] == 0.42
    # cycle_relative adds 360 per period: the value at -0.35 is -3.5 turns
    assert found["pre:0"].get_ydata()[0] == pytest.approx(-1260)


def test_a_range_inside_the_input_range_has_no_regions():
    ax = only_axes(plot_curves({"b": CURVES["bezier"]}, range=(-0.5, 0.5)))
    assert not patches(ax)
    found = lines(ax)
    assert "pre:0" not in found and "post:0" not in found
    x = found["curve:0"].get_xdata()
    assert x[0] == -0.5 and x[-1] == 0.5


def test_a_single_point_curve_is_drawn_about_its_point():
    ax = only_axes(plot_curves({"s": CURVES["single"]}))
    found = lines(ax)
    assert set(np.unique(np.concatenate([found[f"{r}:0"].get_ydata() for r in ("pre", "curve", "post")]))) == {2.0}
    assert set(patches(ax)) == {"region:pre", "region:post"}


# ----------------------------------------------------------------------------- dimensions, titles, grid


def test_one_colour_per_dimension_with_a_legend():
    ax = only_axes(plot_curves({"v": CURVES["vector"]}))
    found = lines(ax)
    colours = [found[f"curve:{d}"].get_color() for d in range(3)]
    assert len(set(colours)) == 3
    assert [found[f"pre:{d}"].get_color() for d in range(3)] == colours
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["x", "y", "z"]


def test_many_dimensions_are_numbered():
    curve = Curve([0, 1], np.arange(10.0).reshape(2, 5))
    ax = only_axes(plot_curves({"five": curve}))
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["0", "1", "2", "3", "4"]


def test_a_scalar_curve_has_no_dimension_legend():
    assert only_axes(plot_curves({"b": CURVES["bezier"]})).get_legend() is None


def test_title_names_the_curve_and_the_file():
    ax = only_axes(plot_curves({"parts.2.deflection": CURVES["bezier"]}, file="examples/aircraft.graphics"))
    assert "parts.2.deflection" in ax.get_title(loc="left")
    assert "examples/aircraft.graphics" in ax.get_title(loc="left")


def test_several_curves_make_a_grid_titled_by_the_file():
    fig = plot_curves(CURVES, file="a.graphics")
    shown = visible_axes(fig)
    assert [ax.get_title(loc="left") for ax in shown] == list(CURVES)
    assert fig.get_suptitle() == "a.graphics"
    rows, cols = shown[0].get_subplotspec().get_gridspec().get_geometry()
    assert rows * cols >= len(CURVES) and rows >= 2
    assert all(not ax.get_visible() for ax in fig.axes if ax not in shown and not ax.get_label().startswith("<"))


def test_a_title_overrides_the_file():
    fig = plot_curves({"a": CURVES["step"], "b": CURVES["bezier"]}, file="x.graphics", title="My curves")
    assert fig.get_suptitle() == "My curves"


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="no curves"):
        plot_curves({})
    with pytest.raises(ValueError, match="range"):
        plot_curves({"b": CURVES["bezier"]}, range=(1, 1))
    with pytest.raises(ValueError, match="range"):
        plot_curves({"b": CURVES["bezier"]}, range=(0, float("inf")))


def test_a_bare_curve_is_accepted():
    ax = only_axes(plot_curves(Curve([0, 1], [0, 1], name="ramp")))
    assert ax.get_title(loc="left") == "ramp"


def test_without_matplotlib_the_error_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MatplotlibMissing, match=r"pip install 'targetcurves\[plot\]'") as caught:
        plot_curves({"b": CURVES["bezier"]})
    assert isinstance(caught.value, ImportError)
    assert "targetcurves[plot]" in INSTALL_HINT


# ----------------------------------------------------------------------------- files


def test_png_and_svg_are_valid_files_of_plausible_size(tmp_path):
    fig = plot_curves(CURVES, file="a.graphics")
    png, svg = tmp_path / "grid.png", tmp_path / "grid.svg"
    fig.savefig(png, dpi=80)
    fig.savefig(svg)
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert 20_000 < len(data) < 3_000_000
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert width > height > 300
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg")
    ids = {element.get("id") for element in root.iter()}
    assert {"curve:0", "region:pre", "knots:0", "authored:0:0:out"} <= ids
    assert 50_000 < svg.stat().st_size < 20_000_000


# ----------------------------------------------------------------------------- findings


def test_findings_at_points_are_ringed_and_others_go_to_the_title():
    curve = CURVES["regressive"]
    marks = [Marker("TC114", "regressive tangent", point=0), Marker("TC115", "unused tangents")]
    ax = only_axes(plot_curves({"r": curve}, findings={"r": marks}))
    ring = lines(ax)["finding:TC114:0"]
    np.testing.assert_array_equal(ring.get_xdata(), [0])
    np.testing.assert_array_equal(ring.get_ydata(), [0])
    assert "TC114" in [t.get_text() for t in ax.texts]
    assert "TC115 unused tangents" in ax.get_title(loc="right")


def _loaded(tmp_path, text):
    from targetcurves.data.loader import Loader

    path = tmp_path / "f.graphics"
    path.write_text(text)
    return path, Loader().load(path).table


FILE = """
good = { input = { 0, 1 }, output = { 0, 1 } }
bent =
{
	input = { 0, 1, 2 }
	output = { 0, 1, 0 }
	in_tangent = { { 0, 0 }, { 0.2, 1.5 }, { 1.5, 0.5 } }
	out_tangent = { { 1.6, 0.8 }, { 1.5, 1.2 }, { 2, 0 } }
	interpolation = "bezier"
}
backwards = { input = { 0, 2, 1 }, output = { 0, 1, 2 } }
"""


def _diagnostic(code, message, span):
    from targetcurves.core.diagnostics import Diagnostic

    return Diagnostic(code, message, span, severity="warning")


def test_a_finding_is_placed_at_the_point_its_span_lies_in(tmp_path):
    path, table = _loaded(tmp_path, FILE)
    bent = table["bent"]
    at_tangent = _diagnostic("TC114", "regressive tangent", bent["out_tangent"].value_span(1))
    at_curve = _diagnostic("TC110", "about the whole curve", bent.span)
    fig = plot_curve_findings("bent", Curve(**REGRESSIVE), [at_tangent, at_curve], table=bent, file=str(path))
    ax = only_axes(fig)
    assert "finding:TC114:0" in lines(ax)
    assert "TC110" in ax.get_title(loc="right")
    # a number inside a flat table: the third input is point 2
    backwards = table["backwards"]
    third = _diagnostic("TC106", "inputs not increasing", backwards["input"].value_span(3))
    ax = only_axes(plot_curve_findings("backwards", None, [third], table=backwards))
    found = lines(ax)
    np.testing.assert_array_equal(found["points:0"].get_xdata(), [0, 2, 1])  # as written, in order
    np.testing.assert_array_equal(found["finding:TC106:2"].get_xdata(), [1])


def test_plot_findings_writes_one_png_per_curve_with_findings(tmp_path):
    path, table = _loaded(tmp_path, FILE)
    findings = {
        "good": (Curve([0, 1], [0, 1]), []),
        "bent": (Curve(**REGRESSIVE), [_diagnostic("TC114", "regressive", table["bent"]["out_tangent"].value_span(1))]),
        "backwards": (None, [_diagnostic("TC106", "inputs not increasing", table["backwards"]["input"].value_span(3))]),
    }
    out = tmp_path / "plots"
    written = plot_findings(path, findings, out)
    stem = str(path).lstrip("/").replace("/", "__")
    assert [p.name for p in written] == [f"{stem}.bent.png", f"{stem}.backwards.png"]
    for p in written:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
    assert plot_findings(path, {"good": (Curve([0, 1], [0, 1]), [])}, tmp_path / "none") == []
    assert not (tmp_path / "none").exists()


# ----------------------------------------------------------------------------- the command


PNG = b"\x89PNG\r\n\x1a\n"


def run_cli(*argv):
    from targetcurves.cli import main

    return main(["plot", *map(str, argv)])


@pytest.fixture
def example(tmp_path, examples_dir):
    """A copy of the example (with its include), so that files written next to it stay in tmp."""
    import shutil

    shutil.copytree(examples_dir, tmp_path / "examples")
    return tmp_path / "examples" / "aircraft.graphics"


@pytest.fixture
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")


def test_cli_writes_a_grid_of_the_example(example, tmp_path, capsys):
    out = tmp_path / "grid.png"
    assert run_cli(example, "--all", "-o", out) == 0
    assert out.read_bytes()[:8] == PNG and out.stat().st_size > 50_000
    assert f"wrote {out}" in capsys.readouterr().out


def test_cli_svg_of_one_curve_by_the_last_part_of_its_path(example, tmp_path):
    out = tmp_path / "one.svg"
    assert run_cli(example, "--curve", "deflection", "--range", "-2", "2", "-o", out) == 0
    root = ET.parse(out).getroot()
    ids = {element.get("id") for element in root.iter()}
    assert {"curve:0", "handle:0:1:out", "region:pre", "region:post"} <= ids


def test_cli_without_a_display_writes_next_to_the_file(example, no_display, capsys):
    assert run_cli(example, "--curve", "parts.2.deflection") == 0
    single = example.with_name("aircraft.graphics.parts.2.deflection.png")
    assert single.read_bytes()[:8] == PNG
    assert str(single) in capsys.readouterr().out
    assert run_cli(example) == 0  # six curves: all of them, as a grid
    grid = example.with_name("aircraft.graphics.png")
    assert grid.read_bytes()[:8] == PNG
    assert str(grid) in capsys.readouterr().out


def test_cli_on_a_desktop_opens_a_window(example, monkeypatch):
    import targetcurves.cli.plot as command

    shown = []
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(command, "_show", lambda curves, options: shown.append(list(curves)) or True)
    assert run_cli(example, "--curve", "sweep", "--curve", "lights.beacon.intensity") == 0
    assert shown == [["lights.sweep", "lights.beacon.intensity"]]
    assert not list(example.parent.glob("*.png"))


def test_cli_on_a_desktop_without_a_window_backend_writes_a_file(example, monkeypatch, capsys):
    monkeypatch.setenv("DISPLAY", ":0")  # matplotlib was set to Agg above: no window possible
    assert run_cli(example, "--curve", "sweep") == 0
    captured = capsys.readouterr()
    assert "no window backend" in captured.err
    assert example.with_name("aircraft.graphics.lights.sweep.png").exists()


def test_cli_unknown_curve_suggests_and_lists(example, capsys):
    assert run_cli(example, "--curve", "lights.sweeep") == 2
    err = capsys.readouterr().err
    assert "no curve `lights.sweeep`" in err and "did you mean `lights.sweep`" in err
    assert "parts.1.rotation" in err


def test_cli_ambiguous_short_name(tmp_path, capsys):
    path = tmp_path / "two.graphics"
    path.write_text(
        "a = { size = { input = { 0, 1 }, output = { 0, 1 } } }\nb = { size = { input = { 0, 1 }, output = { 1, 0 } } }\n"
    )
    assert run_cli(path, "--curve", "size") == 2
    assert "a.size, b.size" in capsys.readouterr().err


def test_cli_many_curves_need_a_choice(tmp_path, capsys, no_display):
    path = tmp_path / "many.graphics"
    path.write_text("".join(f"c{i} = {{ input = {{ 0, 1 }}, output = {{ 0, {i} }} }}\n" for i in range(13)))
    assert run_cli(path) == 2
    err = capsys.readouterr().err
    assert "13 curves" in err and "--curve" in err and "--all" in err
    assert run_cli(path, "--all") == 0
    assert path.with_name("many.graphics.png").exists()


def test_cli_skips_curves_that_cannot_be_evaluated(tmp_path, capsys):
    path = tmp_path / "mixed.graphics"
    path.write_text(
        "good = { input = { 0, 1 }, output = { 0, 1 } }\nbad = { input = { 0, 2, 1 }, output = { 0, 1, 2 } }\n"
    )
    out = tmp_path / "mixed.png"
    assert run_cli(path, "-o", out) == 1
    err = capsys.readouterr().err
    assert f"{path}:2:" in err and "TC106" in err  # the finding, with its position
    assert "skipped `bad`" in err
    assert out.read_bytes()[:8] == PNG
    assert run_cli(path, "--curve", "bad", "-o", out) == 1
    assert "nothing to plot" in capsys.readouterr().err


def test_cli_bad_input_is_reported_with_its_position(tmp_path, capsys):
    path = tmp_path / "broken.graphics"
    path.write_text("c = { input = { 0, 1 }, output = { 0, 1 }\n")
    assert run_cli(path, "-o", tmp_path / "x.png") == 1  # TC001
    err = capsys.readouterr().err
    assert f"{path}:" in err and "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


def test_cli_a_file_without_curves(tmp_path, capsys):
    path = tmp_path / "plain.graphics"
    path.write_text('model = "a.mesh"\n')
    assert run_cli(path) == 1
    assert "no curves" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, message",
    [
        (("--range", "1", "0"), "A below B"),
        (("--range", "0", "nan"), "finite"),
        (("--range", "0", "x"), "two numbers"),
        (("-o", "out.jpg"), ".png, .svg or .pdf"),
        (("-o", "missing/out.png"), "does not exist"),
        (("--curve", "a", "--all"), "not allowed with"),
    ],
)
def test_cli_bad_usage_exits_2(example, capsys, args, message, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    try:
        code = run_cli(example, *args)
    except SystemExit as exit:  # argparse's own checks
        code = exit.code
    assert code == 2
    assert message in capsys.readouterr().err


def test_cli_without_matplotlib_says_how_to_install(example, monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert run_cli(example, "-o", tmp_path / "x.png") == 2
    assert "pip install 'targetcurves[plot]'" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


def test_plot_findings_takes_the_records_of_read_curves(tmp_path):
    from targetcurves.curves.reader import read_curves

    path, table = _loaded(tmp_path, FILE)
    records = read_curves(table)
    by_path = {record.path: record for record in records}
    assert not by_path["good"].diagnostics and not by_path["backwards"].usable
    written = plot_findings(path, records, tmp_path / "plots")
    names = {p.name.rsplit(".", 2)[-2] for p in written}
    assert "backwards" in names and "good" not in names
    # the finding about the input out of order sits on point 2 (the third input, 1)
    backwards = by_path["backwards"]
    ax = only_axes(plot_curve_findings("backwards", None, backwards.diagnostics, table=backwards.table))
    rings = [gid for gid in lines(ax) if gid.startswith("finding:")]
    assert any("TC106" in gid and gid.endswith(":2") for gid in rings)


def test_a_curve_without_readable_points_shows_its_findings():
    from targetcurves.core.diagnostics import Diagnostic

    fig = plot_curve_findings("odd", None, [Diagnostic("TC110", "a curve without `output`")])
    (ax,) = [a for a in fig.axes if a.get_visible()]
    text = " ".join(t.get_text() for t in ax.texts)
    assert "cannot be evaluated" in text and "TC110 a curve without `output`" in text
