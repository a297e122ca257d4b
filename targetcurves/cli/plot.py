"""`targetcurves plot FILE [--curve NAME ...] [--all] [--range A B] [-o OUT]`.

A thin shell over `targetcurves.plot`: choose the curves, then show the figure in a window (on a
desktop) or write it (with `-o`, or next to FILE when there is no display). matplotlib is
imported only here and in `targetcurves.plot`, lazily.

Exit codes: 0 plotted; 1 plotted, but some chosen curves cannot be evaluated (their findings are
printed and they are left out), or nothing could be plotted; 2 bad usage, an unreadable file,
matplotlib missing, an output that cannot be written.
"""

from __future__ import annotations

import io
import math
import os
import sys
from pathlib import Path

from ..core.diagnostics import ParseError
from . import EXIT_FINDINGS, EXIT_OK, UsageError
from .common import print_diagnostics
from .curvefiles import add_include_root, label, listing, no_curves, read_file_curves, resolve_curve

#: without --curve or --all, a file with at most this many curves is plotted whole
DEFAULT_MAX_CURVES = 12
FORMATS = (".png", ".svg", ".pdf")


def configure(parser) -> None:
    parser.add_argument("input", metavar="FILE", help="the file whose curves to draw")
    which = parser.add_mutually_exclusive_group()
    which.add_argument(
        "--curve",
        action="append",
        default=[],
        metavar="NAME",
        help="a curve by its dotted path (or a unique last part of it: `deflection`); repeatable",
    )
    which.add_argument(
        "--all",
        action="store_true",
        help=f"every curve of the file (the default when it has at most {DEFAULT_MAX_CURVES})",
    )
    parser.add_argument(
        "--range",
        nargs=2,
        type=_number,
        metavar=("A", "B"),
        help="the inputs to show (default: each curve's input range widened by one period on each side)",
    )
    parser.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="write the figure to OUT (.png, .svg or .pdf) instead of opening a window",
    )
    parser.add_argument(
        "--samples", type=int, default=1500, metavar="N", help="evaluations across the range (default 1500)"
    )
    parser.add_argument("--dpi", type=int, default=150, metavar="N", help="resolution of a PNG (default 150)")
    parser.add_argument("--title", metavar="TEXT", help="the figure's title (default: the file's name)")
    add_include_root(parser)


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--range needs two numbers, not `{text}`") from None
    if not math.isfinite(value):
        raise UsageError(f"--range needs finite numbers, not `{text}`")
    return value


def run(args) -> int:
    out = _check_arguments(args)
    from .. import plot

    try:
        plot.require_matplotlib()
    except ImportError:
        raise UsageError(plot.INSTALL_HINT) from None
    found = read_file_curves(args.input, args)
    if isinstance(found, int):
        return found
    records = {record.path: record for record in found.records}
    if not records:
        return no_curves(args.input)
    chosen = _choose(args, list(records))

    curves, skipped = {}, []
    for name in chosen:
        record = records[name]
        if name in found.lacking:
            skipped.append(name)
            lacking = found.lacking[name]
            print(
                f"targetcurves: `{label(name)}` lacks what an include that failed holds "
                f"({lacking.filename}:{lacking.line}:{lacking.column}, above)",
                file=sys.stderr,
            )
            continue
        try:
            curves[name] = record.to_curve()
        except ValueError as error:  # CurveError carries the findings; a bare one, a message
            skipped.append(name)
            if isinstance(error, ParseError) and error.diagnostics:
                print_diagnostics(error.diagnostics)
            else:  # the rules passed what the evaluator refuses: say so, at the curve
                print(f"{_where(record, args.input)}: the curve cannot be evaluated: {error}\n", file=sys.stderr)
    for name in skipped:
        print(f"targetcurves: skipped `{label(name)}`: it cannot be evaluated (above)", file=sys.stderr)
    if not curves:
        print("targetcurves: nothing to plot", file=sys.stderr)
        return EXIT_FINDINGS
    code = max(found.status, EXIT_FINDINGS if skipped else EXIT_OK)

    options = dict(range=args.range, file=args.input, title=args.title, samples=args.samples)
    if out is None and _has_display() and _show(curves, options):
        return code
    if out is None:
        out = plot.figure_path(args.input, next(iter(curves)) if len(curves) == 1 else None)
    figure = plot.plot_curves(curves, **options)
    _write(figure, out, args.dpi)
    print(f"targetcurves: wrote {out}")
    return code


def _where(record, file) -> str:
    span = record.table.span
    return f"{span.path}:{span.line}:{span.column}" if span is not None else str(file)


def _check_arguments(args) -> Path | None:
    if args.range is not None and not args.range[0] < args.range[1]:
        raise UsageError(f"--range A B needs A below B (got {args.range[0]:g} {args.range[1]:g})")
    if not 2 <= args.samples <= 1_000_000:
        raise UsageError("--samples must be between 2 and 1000000")
    if not 10 <= args.dpi <= 1200:
        raise UsageError("--dpi must be between 10 and 1200")
    if args.output is None:
        return None
    out = Path(args.output)
    if out.suffix.lower() not in FORMATS:
        raise UsageError(f"cannot tell the format of `{out}`: name it .png, .svg or .pdf")
    if out.is_dir():
        raise UsageError(f"`{out}` is a folder; give a file name ending in .png, .svg or .pdf")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise UsageError(f"cannot write `{out}`: the folder `{folder}` does not exist")
    return out


def _choose(args, names: list[str]) -> list[str]:
    if args.all:
        return names
    if not args.curve:
        if len(names) > DEFAULT_MAX_CURVES:
            raise UsageError(
                f"{args.input} has {len(names)} curves; choose with --curve NAME (repeatable), "
                f"or pass --all for a grid of all of them. The curves: {listing(names)}"
            )
        return names
    chosen = []
    for wanted in args.curve:
        name = resolve_curve(wanted, names, args.input)
        if name not in chosen:
            chosen.append(name)
    return chosen


def _has_display() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _show(curves, options) -> bool:
    """Open a window; False when matplotlib has no interactive backend here (write instead)."""
    import matplotlib
    from matplotlib.backend_bases import FigureManagerBase

    try:
        import matplotlib.pyplot as pyplot

        figure = pyplot.figure()
    except Exception:  # a broken GUI toolkit: fall back to a file
        return False
    # a non-interactive backend (Agg, ...) gives the base manager, which opens no window
    if type(getattr(figure.canvas, "manager", None)) in (FigureManagerBase, type(None)):
        pyplot.close(figure)
        backend = matplotlib.get_backend()
        print(
            f"targetcurves: matplotlib has no window backend here ({backend}); writing a file instead", file=sys.stderr
        )
        return False
    from ..plot import plot_curves

    plot_curves(curves, figure=figure, **options)
    manager = getattr(figure.canvas, "manager", None)
    if manager is not None:
        manager.set_window_title(f"targetcurves plot {options['file']}")
    pyplot.show()
    return True


def _write(figure, out: Path, dpi: int) -> None:
    from ..core.fileio import write_atomic

    buffer = io.BytesIO()
    figure.savefig(buffer, format=out.suffix.lower()[1:], dpi=dpi)
    try:
        write_atomic(out, buffer.getvalue())
    except OSError as error:
        raise UsageError(f"cannot write `{out}`: {error.strerror or error}") from None
