"""Fitting a sparse curve to time samples within a tolerance (`--fit-tolerance`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


def fit_held(rows: list[list[float]], tolerance: float) -> list[int]:
    """The samples to keep so that the held (step) curve through them stays within `tolerance`
    of every sample: each one that moved further than that from the last kept, and the last."""
    kept = [0]
    for i in range(1, len(rows)):
        held = rows[kept[-1]]
        if i == len(rows) - 1 or max(abs(a - b) for a, b in zip(rows[i], held, strict=True)) > tolerance:
            kept.append(i)
    return kept


@dataclass
class BezierFit:
    """A sparse Bezier curve through some of the samples: the kept sample indices and, per
    segment, its two inner control values per component (handles at a third and two thirds of
    the segment's width, so that the segment is a cubic in time, evaluated exactly)."""

    kept: list[int]
    controls: list[tuple[list[float], list[float]]]

    def tangents(self, xs: list[float], rows: list[list[float]]) -> tuple[list[list[float]], list[list[float]]]:
        """in_tangent and out_tangent rows (absolute handles) at the kept samples."""
        knots = [xs[i] for i in self.kept]
        values = [rows[i] for i in self.kept]
        tin = [[c for y in row for c in (x, y)] for x, row in zip(knots, values, strict=True)]
        tout = [list(row) for row in tin]
        for s, (first, second) in enumerate(self.controls):
            x0, x1 = knots[s], knots[s + 1]
            third = (x1 - x0) / 3
            tout[s] = [c for y in first for c in (x0 + third, y)]
            tin[s + 1] = [c for y in second for c in (x1 - third, y)]
        return tin, tout


def _cubic_fit(xs: Any, ys: Any, i: int, j: int) -> tuple[float, list[float], list[float]]:
    """The least-squares cubic Bezier segment from sample i to j (ends on them, handles at the
    thirds): (worst error at the samples, first controls, second controls) per component."""
    import numpy as np

    t = (xs[i : j + 1] - xs[i]) / (xs[j] - xs[i])
    y0, y1 = ys[i], ys[j]
    b0, b1, b2, b3 = (1 - t) ** 3, 3 * (1 - t) ** 2 * t, 3 * (1 - t) * t**2, t**3
    # relative to the straight line (controls at its thirds): a segment with one inner sample
    # bends no more than it must
    line1, line2 = y0 + (y1 - y0) / 3, y0 + 2 * (y1 - y0) / 3
    base = np.outer(b0, y0) + np.outer(b1, line1) + np.outer(b2, line2) + np.outer(b3, y1)
    if j - i > 1:
        design = np.stack([b1[1:-1], b2[1:-1]], axis=1)
        offsets, *_ = np.linalg.lstsq(design, ys[i + 1 : j] - base[1:-1], rcond=None)
    else:
        offsets = np.zeros((2, ys.shape[1]))
    curve = base + np.outer(b1, offsets[0]) + np.outer(b2, offsets[1])
    worst = float(np.max(np.abs(curve - ys[i : j + 1])))
    return worst, (line1 + offsets[0]).tolist(), (line2 + offsets[1]).tolist()


def fit_bezier(xs: list[float], rows: list[list[float]], tolerance: float) -> BezierFit:
    """A sparse Bezier curve within `tolerance` of every sample (the Omniverse "time samples
    to curve" idea): from each kept sample, the longest segment whose least-squares cubic stays
    within the tolerance (found by doubling, then bisection; every segment taken is checked)."""
    import numpy as np

    x, y = np.asarray(xs, dtype=float), np.asarray(rows, dtype=float)
    n = len(xs)
    kept, controls = [0], []
    i = 0
    while i < n - 1:
        good = (i + 1, *_cubic_fit(x, y, i, i + 1)[1:])  # two samples: always exact
        step = 2
        bad = None
        while i + step < n:
            worst, first, second = _cubic_fit(x, y, i, i + step)
            if worst > tolerance:
                bad = i + step
                break
            good = (i + step, first, second)
            step *= 2
        if bad is None and good[0] < n - 1:
            worst, first, second = _cubic_fit(x, y, i, n - 1)
            if worst <= tolerance:
                good = (n - 1, first, second)
            else:
                bad = n - 1
        lo, hi = good[0], bad
        while hi is not None and hi - lo > 1:
            mid = (lo + hi) // 2
            worst, first, second = _cubic_fit(x, y, i, mid)
            if worst <= tolerance:
                good, lo = (mid, first, second), mid
            else:
                hi = mid
        i = good[0]
        kept.append(i)
        controls.append((good[1], good[2]))
    return BezierFit(kept, controls)
