"""Plots of curves: the curve as the evaluator computes it, its knots, handles and behaviours.

matplotlib is an optional extra (``pip install 'targetcurves[plot]'``); it is imported on first
use, never when this module is imported. Without it the functions raise
:class:`MatplotlibMissing` (an ``ImportError``) whose message says how to install it.

Public surface:

* :func:`plot_curves` ``(curves, *, range=None, title=None, file=None, findings=None,
  samples=1500, figure=None) -> Figure`` — one small plot per curve, in a grid.
* :func:`plot_findings` ``(path, records, out_dir) -> list[Path]`` — for
  ``targetcurves lint --plot DIR``: one PNG per curve that has findings, the findings marked;
  :func:`plot_curve_findings` gives the Figure of one of them.
* :func:`default_range`, :func:`sample_inputs`, :func:`behaviour_regions` — what the plot uses,
  for tests and for users who draw their own.

What a plot shows, and how a program finds it again (every artist has a ``gid``, also the
``id`` of its element in an SVG):

=============================  ===========================================================
gid                            artist
=============================  ===========================================================
``curve:D``                    Line2D, the curve inside its input range, output dimension D
``pre:D`` / ``post:D``         Line2D, dashed: the curve in the pre / post region
``knots:D``                    Line2D, markers only: the points (input_i, output_i[D])
``handle:D:I:in|out``          Line2D, the handle of point I as evaluated (knot → handle)
``authored:D:I:in|out``        Line2D, dotted: a regressive handle as written in the file
``region:pre|post``            Rectangle, shaded: the region outside the input range
``label:pre|post``             Text: the behaviour's name in its region
``finding:CODE:I``             Line2D: a finding at point I (a red ring on the knot)
=============================  ===========================================================

Every value drawn is the evaluator's: the curve is sampled densely over the range, at each knot
and at each knot's images in the cycled regions, and one float either side of them, so that
steps and cycle jumps are drawn upright and corners land exactly.
"""

from __future__ import annotations

import builtins
import io
import math
import re
import sys
import textwrap
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .facts.spacing import evenly_spaced

__all__ = [
    "INSTALL_HINT",
    "Marker",
    "MatplotlibMissing",
    "behaviour_regions",
    "default_range",
    "dimension_labels",
    "figure_path",
    "plot_curve_findings",
    "plot_curves",
    "plot_findings",
    "require_matplotlib",
    "sample_inputs",
]

INSTALL_HINT = "plotting needs matplotlib, an optional extra: pip install 'targetcurves[plot]'"

# Colours: x/y/z as in Blender's graph editor; a scalar curve in a calm blue.
SCALAR_COLOUR = "#2f6db5"
XYZ_COLOURS = ("#e0474c", "#3f9b3f", "#3b6fd6")
MANY_COLOURS = ("#e0474c", "#3f9b3f", "#3b6fd6", "#d9a400", "#8e44ad", "#16a2a8", "#e67e22", "#7f8c8d")
HANDLE_COLOUR = "#4a4a4a"
AUTHORED_COLOUR = "#e8590c"
FINDING_COLOUR = "#d62728"
REGION_COLOUR = "#9aa0a6"
TEXT_COLOUR = "#3c4043"

MAX_IMAGES = 20000  # knot images sampled in cycled regions; beyond this the dense grid alone
MAX_TITLE = 72


class MatplotlibMissing(ImportError):
    """matplotlib is not installed; the message says how to install it."""


@dataclass(frozen=True)
class Marker:
    """A finding to mark on a plot: at point ``point`` (0-based) or, with None, in the title."""

    code: str
    message: str = ""
    point: int | None = None
    severity: str = "error"


# ----------------------------------------------------------------------------- what to draw


def default_range(curve) -> tuple[float, float]:
    """The input range widened by one period on each side (±1 for a single-point curve), so
    that cycles and oscillations show."""
    x0, x1 = (float(v) for v in curve.domain)
    period = x1 - x0
    if not period > 0:
        pad = max(1.0, abs(x0) * 0.5)
        low, high = x0 - pad, x0 + pad
    else:
        low, high = x0 - period, x1 + period
    # within the floats: a period beyond them reaches their ends (docs/curves.md#near-the-float-limits)
    return (max(low, -sys.float_info.max), min(high, sys.float_info.max))


def behaviour_regions(curve, lo: float, hi: float) -> list[tuple[str, str, float, float]]:
    """The parts of [lo, hi] outside the curve's input range: (side, behaviour, start, end),
    side "pre" or "post", in order; empty where the range does not leave the input range."""
    x0, x1 = (float(v) for v in curve.domain)
    regions = []
    if lo < x0:
        regions.append(("pre", curve.pre, lo, min(x0, hi)))
    if hi > x1:
        regions.append(("post", curve.post, max(x1, lo), hi))
    return regions


def sample_inputs(curve, lo: float, hi: float, samples: int = 1500) -> np.ndarray:
    """Sorted inputs in [lo, hi] at which to evaluate for drawing: an even grid, the knots, the
    images of the knots in cycled regions, each with its neighbouring floats."""
    xs = np.asarray(curve.input, dtype=float)
    x0, x1 = float(xs[0]), float(xs[-1])
    special = [xs, np.array([lo, hi])]
    period = x1 - x0
    # near the float limits the images of the knots overflow to ±inf, which are dropped below
    # (not finite, or outside [lo, hi]): no warning for a user to read
    with np.errstate(over="ignore", invalid="ignore"):
        looping = {b for b in (curve.pre, curve.post) if b in ("cycle", "oscillate", "cycle_relative")}
        if looping and period > 0:
            start, stop = (lo - x0) / period, (hi - x0) / period
            if math.isfinite(start) and math.isfinite(stop) and (stop - start + 3) * xs.size <= MAX_IMAGES:
                shifts = np.arange(math.floor(start) - 1, math.ceil(stop) + 2, dtype=float) * period
                special.append((xs[None, :] + shifts[:, None]).ravel())
                if "oscillate" in looping:  # odd periods run backwards: the knots mirrored
                    special.append((((x0 + x1) - xs)[None, :] + shifts[:, None]).ravel())
        points = np.concatenate(special)
        points = points[np.isfinite(points)]
        around = np.concatenate([points, np.nextafter(points, -np.inf), np.nextafter(points, np.inf)])
    grid = np.array(evenly_spaced(lo, hi, max(2, int(samples))))
    out = np.unique(np.concatenate([grid, around]))
    return out[(out >= lo) & (out <= hi)]


def dimension_labels(dim: int, scalar: bool) -> list[str]:
    """Legend labels of the output dimensions: x/y/z up to three, else 0..D-1."""
    if scalar:
        return ["value"]
    if dim <= 3:
        return list("xyz"[:dim])
    return [str(d) for d in range(dim)]


def _colours(dim: int, scalar: bool) -> list[str]:
    if scalar:
        return [SCALAR_COLOUR]
    if dim <= 3:
        return list(XYZ_COLOURS[:dim])
    return [MANY_COLOURS[d % len(MANY_COLOURS)] for d in range(dim)]


def _evaluate(curve, x: np.ndarray) -> np.ndarray:
    y = np.asarray(curve(x), dtype=float)
    return y.reshape(x.size, -1)


# ----------------------------------------------------------------------------- matplotlib


def require_matplotlib() -> None:
    """Raise :class:`MatplotlibMissing` (with how to install it) unless matplotlib imports."""
    _matplotlib()


def _matplotlib():
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch, Rectangle
    except ImportError:
        raise MatplotlibMissing(INSTALL_HINT) from None
    return Figure, Line2D, Patch, Rectangle


def _grid_shape(count: int) -> tuple[int, int]:
    """(rows, columns): as square as may be, wider rather than taller, few empty cells."""
    if count <= 3:
        return 1, count
    low = math.ceil(math.sqrt(count))
    cols = min((low, low + 1), key=lambda c: (math.ceil(count / c) * c - count, -c))
    return math.ceil(count / cols), cols


def _shorten(text: str, limit: int = MAX_TITLE) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def plot_curves(
    curves: Mapping[str, Any] | Any,
    *,
    range: tuple[float, float] | None = None,  # noqa: A002 - the CLI option's name
    title: str | None = None,
    file: str | None = None,
    findings: Mapping[str, Iterable[Marker]] | None = None,
    samples: int = 1500,
    figure=None,
):
    """Draw curves, one small plot each (a grid for several), and return the matplotlib Figure.

    ``curves``: ``{name: Curve}`` (a single ``Curve`` is accepted too; its name or "curve" is
    used). An entry may also be None with markers in ``findings``: a curve that cannot be
    evaluated is then shown as its findings only. ``range``: (start, end) of the inputs shown,
    the same for every curve; default :func:`default_range` per curve. ``title``: the figure's
    title (default: ``file``). ``file``: the file the curves come from, named in the titles.
    ``findings``: ``{name: [Marker, ...]}`` to mark on the plots. ``figure``: draw into this
    Figure (for example one made by ``pyplot.figure()``, to show it in a window); default a
    new ``matplotlib.figure.Figure``, which needs no GUI and shows in a notebook.

    Raises ``ValueError`` for an empty mapping or a range whose start is not below its end, and
    :class:`MatplotlibMissing` without matplotlib.
    """
    Figure, Line2D, Patch, Rectangle = _matplotlib()
    if not isinstance(curves, Mapping):
        curves = {getattr(curves, "name", None) or "curve": curves}
    if not curves:
        raise ValueError("there are no curves to plot")
    if range is not None:
        lo, hi = (float(v) for v in range)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"the range must be two finite numbers, start below end (got {lo:g} {hi:g})")
    findings = findings or {}
    rows, cols = _grid_shape(len(curves))
    single = len(curves) == 1
    cell = (4.6, 3.3) if cols <= 4 else (3.8, 2.8)
    size = (8.0, 4.8) if single else (cell[0] * cols, cell[1] * rows + 0.9)
    if figure is None:
        figure = Figure(figsize=size, layout="constrained")
    else:
        figure.set_size_inches(*size)
        figure.set_layout_engine("constrained")
    axes = figure.subplots(rows, cols, squeeze=False)
    used = set()
    for index, (name, curve) in enumerate(curves.items()):
        ax = axes[index // cols][index % cols]
        marks = list(findings.get(name, ()))
        shown = name or (Path(file).name if file else "curve")
        heading = f"{shown}  —  {file}" if single and file and name else shown
        if curve is None:
            _draw_unusable(ax, heading, marks)
            used.add("finding")
            continue
        if isinstance(curve, _RawPoints):
            used |= _draw_raw(ax, curve, heading, marks, Line2D)
            continue
        bounds = (lo, hi) if range is not None else default_range(curve)
        too_wide = _beyond_axes(curve, bounds)
        if too_wide is not None:
            _draw_unusable(ax, heading, marks, headline=f"cannot be drawn: {too_wide}")
            continue
        used |= _draw_curve(ax, curve, bounds, heading, marks, samples, Line2D, Rectangle)
    for index in builtins.range(len(curves), rows * cols):
        axes[index // cols][index % cols].set_visible(False)
    if title or (file and not single):
        figure.suptitle(title or file, fontsize=12, color=TEXT_COLOUR, fontweight="bold")
    _figure_legend(figure, used, Line2D, Patch)
    return figure


def _draw_curve(ax, curve, bounds, heading, marks, samples, Line2D, Rectangle) -> set[str]:
    lo, hi = bounds
    used = {"curve", "knot"}
    x0, x1 = (float(v) for v in curve.domain)
    dim, scalar = int(curve.dim), bool(curve.is_scalar)
    colours = _colours(dim, scalar)
    labels = dimension_labels(dim, scalar)
    _style_axes(ax)

    # the regions outside the input range, shaded and named
    for side, behaviour, a, b in behaviour_regions(curve, lo, hi):
        used.add("region")
        rect = Rectangle(
            (a, 0.0),
            b - a,
            1.0,
            transform=ax.get_xaxis_transform(),
            facecolor=REGION_COLOUR,
            alpha=0.16,
            linewidth=0,
            zorder=0,
            gid=f"region:{side}",
        )
        ax.add_patch(rect)
        ax.text(
            0.5 * (a + b),
            0.97,
            f"{side}: {behaviour}",
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=8,
            color=TEXT_COLOUR,
            style="italic",
            gid=f"label:{side}",
            clip_on=True,
        )

    # the curve: solid inside the input range, dashed outside
    x = sample_inputs(curve, lo, hi, samples)
    y = _evaluate(curve, x)
    for d in range(dim):
        for role, mask in (("pre", x <= x0), ("curve", (x >= x0) & (x <= x1)), ("post", x >= x1)):
            if not mask.any():
                continue
            inside = role == "curve"
            ax.add_line(
                Line2D(
                    x[mask],
                    y[mask, d],
                    color=colours[d],
                    linestyle="-" if inside else "--",
                    linewidth=1.9 if inside else 1.3,
                    label=labels[d] if inside and not scalar else None,
                    gid=f"{role}:{d}",
                    zorder=2,
                )
            )

    # handles: knot -> handle, as evaluated; regressive ones also as written
    used |= _draw_handles(ax, curve, colours, Line2D)

    # the knots
    xs = np.asarray(curve.input, dtype=float)
    ys = np.asarray(curve.output, dtype=float).reshape(xs.size, -1)
    for d in range(dim):
        ax.add_line(
            Line2D(
                xs,
                ys[:, d],
                linestyle="none",
                marker="o",
                markersize=5.5,
                markerfacecolor="white",
                markeredgecolor=colours[d],
                markeredgewidth=1.6,
                gid=f"knots:{d}",
                zorder=5,
            )
        )

    untitled = _mark_points(ax, xs, ys, marks, Line2D)
    if marks:
        used.add("finding")
    ax.set_xlim(lo, hi)
    ax.relim()
    ax.autoscale_view(scalex=False)
    if "region" in used:  # headroom for the behaviours' names
        bottom, top = ax.get_ylim()
        ax.set_ylim(bottom, top + 0.13 * (top - bottom))
    _title(ax, heading, untitled)
    if not scalar:
        ax.legend(loc="best", fontsize=7, frameon=True, framealpha=0.85, handlelength=1.5)
    return used


def _mark_points(ax, xs, ys, marks, Line2D) -> list[Marker]:
    """Ring the knots that findings point at, with their codes; return the other markers."""
    others = []
    by_point: dict[int, list[str]] = {}
    for mark in marks:
        if mark.point is not None and 0 <= mark.point < xs.size:
            by_point.setdefault(mark.point, []).append(mark.code)
        else:
            others.append(mark)
    for point, codes in sorted(by_point.items()):
        codes = list(dict.fromkeys(codes))
        ax.add_line(
            Line2D(
                np.full(ys.shape[1], xs[point]),
                ys[point],
                linestyle="none",
                marker="o",
                markersize=13,
                markerfacecolor="none",
                markeredgecolor=FINDING_COLOUR,
                markeredgewidth=2.0,
                gid=f"finding:{','.join(codes)}:{point}",
                zorder=6,
            )
        )
        ax.annotate(
            ", ".join(codes),
            (xs[point], float(np.max(ys[point]))),
            xytext=(0, 11),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=8,
            color=FINDING_COLOUR,
            fontweight="bold",
            zorder=7,
        )
    return others


def _draw_raw(ax, raw, heading, marks, Line2D) -> set[str]:
    """A curve that cannot be evaluated: its points joined in the order written."""
    _style_axes(ax)
    xs, ys = raw.input, raw.output.reshape(raw.input.size, -1)
    colours = _colours(ys.shape[1], raw.is_scalar)
    for d in range(ys.shape[1]):
        ax.add_line(
            Line2D(
                xs,
                ys[:, d],
                color=colours[d],
                linewidth=1.0,
                linestyle=(0, (1, 2)),
                marker="o",
                markersize=5.5,
                markerfacecolor="white",
                markeredgecolor=colours[d],
                gid=f"points:{d}",
                zorder=4,
            )
        )
    others = _mark_points(ax, xs, ys, marks, Line2D)
    ax.relim()
    ax.autoscale_view()
    ax.margins(0.08)
    _title(ax, heading + "  (cannot be evaluated: points as written)", others)
    return {"knot", "finding"}


def _draw_handles(ax, curve, colours, Line2D) -> set[str]:
    used: set[str] = set()
    corrected = curve.corrected_handles()
    if corrected is None:
        return used
    cin, cout = (np.asarray(t, dtype=float) for t in corrected)
    tin, tout = np.asarray(curve.in_tangent, dtype=float), np.asarray(curve.out_tangent, dtype=float)
    xs = np.asarray(curve.input, dtype=float)
    ys = np.asarray(curve.output, dtype=float).reshape(xs.size, -1)
    bezier = [s for s, m in enumerate(curve.segment_interpolation) if m == "bezier"]
    ends = sorted({(s, "out") for s in bezier} | {(s + 1, "in") for s in bezier})
    for d in range(int(curve.dim)):
        for point, side in ends:
            used_t, authored = (cout, tout) if side == "out" else (cin, tin)
            knot = (xs[point], ys[point, d])
            hx, hy = used_t[point, 2 * d], used_t[point, 2 * d + 1]
            ax.add_line(
                Line2D(
                    [knot[0], hx],
                    [knot[1], hy],
                    color=HANDLE_COLOUR,
                    linewidth=1.0,
                    marker="o",
                    markersize=3.5,
                    markevery=[1],
                    markerfacecolor=colours[d],
                    markeredgecolor=HANDLE_COLOUR,
                    markeredgewidth=0.6,
                    gid=f"handle:{d}:{point}:{side}",
                    zorder=3,
                )
            )
            used.add("handle")
            ax_, ay = authored[point, 2 * d], authored[point, 2 * d + 1]
            if (ax_, ay) != (hx, hy):
                used.add("authored")
                ax.add_line(
                    Line2D(
                        [knot[0], ax_],
                        [knot[1], ay],
                        color=AUTHORED_COLOUR,
                        linewidth=1.2,
                        linestyle=":",
                        marker="x",
                        markersize=5,
                        markevery=[1],
                        gid=f"authored:{d}:{point}:{side}",
                        zorder=2.9,
                    )
                )
    return used


def _beyond_axes(curve, bounds: tuple[float, float]) -> str | None:
    """Why a curve's picture would not fit a plot's axes (matplotlib's transforms need the
    distance across each axis to be a float), or None. Such a curve is fine
    (docs/curves.md#near-the-float-limits): `eval` gives its values."""
    lo, hi = bounds
    if not math.isfinite(hi - lo):
        return "its inputs span beyond the largest float, more than a plot's axes hold; `eval` gives its values"
    parts = [np.asarray(_evaluate(curve, sample_inputs(curve, lo, hi, samples=64)), dtype=float).ravel()]
    handles = curve.corrected_handles()
    if handles is not None:  # drawn too: their outputs are on the same axis
        parts += [np.asarray(h, dtype=float)[:, 1::2].ravel() for h in handles]
        xs = np.concatenate([np.asarray(h, dtype=float)[:, 0::2].ravel() for h in handles])
        if not math.isfinite(max(float(xs.max()), hi) - min(float(xs.min()), lo)):
            return "its handles span beyond the largest float, more than a plot's axes hold; `eval` gives its values"
    values = np.concatenate(parts)
    values = values[np.isfinite(values)]
    if values.size and not math.isfinite(float(values.max()) - float(values.min())):
        return "its values span beyond the largest float, more than a plot's axes hold; `eval` gives them"
    return None


def _draw_unusable(ax, heading, marks, headline: str = "cannot be evaluated") -> None:
    _style_axes(ax)
    ax.set_xticks([])
    ax.set_yticks([])
    lines = [f"{m.code} {m.message}" if m.message else m.code for m in marks]
    ax.text(
        0.5,
        0.5,
        "\n\n".join([textwrap.fill(headline, 60), *(_shorten(t, 60) for t in lines[:8])]),
        transform=ax.transAxes,
        ha="center",
        va="center",
        fontsize=8,
        color=FINDING_COLOUR,
        wrap=True,
    )
    ax.set_title(_shorten(heading), fontsize=10, color=TEXT_COLOUR, loc="left")


def _style_axes(ax) -> None:
    ax.set_facecolor("#fbfbfc")
    ax.grid(True, color="#e3e5e8", linewidth=0.8, zorder=0)
    ax.set_axisbelow(True)
    for spine in ("top", "right"):
        ax.spines[spine].set_visible(False)
    for spine in ("left", "bottom"):
        ax.spines[spine].set_color("#b0b4ba")
    ax.tick_params(labelsize=8, colors=TEXT_COLOUR)
    ax.set_xlabel("input", fontsize=8, color=TEXT_COLOUR)
    ax.set_ylabel("output", fontsize=8, color=TEXT_COLOUR)


def _title(ax, heading: str, marks: list[Marker]) -> None:
    ax.set_title(_shorten(heading), fontsize=10, color=TEXT_COLOUR, loc="left")
    if marks:
        # findings about the whole curve, in red, on the lines above the curve's name
        lines = [_shorten(f"{m.code} {m.message}".strip(), 90) for m in marks[:3]]
        if len(marks) > 3:
            lines.append(f"… and {len(marks) - 3} more")
        ax.set_title("\n".join(lines) + "\n", fontsize=7.5, color=FINDING_COLOUR, loc="right")


def _figure_legend(figure, used: set[str], Line2D, Patch) -> None:
    entries = [
        ("curve", Line2D([], [], color=TEXT_COLOUR, linewidth=1.9), "curve (evaluated)"),
        (
            "knot",
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markerfacecolor="white",
                markeredgecolor=TEXT_COLOUR,
                markeredgewidth=1.6,
            ),
            "knot",
        ),
        (
            "handle",
            Line2D(
                [],
                [],
                color=HANDLE_COLOUR,
                linewidth=1.0,
                marker="o",
                markersize=3.5,
                markevery=[1],
                markerfacecolor="white",
            ),
            "handle",
        ),
        (
            "authored",
            Line2D([], [], color=AUTHORED_COLOUR, linestyle=":", linewidth=1.2, marker="x", markevery=[1]),
            "regressive handle as written",
        ),
        ("region", Patch(facecolor=REGION_COLOUR, alpha=0.3), "outside the input range (dashed): pre/post behaviour"),
        (
            "finding",
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markersize=10,
                markerfacecolor="none",
                markeredgecolor=FINDING_COLOUR,
                markeredgewidth=2.0,
            ),
            "finding",
        ),
    ]
    shown = [(artist, text) for key, artist, text in entries if key in used]
    if not shown:
        return
    across = len(shown) if figure.get_figwidth() >= 9 else min(len(shown), 3)
    figure.legend(
        [a for a, _ in shown],
        [t for _, t in shown],
        loc="outside lower center",
        ncols=across,
        fontsize=8,
        frameon=False,
        handlelength=2.2,
    )


# ----------------------------------------------------------------------------- files


def figure_path(file: str | Path, curve: str | None = None, suffix: str = ".png") -> Path:
    """Where ``targetcurves plot`` writes without ``-o``: next to the file, ``<file>.<curve>.png``
    for one curve, ``<file>.png`` for a grid."""
    file = Path(file)
    name = file.name if curve is None else f"{file.name}.{_safe(curve)}"
    return file.with_name(name + suffix)


def _safe(text: str) -> str:
    """A part of a file name for `text`, different for different texts (docs/plot.md, "File
    names"): letters, digits and `_.+-` are kept, any other character is written as `%XX`, the
    hex of each of its UTF-8 bytes, as in a URL (so `a b`, `a_b` and `a/b` are three names);
    so is a leading `.`, so that no name is hidden. An empty text is `curve`."""
    if not text:
        return "curve"
    quoted = "".join(c if _KEPT.fullmatch(c) else "".join(f"%{b:02X}" for b in c.encode("utf-8")) for c in text)
    return "%2E" + quoted[1:] if quoted.startswith(".") else quoted


_KEPT = re.compile(r"[A-Za-z0-9_.+-]")


# ----------------------------------------------------------------------------- lint --plot


def plot_findings(path: str | Path, records, out_dir: str | Path, *, range=None, taken=None) -> list[Path]:  # noqa: A002
    """Write one PNG per curve of ``path`` that has findings, the findings marked on it.

    For ``targetcurves lint --plot DIR``. ``records``: the curves of one file, as
    ``{dotted_path: record}`` or an iterable of records, where a record is any of

    * a ``targetcurves.curves.reader.CurveRecord`` (what ``read_curve`` / ``read_curves`` give): its
      ``path``, ``table`` and ``diagnostics``; evaluated with ``to_curve()`` when ``usable``;
    * any object with ``curve`` (a ``Curve``, or None when the curve cannot be evaluated), its
      findings as ``diagnostics`` (or ``findings``: a list of ``Diagnostic``), and, in the
      iterable form, its dotted path as ``path`` (or ``name``); an optional ``table`` (the
      curve's data-model ``Table``) lets a finding be placed at its point;
    * a pair ``(curve_or_None, [Diagnostic, ...])``;
    * a bare ``Curve`` (no findings: not plotted).

    A finding whose span lies inside one point's entry of ``input``, ``output``, ``in_tangent``,
    ``out_tangent`` or a per-point ``interpolation`` is marked at that point (a red ring on the
    knot, and its code); any other finding is written in the plot's title. When a record has no
    ``table``, the file is loaded again to find it. A curve that cannot be evaluated is drawn as
    its points where they can be read, else as the list of its findings.

    Files are named ``<path with / as __>.<dotted path>.png`` inside ``out_dir`` (created),
    each part written as :func:`_safe` does (distinct curves, distinct names); ``taken``: a set
    of the names (case folded) already written in this folder by this run, updated: a name
    taken already (the same on a case-insensitive file system) gets ``.2``, ``.3``… before
    ``.png``. Each file is written as a new file, never through a link found at its name.
    Returns the paths written, in order.
    """
    taken = set() if taken is None else taken
    _matplotlib()
    out_dir = Path(out_dir)
    entries = list(_records(records))
    entries = [e for e in entries if e[2]]
    if not entries:
        return []
    from .core.fileio import ensure_folder, write_unnamed

    ensure_folder(out_dir, follow=True)  # the folder the user named (a link is theirs to make)
    root = loaded = None
    written = []
    for name, curve, diagnostics, table in entries:
        if table is None:
            if not loaded:
                root, loaded = _load_root(path), True
            table = _walk(root, name)
        figure = plot_curve_findings(name, curve, diagnostics, table=table, file=str(path), range=range)
        target = _unused(out_dir / f"{_file_stem(path)}.{_safe(name)}.png", taken)
        picture = io.BytesIO()
        figure.savefig(picture, format="png", dpi=110)
        write_unnamed(target, picture.getvalue())  # a link or FIFO planted at the name is replaced
        written.append(target)
    return written


def plot_curve_findings(name: str, curve, diagnostics, *, table=None, file=None, range=None):  # noqa: A002
    """The Figure of one curve with its findings (``Diagnostic``s) marked: what
    :func:`plot_findings` writes. ``table``: the curve's data-model table, to place a finding at
    its point; ``curve`` None: drawn from the table's points as written, where they can be read."""
    marks = [
        Marker(
            getattr(d, "code", "?"),
            getattr(d, "message", ""),
            _point_of(table, getattr(d, "span", None)),
            getattr(d, "severity", "error"),
        )
        for d in diagnostics
    ]
    if curve is None:
        curve = _raw_curve(table, name)
    return plot_curves({name: curve}, range=range, file=file, findings={name: marks})


def _records(records):
    """(name, Curve or None, diagnostics, table or None) of each record (see plot_findings)."""
    items = records.items() if isinstance(records, Mapping) else ((None, r) for r in records)
    for key, record in items:
        table = None
        if isinstance(record, tuple) and len(record) == 2:
            curve, diagnostics = record
            name = key
        elif hasattr(record, "to_curve"):  # targetcurves.curves.reader.CurveRecord
            try:
                curve = record.to_curve()
            except ValueError:  # unusable: drawn from its points as written
                curve = None
            diagnostics, table, name = record.diagnostics, record.table, key or record.path
        elif callable(record) and hasattr(record, "domain"):  # a bare Curve
            curve, diagnostics, name = record, [], key or getattr(record, "name", None)
        else:
            curve = getattr(record, "curve", None)
            diagnostics = getattr(record, "diagnostics", None)
            if diagnostics is None:
                diagnostics = getattr(record, "findings", None) or []
            table = getattr(record, "table", None)
            name = key or getattr(record, "path", None) or getattr(record, "name", None)
        yield ("" if name is None else str(name)), curve, list(diagnostics), table


def _unused(target: Path, taken: set[str]) -> Path:
    """`target`, or `name.N.png` when a name equal to it up to case was written in this run."""
    candidate, number = target, 1
    while candidate.name.casefold() in taken:
        number += 1
        candidate = target.with_name(f"{target.stem}.{number}{target.suffix}")
    taken.add(candidate.name.casefold())
    return candidate


def _file_stem(path) -> str:
    text = str(path).replace("\\", "/")
    while text.startswith("./"):
        text = text[2:]
    return _safe(text.lstrip("/").replace("/", "__"))


def _load_root(path):
    from .data.loader import Loader

    try:
        return Loader().load(path).table
    except Exception:  # a plot must not fail the lint run; without a table findings go to the title
        return None


def _walk(table, dotted: str):
    """The table at a dotted path (``targetcurves.curves.reader.parse_path``), or None."""
    from .curves.reader import parse_path
    from .data.model import Table

    try:
        keys = parse_path(dotted)
    except ValueError:
        return None
    node = table
    for key in keys:
        if not isinstance(node, Table):
            return None
        node = node.get(key)
    return node if isinstance(node, Table) else None


_POINT_KEYS = ("input", "output", "in_tangent", "out_tangent", "interpolation")


def _point_of(table, span) -> int | None:
    """The 0-based point whose entry (in any per-point table) contains ``span``, or None."""
    from .data.model import Table

    if table is None or span is None:
        return None
    for key in _POINT_KEYS:
        sub = table.get(key)
        if not isinstance(sub, Table):
            continue
        whole = sub.span
        if whole is None or whole.path != span.path or not (whole.start <= span.start < whole.end):
            continue
        for i in builtins.range(1, sub.array_length + 1):
            s = sub.value_span(i)
            if s is not None and s.start <= span.start and span.end <= max(s.end, s.start + 1):
                return i - 1
    return None


class _RawPoints:
    """The points of a curve that cannot be evaluated, drawn joined in their written order."""

    def __init__(self, xs, ys, name):
        self.input = xs
        self.output = ys
        self.name = name
        self.dim = 1 if ys.ndim == 1 else ys.shape[1]
        self.is_scalar = ys.ndim == 1
        self.domain = (float(np.min(xs)), float(np.max(xs)))


def _raw_curve(table, name):
    from .data.model import Table

    if table is None:
        return None
    xs, ys = table.get("input"), table.get("output")
    if not (isinstance(xs, Table) and isinstance(ys, Table)) or not xs.is_array or xs.array_length != ys.array_length:
        return None
    try:
        x = np.array([_number(v) for v in xs.array()], dtype=float)
        rows = [v.array() if isinstance(v, Table) else v for v in ys.array()]
        y = np.array([[_number(c) for c in r] if isinstance(r, list) else _number(r) for r in rows], dtype=float)
    except (TypeError, ValueError):
        return None
    if x.size == 0 or y.ndim not in (1, 2) or not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        return None
    return _RawPoints(x, y, name)


def _number(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError("not a number")
    return float(value)
