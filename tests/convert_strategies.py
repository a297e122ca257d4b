"""Hypothesis strategies for the converter tests: curve tables and whole documents."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from targetcurves.data.model import Table
from targetcurves.facts.constants import BEHAVIOURS

METHODS = ("step", "linear", "bezier")

values = st.floats(-100, 100, allow_nan=False, allow_infinity=False)


@st.composite
def curve_tables(draw, *, max_points: int = 6, tame: bool = False, allow_ints: bool = True) -> Table:
    """A valid curve table. `tame`: handles well inside their segments (no regressive or
    near-vertical Bezier, where Ts's own solver loses digits: see tests/test_curve_vs_ts.py)."""
    n = draw(st.integers(1, max_points))
    steps = draw(st.lists(st.floats(0.05, 10), min_size=n - 1, max_size=n - 1))
    x0 = draw(st.floats(-20, 20))
    xs = [x0]
    for step in steps:
        xs.append(xs[-1] + step)
    if len(set(xs)) != n or any(b <= a for a, b in zip(xs, xs[1:], strict=False)):
        xs = [x0 + i for i in range(n)]
    dim = draw(st.sampled_from([None, None, 1, 2, 3]))  # None: a scalar curve
    width = dim or 1
    ys = [draw(st.lists(values, min_size=width, max_size=width)) for _ in range(n)]
    if allow_ints and draw(st.booleans()):
        ys = [[int(v) if i % 2 else v for v in row] for i, row in enumerate(ys)]
    per_point = draw(st.booleans())
    methods = (
        draw(st.lists(st.sampled_from(METHODS), min_size=n, max_size=n))
        if per_point
        else [draw(st.sampled_from(METHODS))] * n
    )
    table = Table()
    table.set("input", Table(list(xs)))
    table.set("output", Table([row[0] for row in ys] if dim is None else [Table(row) for row in ys]))
    bezier = "bezier" in methods[:-1]
    if bezier or draw(st.booleans()):
        tin, tout = [], []
        for i in range(n):
            left = xs[i] - xs[i - 1] if i > 0 else 1.0
            right = xs[i + 1] - xs[i] if i < n - 1 else 1.0
            row_in, row_out = [], []
            for d in range(width):
                low, high = (0.05, 0.45) if tame else (0.0, 1.2)
                a = draw(st.floats(low, high))
                b = draw(st.floats(low, high))
                s_in = draw(st.floats(-20, 20))
                s_out = draw(st.floats(-20, 20))
                y = ys[i][d]
                # a zero-width handle sits on its point (a vertical one has no Ts form)
                row_in += [xs[i] - a * left, y - s_in * a * left]
                row_out += [xs[i] + b * right, y + s_out * b * right]
            tin.append(Table(row_in))
            tout.append(Table(row_out))
        table.set("in_tangent", Table(tin))
        table.set("out_tangent", Table(tout))
    if per_point:
        table.set("interpolation", Table(methods))
    elif draw(st.booleans()) or methods[0] != "linear":
        table.set("interpolation", methods[0])
    for side in ("pre", "post"):
        if draw(st.booleans()):
            key = f"{side}_behaviour" if draw(st.integers(0, 4)) else f"{side}_behavior"
            table.set(key, draw(st.sampled_from(BEHAVIOURS)))
    return table


names = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,8}", fullmatch=True).filter(
    lambda s: s not in ("nil", "true", "false", "input", "output")
)
odd_keys = st.text(min_size=1, max_size=6)
keys = st.one_of(names, names, odd_keys, st.integers(-5, 40))
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**53), 2**53),
    st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=10),
)


def _plain_tables(children):
    return st.one_of(
        st.lists(children, max_size=4).map(lambda items: Table(list(items))),
        st.dictionaries(keys, children, max_size=4).map(_table_of),
    )


def _table_of(items: dict) -> Table:
    table = Table()
    for key, value in items.items():
        if value is None:
            continue  # `key = nil` is no entry
        table.set(key, value)
    return table


plain_values = st.recursive(scalars, _plain_tables, max_leaves=12)


@st.composite
def documents(draw, *, tame: bool = False, with_data: bool = True, max_curves: int = 3) -> Table:
    """A document: some plain data and curves at various depths (also in arrays)."""
    document = Table()
    if with_data:
        for key, value in draw(
            st.dictionaries(names, plain_values.filter(lambda v: v is not None), max_size=3)
        ).items():
            document.set(key, value)
    for _ in range(draw(st.integers(1, max_curves))):
        curve = draw(curve_tables(tame=tame))
        where = draw(st.sampled_from(["top", "nested", "array"]))
        key = draw(names)
        if key in ("input", "output"):
            key = "c_" + key
        if where == "top":
            document.set(key, curve)
        elif where == "nested":
            holder = Table()
            inner = draw(st.one_of(names, odd_keys))
            holder.set("k" + inner if inner in ("input", "output") else inner, curve)
            document.set(key, holder)
        else:
            holder = Table()
            holder.set(1, Table({"name": "part"}))
            holder.set(2, Table({"motion": curve}))
            document.set(key, holder)
    return document


def sample_points(curve, rng: np.random.Generator, count: int = 64) -> np.ndarray:
    """Inputs inside the range and up to three periods outside it on each side."""
    x0, x1 = curve.domain
    span = max(x1 - x0, 1.0)
    return np.concatenate(
        [
            rng.uniform(x0, x1, count),
            rng.uniform(x0 - 3 * span, x0, count // 2),
            rng.uniform(x1, x1 + 3 * span, count // 2),
        ]
    )
