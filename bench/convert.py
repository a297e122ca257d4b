"""Converting a file of 1,000 curves to .usdc, against a minimal pxr loop authoring the same
splines, measured in one run (issue 5: the converter's overhead <= 1.5x that loop).

    python bench/convert.py               # 1,000 curves, best of 7
    python bench/convert.py --quick       # best of 2
    python bench/convert.py --repeats 15  # best of 15
    python bench/convert.py --samples     # only the time-samples part (issue 10)

The file holds 1,000 curves of 8 points (a quarter of them 3-dimensional, so 1,500 spline
attributes), mixed step / linear / bezier, with handles and all five behaviours. Two
comparisons, both printed with the target's verdict:

- Whole conversion, file -> .usdc: `targetcurves convert FILE -o OUT.usdc` as a function call
  (parse, read every curve once with the curve rules' verdict, author, keep the document,
  write), against a script that loads the same file with targetcurves' loader, walks its
  curve tables, maps them by docs/usd.md#the-spline-mapping and runs the minimal loop. This is the issue's
  comparison: a file converted against the loop that authors the same splines (a loop needs
  the file read too). Loading alone is shown for scale: both sides pay it.
- Write stage, data model -> .usdc: the usdc converter from the loaded data model (with and
  without the document), against the minimal loop alone over knots prepared beforehand, in
  Python lists (Sdf specs in a change block, the fastest way pxr offers; no customData and no
  document, which the converter must write). A second peer does the same through the Usd API
  (`DefinePrim`, `CreateAttribute`, `SetSpline`), as a script commonly would; a third is the
  Sdf loop making its splines the converter's way (one reused `Ts.Knot`), for reference.

Time samples (issue 10), `--samples` alone or after the above: 1,000 curves over 10 s written
with `--animation samples` at 24 fps (a sample every frame and at every knot: 241+ per
component) beside `--animation splines`, time and .usdc size; and the import of 1,000
time-sampled attributes of 241 samples each (a stage authored by pxr, as a DCC exports it)
against a pxr loop that only reads the same samples (GetTimeSamples + Get).

Times are the best of several runs in this process, taken in turns (a busy moment of a shared
machine falls on all alike), each started after a garbage collection. Speed is never asserted
by a test.
"""

from __future__ import annotations

import argparse
import gc
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from targetcurves.facts.constants import BEHAVIOURS  # noqa: E402 - after the path is set
from targetcurves.facts.constants import INTERPOLATIONS as METHODS  # noqa: E402 - after the path is set


def make_file(count: int = 1000, points: int = 8, seed: int = 7, span: float | None = None) -> str:
    """`count` curves of `points` points; with `span`, each curve's input runs from 0 to span."""
    rng = random.Random(seed)
    lines = []
    for c in range(count):
        dim = 3 if c % 4 == 0 else 1
        xs = [0.0]
        for _ in range(points - 1):
            xs.append(round(xs[-1] + rng.uniform(0.2, 2.0), 6))
        if span is not None:
            xs = [round(x * span / xs[-1], 6) for x in xs[:-1]] + [float(span)]
        ys = [[round(rng.uniform(-10, 10), 6) for _ in range(dim)] for _ in xs]
        methods = [rng.choice(METHODS) for _ in xs]
        tin, tout = [], []
        for i, x in enumerate(xs):
            left = xs[i] - xs[i - 1] if i else 1.0
            right = xs[i + 1] - xs[i] if i < points - 1 else 1.0
            row_in, row_out = [], []
            for d in range(dim):
                row_in += [round(x - left / 3, 6), round(ys[i][d] - rng.uniform(-2, 2), 6)]
                row_out += [round(x + right / 3, 6), round(ys[i][d] + rng.uniform(-2, 2), 6)]
            tin.append(row_in)
            tout.append(row_out)

        def rows(table):
            return "\n".join("\t\t\t{ " + ", ".join(map(repr, row)) + " }" for row in table)

        output = ", ".join(repr(row[0]) for row in ys) if dim == 1 else None
        lines.append(f"part_{c // 10} =\n{{\n" if c % 10 == 0 else "")
        lines.append(f"\tcurve_{c % 10} =\n\t{{\n")
        lines.append(f"\t\tinput = {{ {', '.join(map(repr, xs))} }}\n")
        if output is not None:
            lines.append(f"\t\toutput = {{ {output} }}\n")
        else:
            lines.append("\t\toutput =\n\t\t{\n" + rows(ys) + "\n\t\t}\n")
        lines.append("\t\tin_tangent =\n\t\t{\n" + rows(tin) + "\n\t\t}\n")
        lines.append("\t\tout_tangent =\n\t\t{\n" + rows(tout) + "\n\t\t}\n")
        lines.append("\t\tinterpolation = { " + ", ".join(f'"{m}"' for m in methods) + " }\n")
        lines.append(
            f'\t\tpre_behaviour = "{rng.choice(BEHAVIOURS)}"\n\t\tpost_behaviour = "{rng.choice(BEHAVIOURS)}"\n'
        )
        lines.append("\t}\n")
        if c % 10 == 9:
            lines.append("}\n")
    return "".join(lines)


def best_of(functions: dict, repeats: int) -> dict:
    """The best time of each function, run in turns (so that a busy moment of the machine
    falls on all of them alike), each after a garbage collection."""
    times = {name: float("inf") for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            gc.collect()
            start = time.perf_counter()
            function()
            times[name] = min(times[name], time.perf_counter() - start)
    return times


def peer_input(table):
    """What the peers start from: per attribute, (prim names, attribute name, knots, extrapolations),
    computed outside the timing by the converter's own mapping (so both author the same splines)."""
    from targetcurves.converters.curvedata import curve_records, keys_of
    from targetcurves.converters.usd.names import component_names, name_parts
    from targetcurves.converters.usd.spline import extrapolations, knot_rows

    jobs = []
    for record in curve_records(table):
        parts = [name for name, _ in name_parts(keys_of(record))]
        suffixes = [None] if record.is_scalar else component_names(record.dimension)
        for d, suffix in enumerate(suffixes):
            name = parts[-1] if suffix is None else f"{parts[-1]}:{suffix}"
            jobs.append((parts[:-1], name, knot_rows(record, d, 1.0), extrapolations(record, d, 1.0)))
    return jobs


def _spline(Ts, knots, extrapolation):
    interp = {"step": Ts.InterpHeld, "linear": Ts.InterpLinear, "bezier": Ts.InterpCurve}
    spline = Ts.Spline("double")
    spline.SetCurveType(Ts.CurveTypeBezier)
    for time_, value, method, pre_w, pre_s, post_w, post_s in knots:
        spline.SetKnot(
            Ts.Knot(
                typeName="double",
                time=time_,
                value=value,
                nextInterp=interp[method],
                preTanWidth=pre_w,
                preTanSlope=pre_s,
                postTanWidth=post_w,
                postTanSlope=post_s,
            )
        )
    for (mode, slope), setter in zip(
        extrapolation, (spline.SetPreExtrapolation, spline.SetPostExtrapolation), strict=True
    ):
        extrap = Ts.Extrapolation(getattr(Ts, "Extrap" + mode))
        if mode == "Sloped":
            extrap.slope = slope
        setter(extrap)
    return spline


def reused_knot_splines():
    """The converter's own way of making splines (one Ts.Knot reused), in `_spline`'s form."""
    from targetcurves.converters.usd.spline import SplineMaker

    make = SplineMaker()
    return lambda Ts, knots, extrapolation: make(knots, *extrapolation)


def peer_sdf(jobs, out: Path, make_spline=_spline) -> None:
    from pxr import Sdf, Ts

    layer = Sdf.Layer.CreateAnonymous(".usdc")
    prims = {}
    with Sdf.ChangeBlock(), Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        root = Sdf.PrimSpec(layer, "Curves", Sdf.SpecifierDef, "Scope")
        for prim_names, name, knots, extrapolation in jobs:
            prim = root
            for depth in range(len(prim_names)):
                key = tuple(prim_names[: depth + 1])
                if key not in prims:
                    prims[key] = Sdf.PrimSpec(prim, prim_names[depth], Sdf.SpecifierDef, "Scope")
                prim = prims[key]
            attribute = Sdf.AttributeSpec(prim, name, Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying, True)
            attribute.SetSpline(make_spline(Ts, knots, extrapolation))
    layer.Export(str(out))


def peer_usd(jobs, out: Path) -> None:
    from pxr import Sdf, Ts, Usd

    stage = Usd.Stage.CreateInMemory()
    with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        for prim_names, name, knots, extrapolation in jobs:
            prim = stage.DefinePrim("/Curves/" + "/".join(prim_names), "Scope")
            prim.CreateAttribute(name, Sdf.ValueTypeNames.Double).SetSpline(_spline(Ts, knots, extrapolation))
    stage.GetRootLayer().Export(str(out))


def peer_script(source: Path, out: Path) -> None:
    """What a user would write without the converter: load the file, walk its curve tables and
    author each component's spline by docs/usd.md#the-spline-mapping (no checks, no customData, no document)."""

    from targetcurves.curves.reader import find_curve_tables
    from targetcurves.data.loader import Loader

    table = Loader().load(source).raise_errors()
    jobs = []
    for path, curve in find_curve_tables(table):
        xs = curve["input"].array()
        outputs = curve["output"].array()
        rows = [[y] for y in outputs] if type(outputs[0]) in (int, float) else [r.array() for r in outputs]
        methods = curve["interpolation"].array()
        tin = [r.array() for r in curve["in_tangent"].array()]
        tout = [r.array() for r in curve["out_tangent"].array()]
        pre, post = curve["pre_behaviour"], curve["post_behaviour"]
        *prims, name = path.split(".")
        for d in range(len(rows[0])):
            knots = []
            for i, x in enumerate(xs):
                y = rows[i][d]
                post_w = tout[i][2 * d] - x
                pre_w = x - tin[i][2 * d]
                knots.append(
                    (
                        x,
                        y,
                        methods[i],
                        pre_w,
                        (y - tin[i][2 * d + 1]) / pre_w,
                        post_w,
                        (tout[i][2 * d + 1] - y) / post_w,
                    )
                )
            extrapolation = []
            for side, behaviour in (("pre", pre), ("post", post)):
                a, b = (0, 1) if side == "pre" else (-2, -1)
                mode = {
                    "constant": "Held",
                    "gradient": "Sloped",
                    "cycle": "LoopReset",
                    "cycle_relative": "LoopRepeat",
                    "oscillate": "LoopOscillate",
                }[behaviour]
                extrapolation.append((mode, (rows[b][d] - rows[a][d]) / (xs[b] - xs[a])))
            jobs.append((prims, name if len(rows[0]) == 1 else f"{name}:{'xyz'[d]}", knots, extrapolation))
    peer_sdf(jobs, out)


TARGET = 1.5  # issue 5: the converter's overhead <= 1.5x the minimal loop

WHOLE_PEER = "peer: script (load + walk tables + Sdf loop)"
WHOLE = "targetcurves convert FILE -o OUT.usdc"
LOAD = "(load alone: parse + data model)"
WRITE_PEER = "peer: pxr Sdf loop over prepared knots"
WRITE = "targetcurves: write (data model -> usdc)"
WRITE_BARE = "targetcurves: write, --no-document"
USD_PEER = "peer: pxr Usd loop over prepared knots"
REUSE_PEER = "peer: Sdf loop, one reused Ts.Knot"


def sampled_stage(path: Path, count: int = 1000, frames: int = 241) -> None:
    """A layer as a DCC exports animation: `count` double attributes with a sample per frame."""
    import math

    from pxr import Sdf

    layer = Sdf.Layer.CreateNew(str(path))
    layer.timeCodesPerSecond = 24
    with Sdf.ChangeBlock():
        root = Sdf.PrimSpec(layer, "World", Sdf.SpecifierDef, "Xform")
        prim = root
        for c in range(count):
            if c % 10 == 0:
                prim = Sdf.PrimSpec(root, f"part_{c // 10}", Sdf.SpecifierDef, "Xform")
            attribute = Sdf.AttributeSpec(
                prim, f"curve_{c % 10}", Sdf.ValueTypeNames.Double, Sdf.VariabilityVarying, True
            )
            for frame in range(frames):
                layer.SetTimeSample(attribute.path, float(frame), math.sin(frame * 0.01 * (c + 1)))
    layer.Save()


def peer_read_samples(path: Path) -> int:
    from pxr import Usd

    stage = Usd.Stage.Open(str(path))
    total = 0
    for prim in stage.Traverse():
        for attribute in prim.GetAttributes():
            values = [attribute.Get(t) for t in attribute.GetTimeSamples()]
            total += len(values)
    return total


SPLINES_10S = "write --animation splines (1,000 curves, 10 s)"
SAMPLES_10S = "write --animation samples, 24 fps"
IMPORT_PEER = "peer: pxr loop reading 1,000 x 241 samples"
IMPORT = "targetcurves: read them into curves"


def bench_samples(repeats: int) -> None:
    from pxr import Tf

    from targetcurves.converter import Options, get_converter
    from targetcurves.curves.reader import find_curve_tables
    from targetcurves.data.loader import Loader

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        source = folder / "ten.graphics"
        source.write_text(make_file(span=10.0))
        table = Loader().load(source).raise_errors()
        usdc = get_converter("usdc")
        sampled = folder / "sampled.usdc"
        sampled_stage(sampled)

        def write(name: str, **values):
            return lambda: usdc.write(table, folder / name, Options(values, source_name=str(source)))

        def read():
            found = usdc.read(sampled, Options({}, source_name=str(sampled)))
            assert len(find_curve_tables(found)) == 1000

        with Tf.DiagnosticTrap() as trap:
            results = best_of(
                {
                    SPLINES_10S: write("splines.usdc", fps=24.0),
                    SAMPLES_10S: write("samples.usdc", fps=24.0, animation="samples"),
                    IMPORT_PEER: lambda: peer_read_samples(sampled),
                    IMPORT: read,
                },
                repeats,
            )
            trap.Clear()
        sizes = {
            SPLINES_10S: (folder / "splines.usdc").stat().st_size,
            SAMPLES_10S: (folder / "samples.usdc").stat().st_size,
        }
        sizes_bare = {}
        for name, mode in ((SPLINES_10S, "splines"), (SAMPLES_10S, "samples")):
            bare = folder / f"bare-{mode}.usdc"
            usdc.write(
                table, bare, Options({"fps": 24.0, "animation": mode, "no_document": True}, source_name=str(source))
            )
            sizes_bare[name] = bare.stat().st_size
    print(f"time samples (issue 10); best of {repeats}, taken in turns")
    base = results[SPLINES_10S]
    print("  writing 1,000 curves (1,500 components) over 10 s, ratios against splines:")
    for name in (SPLINES_10S, SAMPLES_10S):
        seconds = results[name]
        print(
            f"    {name:48s} {seconds * 1000:8.1f} ms   {seconds / base:5.2f}x   {sizes[name] / 1e6:6.2f} MB ({sizes_bare[name] / 1e6:.2f} MB --no-document)"
        )
    base = results[IMPORT_PEER]
    print("  importing 1,000 time-sampled attributes (241 samples each), ratio against reading alone:")
    for name in (IMPORT_PEER, IMPORT):
        seconds = results[name]
        print(f"    {name:48s} {seconds * 1000:8.1f} ms   {seconds / base:5.2f}x")


def main() -> None:
    from deps import require

    require("bench/convert.py", "pxr")
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="best of 2")
    parser.add_argument("--repeats", type=int, default=None, help="best of N (default 7)")
    parser.add_argument("--samples", action="store_true", help="only the time-samples part")
    args = parser.parse_args()
    repeats = args.repeats or (2 if args.quick else 7)
    try:
        import pxr  # noqa: F401
    except ImportError:
        print("bench/convert.py needs usd-core: pip install 'targetcurves[usd]'")
        return
    if args.samples:
        bench_samples(repeats)
        return

    from pxr import Tf

    from targetcurves.cli import main as cli
    from targetcurves.converter import Options, get_converter
    from targetcurves.data.loader import Loader

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        source = folder / "curves.graphics"
        source.write_text(make_file())
        table = Loader().load(source).raise_errors()
        jobs = peer_input(table)
        usdc = get_converter("usdc")

        def whole():
            assert cli(["convert", str(source), "-o", str(folder / "whole.usdc"), "--force"]) == 0

        def write(**values):
            return lambda: usdc.write(table, folder / "write.usdc", Options(values, source_name=str(source)))

        with Tf.DiagnosticTrap() as trap:  # the crate-upgrade notices of the peers
            results = best_of(
                {
                    WHOLE_PEER: lambda: peer_script(source, folder / "script.usdc"),
                    WHOLE: whole,
                    LOAD: lambda: Loader().load(source),
                    WRITE_PEER: lambda: peer_sdf(jobs, folder / "sdf.usdc"),
                    WRITE: write(),
                    WRITE_BARE: write(no_document=True),
                    USD_PEER: lambda: peer_usd(jobs, folder / "usd.usdc"),
                    REUSE_PEER: lambda: peer_sdf(jobs, folder / "reuse.usdc", reused_knot_splines()),
                },
                repeats,
            )
            trap.Clear()
    print(f"{len(jobs)} spline attributes from 1,000 curves; best of {repeats}, taken in turns")
    groups = (
        ("whole conversion, file -> usdc (the issue's comparison)", WHOLE_PEER, (WHOLE, LOAD)),
        ("write stage, data model -> usdc", WRITE_PEER, (WRITE, WRITE_BARE, USD_PEER, REUSE_PEER)),
    )
    for title, base_name, names in groups:
        base = results[base_name]
        print(f"{title}, ratios against the first line:")
        for name in (base_name, *names):
            seconds = results[name]
            print(f"  {name:46s} {seconds * 1000:8.1f} ms   {seconds / base:5.2f}x")
    print(f"target (issue 5): the converter <= {TARGET}x the minimal pxr loop")
    for what, name, base_name in (
        ("file -> usdc, against load + loop", WHOLE, WHOLE_PEER),
        ("write stage, against the bare loop", WRITE, WRITE_PEER),
        ("write stage --no-document, against the bare loop", WRITE_BARE, WRITE_PEER),
    ):
        ratio = results[name] / results[base_name]
        print(f"  {what:50s} {ratio:5.2f}x   {'met' if ratio <= TARGET else 'not met'}")
    bench_samples(repeats)


if __name__ == "__main__":
    main()
