"""Converting a file of 1,000 curves to .usdc, against a minimal pxr loop authoring the same
splines, measured in one run.

    python bench/convert.py           # 1,000 curves, best of 7
    python bench/convert.py --quick   # best of 2

The file holds 1,000 curves of 8 points (a quarter of them 3-dimensional, so 1,500 spline
attributes), mixed step / linear / bezier, with handles and all five behaviours. Measured:

- targetcurves, whole: `targetcurves convert FILE -o OUT.usdc` as a function call (parse the
  file, read its curves with the curve rules, author, keep the document, write).
- targetcurves, writing: the usdc converter from the loaded data model (curves read with the
  rules, author, keep the document, write), and the same without the document.
- the peer: a minimal loop over the same knots, already in Python lists, authoring the same
  prims and spline attributes through pxr (Sdf specs in a change block, the fastest way pxr
  offers; no customData) and writing the layer. A second peer does the same through the Usd
  API (`DefinePrim`, `CreateAttribute`, `SetSpline`), as a script commonly would.

Times are the best of several runs in this process, taken in turns; ratios are against the Sdf
peer, and the whole conversion against the script peer. Speed is never asserted by a test.
"""

from __future__ import annotations

import argparse
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

BEHAVIOURS = ("constant", "gradient", "cycle", "oscillate", "cycle_relative")
METHODS = ("step", "linear", "bezier")


def make_file(count: int = 1000, points: int = 8, seed: int = 7) -> str:
    rng = random.Random(seed)
    lines = []
    for c in range(count):
        dim = 3 if c % 4 == 0 else 1
        xs = [0.0]
        for _ in range(points - 1):
            xs.append(round(xs[-1] + rng.uniform(0.2, 2.0), 6))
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
        lines.append(f'\t\tpre_behaviour = "{rng.choice(BEHAVIOURS)}"\n\t\tpost_behaviour = "{rng.choice(BEHAVIOURS)}"\n')
        lines.append("\t}\n")
        if c % 10 == 9:
            lines.append("}\n")
    return "".join(lines)


def best_of(functions: dict, repeats: int) -> dict:
    """The best time of each function, run in turns (so that a busy moment of the machine
    falls on all of them alike)."""
    times = {name: float("inf") for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            times[name] = min(times[name], time.perf_counter() - start)
    return times


def peer_input(table):
    """What the peers start from: per attribute, (prim names, attribute name, knots, extrapolations),
    computed outside the timing by the converter's own mapping (so both author the same splines)."""
    from targetcurves.converters.curvedata import curve_records, keys_of
    from targetcurves.converters.usd import component_names, extrapolations, knot_rows, name_parts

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
                typeName="double", time=time_, value=value, nextInterp=interp[method],
                preTanWidth=pre_w, preTanSlope=pre_s, postTanWidth=post_w, postTanSlope=post_s,
            )
        )
    for (mode, slope), setter in zip(extrapolation, (spline.SetPreExtrapolation, spline.SetPostExtrapolation)):
        extrap = Ts.Extrapolation(getattr(Ts, "Extrap" + mode))
        if mode == "Sloped":
            extrap.slope = slope
        setter(extrap)
    return spline


def peer_sdf(jobs, out: Path) -> None:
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
            attribute.SetSpline(_spline(Ts, knots, extrapolation))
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
    author each component's spline by SPEC section 4 (no checks, no customData, no document)."""
    from pxr import Sdf, Ts

    from targetcurves.curves import find_curve_tables
    from targetcurves.loader import Loader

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
                knots.append((x, y, methods[i], pre_w, (y - tin[i][2 * d + 1]) / pre_w, post_w, (tout[i][2 * d + 1] - y) / post_w))
            extrapolation = []
            for side, behaviour in (("pre", pre), ("post", post)):
                a, b = (0, 1) if side == "pre" else (-2, -1)
                mode = {"constant": "Held", "gradient": "Sloped", "cycle": "LoopReset", "cycle_relative": "LoopRepeat", "oscillate": "LoopOscillate"}[behaviour]
                extrapolation.append((mode, (rows[b][d] - rows[a][d]) / (xs[b] - xs[a])))
            jobs.append((prims, name if len(rows[0]) == 1 else f"{name}:{'xyz'[d]}", knots, extrapolation))
    peer_sdf(jobs, out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    repeats = 2 if args.quick else 7

    from pxr import Tf

    from targetcurves.cli import main as cli
    from targetcurves.converter import Options, get_converter
    from targetcurves.loader import Loader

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
                    "peer: pxr Sdf loop over prepared knots": lambda: peer_sdf(jobs, folder / "sdf.usdc"),
                    "peer: pxr Usd loop over prepared knots": lambda: peer_usd(jobs, folder / "usd.usdc"),
                    "targetcurves: write (data model -> usdc)": write(),
                    "targetcurves: write, --no-document": write(no_document=True),
                    "peer: script (load + walk tables + Sdf loop)": lambda: peer_script(source, folder / "script.usdc"),
                    "targetcurves: convert FILE -o OUT.usdc": whole,
                },
                repeats,
            )
            trap.Clear()
    print(f"{len(jobs)} spline attributes from 1,000 curves; best of {repeats}")
    groups = (
        ("peer: pxr Sdf loop over prepared knots", list(results)[:4]),
        ("peer: script (load + walk tables + Sdf loop)", list(results)[4:]),
    )
    for base_name, names in groups:
        base = results[base_name]
        print(f"ratios against {base_name}:")
        for name in names:
            seconds = results[name]
            print(f"  {name:46s} {seconds * 1000:8.1f} ms   {seconds / base:5.2f}x")


if __name__ == "__main__":
    main()
