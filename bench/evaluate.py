"""Benchmark: targetcurves.curves.curve.Curve evaluation against OpenUSD Ts, scipy and a numpy floor.

    python bench/evaluate.py [--points 100] [--queries 1000000] [--ts-queries 20000] [--repeat 7]

Everything is measured in the same run, on the same machine, and reported per evaluation:

* general Bezier (free handle lengths) vs a Python loop over ``Ts.Spline.Eval`` (the loop is
  timed on fewer queries and scaled per evaluation);
* the same points with handles at 1/3 and 2/3 (hermite-equivalent) vs
  ``scipy.interpolate.CubicHermiteSpline``;
* the memory-bound floor: one ``np.searchsorted`` plus one cubic polynomial over the queries;
* random and sorted queries;
* a 3-D curve vs the scalar one (input handles shared by the dimensions, and independent).

Targets (docs/curves.md): general Bezier >= 6x the Ts loop's throughput; hermite-equivalent
within 1.5x of scipy's time; 3-D <= 2.5x scalar. scipy and usd-core are imported here only.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from targetcurves.curves.curve import Curve


def best(fn, repeat: int) -> float:
    fn()  # warm up (and build lazily prepared tables)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def make_points(n: int, rng: np.random.Generator):
    xs = np.cumsum(rng.uniform(0.5, 1.5, n))
    ys = rng.normal(size=n)
    slopes_out = rng.normal(size=n)
    slopes_in = rng.normal(size=n)
    return xs, ys, slopes_out, slopes_in


def handles(xs, ys, s_out, s_in, f_out, f_in):
    """Absolute handles at fractions f of the neighbouring gaps, with the given slopes."""
    right = np.append(np.diff(xs), 1.0)
    left = np.insert(np.diff(xs), 0, 1.0)
    ox = xs + f_out * right
    ix = xs - f_in * left
    tout = np.stack([ox, ys + s_out * (ox - xs)], axis=1)
    tin = np.stack([ix, ys + s_in * (ix - xs)], axis=1)
    return tin, tout


def ts_spline(curve: Curve):
    from pxr import Ts

    spline = Ts.Spline()
    spline.SetCurveType(Ts.CurveTypeBezier)
    xs, ys = curve.input, curve.output
    with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
        for i in range(xs.size):
            k = Ts.Knot()
            k.SetTime(float(xs[i]))
            k.SetValue(float(ys[i]))
            k.SetNextInterpolation(Ts.InterpCurve)
            w = curve.out_tangent[i, 0] - xs[i]
            if w > 0:
                k.SetPostTanWidth(float(w))
                k.SetPostTanSlope(float((curve.out_tangent[i, 1] - ys[i]) / w))
            w = xs[i] - curve.in_tangent[i, 0]
            if w > 0:
                k.SetPreTanWidth(float(w))
                k.SetPreTanSlope(float((ys[i] - curve.in_tangent[i, 1]) / w))
            spline.SetKnot(k)
    return spline


def main(argv=None) -> int:
    from deps import missing_peers

    missing_peers("bench/evaluate.py", "pxr", "scipy")  # their columns are then nan
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=100)
    ap.add_argument("--queries", type=int, default=1_000_000)
    ap.add_argument("--ts-queries", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--memory-points", type=int, default=100_000, help="points of the memory measurement")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(2024)
    n, m, R = args.points, args.queries, args.repeat
    xs, ys, s_out, s_in = make_points(n, rng)
    tin, tout = handles(xs, ys, s_out, s_in, rng.uniform(0.05, 0.9, n), rng.uniform(0.05, 0.9, n))
    general = Curve(xs, ys, tin, tout, "bezier")
    tin3, tout3 = handles(xs, ys, s_out, s_out, np.full(n, 1.0 / 3.0), np.full(n, 1.0 / 3.0))
    hermite = Curve(xs, ys, tin3, tout3, "bezier")
    q = rng.uniform(xs[0], xs[-1], m)
    qs = np.sort(q)
    rows = []

    def per_eval(seconds, count=m):
        return seconds / count * 1e9

    # ---- general Bezier vs the Ts loop
    try:
        spline = ts_spline(general)
        ql = q[: args.ts_queries].tolist()
        ev = spline.Eval
        t_ts = per_eval(best(lambda: [ev(x) for x in ql], max(1, R // 2)), len(ql))
        err = float(np.max(np.abs(np.array([ev(x) for x in ql[:2000]]) - general(q[:2000]))))
    except ImportError:
        t_ts, err = float("nan"), float("nan")
    t_gen = per_eval(best(lambda: general(q), R))
    t_gen_sorted = per_eval(best(lambda: general(qs), R))
    rows.append(
        (
            "general Bezier, random",
            t_gen,
            "Ts.Spline.Eval loop",
            t_ts,
            t_ts / t_gen,
            ">= 6x throughput",
            t_ts / t_gen >= 6,
        )
    )
    rows.append(
        (
            "general Bezier, sorted",
            t_gen_sorted,
            "Ts.Spline.Eval loop",
            t_ts,
            t_ts / t_gen_sorted,
            ">= 6x throughput",
            t_ts / t_gen_sorted >= 6,
        )
    )

    # ---- hermite-equivalent vs scipy
    try:
        from scipy.interpolate import CubicHermiteSpline

        chs = CubicHermiteSpline(xs, ys, s_out)
        t_sp = per_eval(best(lambda: chs(q), R))
        t_sp_sorted = per_eval(best(lambda: chs(qs), R))
        err_sp = float(np.max(np.abs(chs(q[:100000]) - hermite(q[:100000]))))
    except ImportError:
        t_sp = t_sp_sorted = err_sp = float("nan")
    t_her = per_eval(best(lambda: hermite(q), R))
    t_her_sorted = per_eval(best(lambda: hermite(qs), R))
    rows.append(
        (
            "hermite-equivalent, random",
            t_her,
            "scipy CubicHermiteSpline",
            t_sp,
            t_sp / t_her,
            "time <= 1.5x scipy",
            t_her <= 1.5 * t_sp,
        )
    )
    rows.append(
        (
            "hermite-equivalent, sorted",
            t_her_sorted,
            "scipy CubicHermiteSpline",
            t_sp_sorted,
            t_sp_sorted / t_her_sorted,
            "time <= 1.5x scipy",
            t_her_sorted <= 1.5 * t_sp_sorted,
        )
    )

    # ---- the floor: one searchsorted + one cubic
    C = rng.normal(size=(4, n))

    def floor(x):
        i = np.searchsorted(xs, x, "right") - 1
        np.clip(i, 0, n - 2, out=i)
        u = x - xs.take(i)
        return ((C[3].take(i) * u + C[2].take(i)) * u + C[1].take(i)) * u + C[0].take(i)

    t_fl = per_eval(best(lambda: floor(q), R))
    t_fl_sorted = per_eval(best(lambda: floor(qs), R))
    rows.append(
        ("general Bezier, random", t_gen, "floor: searchsorted + cubic", t_fl, t_fl / t_gen, "(reference)", None)
    )
    rows.append(
        ("hermite-equivalent, random", t_her, "floor: searchsorted + cubic", t_fl, t_fl / t_her, "(reference)", None)
    )
    rows.append(
        (
            "hermite-equivalent, sorted",
            t_her_sorted,
            "floor: searchsorted + cubic",
            t_fl_sorted,
            t_fl_sorted / t_her_sorted,
            "(reference)",
            None,
        )
    )

    # ---- 3-D vs scalar
    Y3 = np.stack([ys, rng.normal(size=n), rng.normal(size=n)], axis=1)
    S3o = np.stack([s_out, rng.normal(size=n), rng.normal(size=n)], axis=1)
    S3i = np.stack([s_in, rng.normal(size=n), rng.normal(size=n)], axis=1)
    f_out, f_in = tout[:, 0] - xs, xs - tin[:, 0]

    def three_d(fo, fi):
        ti = np.empty((n, 6))
        to = np.empty((n, 6))
        for d in range(3):
            a, b = handles(xs, Y3[:, d], S3o[:, d], S3i[:, d], fo[d], fi[d])
            ti[:, 2 * d : 2 * d + 2], to[:, 2 * d : 2 * d + 2] = a, b
        return Curve(xs, Y3, ti, to, "bezier")

    right = np.append(np.diff(xs), 1.0)
    left = np.insert(np.diff(xs), 0, 1.0)
    shared = three_d([f_out / right] * 3, [f_in / left] * 3)
    indep = three_d([rng.uniform(0.05, 0.9, n) for _ in range(3)], [rng.uniform(0.05, 0.9, n) for _ in range(3)])
    t3s = per_eval(best(lambda: shared(q), R))
    t3i = per_eval(best(lambda: indep(q), R))
    rows.append(
        (
            "3-D Bezier, shared input handles",
            t3s,
            "scalar general Bezier",
            t_gen,
            t3s / t_gen,
            "<= 2.5x scalar",
            t3s <= 2.5 * t_gen,
        )
    )
    rows.append(
        (
            "3-D Bezier, independent handles",
            t3i,
            "scalar general Bezier",
            t_gen,
            t3i / t_gen,
            "<= 2.5x scalar",
            t3i <= 2.5 * t_gen,
        )
    )
    h3 = Curve(xs, Y3, *(np.tile(a, (1, 3)) for a in (tin3, tout3)), "bezier")
    t3h = per_eval(best(lambda: h3(q), R))
    rows.append(
        (
            "3-D hermite-equivalent",
            t3h,
            "scalar hermite-equivalent",
            t_her,
            t3h / t_her,
            "<= 2.5x scalar",
            t3h <= 2.5 * t_her,
        )
    )

    print(
        f"{n}-point curves, {m:,} queries (Ts loop: {args.ts_queries:,} queries, scaled), best of {R}; ns per evaluation"
    )
    print()
    head = f"| {'measured':34s} | {'ns':>6s} | {'against':28s} | {'ns':>6s} | {'ratio':>6s} | target | met |"
    print(head)
    print("|" + "|".join("-" * (len(c)) for c in head.split("|")[1:-1]) + "|")
    for what, ns, against, ns2, ratio, target, met in rows:
        flag = "" if met is None else ("yes" if met else "NO")
        print(f"| {what:34s} | {ns:6.1f} | {against:28s} | {ns2:6.1f} | {ratio:6.2f} | {target} | {flag} |")
    print()
    print("ratio: the other's time / ours (speed-up), except for the 3-D rows (ours 3-D / ours scalar).")
    print(
        f"max |ours - Ts| on 2,000 general-Bezier queries: {err:.2e}; max |ours - scipy| (hermite-equivalent): {err_sp:.2e}"
    )
    peak, kept = first_evaluation_memory(args.memory_points, rng)
    print(
        f"memory of the first evaluation of a {args.memory_points:,}-point general Bezier curve (tracemalloc): "
        f"peak {peak:.0f} B per point, kept {kept:.0f} B per point (docs/curves.md: peak <= 3,000)"
    )
    return 0


def first_evaluation_memory(n: int, rng: np.random.Generator) -> tuple[float, float]:
    """(peak, kept) bytes per point that the first evaluation of an n-point general Bezier curve
    allocates: the evaluation tables, built then (docs/curves.md#precision-and-speed)."""
    import tracemalloc

    xs, ys, s_out, s_in = make_points(n, rng)
    tin, tout = handles(xs, ys, s_out, s_in, rng.uniform(0.05, 0.9, n), rng.uniform(0.05, 0.9, n))
    curve = Curve.construct_fast(xs, ys, tin, tout, "bezier")
    tracemalloc.start()
    try:
        curve(xs[:1])
        kept, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak / n, kept / n


if __name__ == "__main__":
    raise SystemExit(main())
