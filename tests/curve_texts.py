"""Targetware texts of curves for the property tests (written out, so findings have real
positions)."""

from __future__ import annotations

import json

from hypothesis import strategies as st


def lua_text(value) -> str:
    """Targetware text of a Python value (so the findings have real positions)."""
    if value is None:
        return "nil"
    if value is True or value is False:
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "{ " + ", ".join(lua_text(v) for v in value) + " }"
    return (
        "{ "
        + ", ".join(f"[{json.dumps(k) if isinstance(k, str) else k}] = {lua_text(v)}" for k, v in value.items())
        + " }"
    )


#: handles from behind their point (-0.5) to past the next one (2)
NEAR_THEIR_SEGMENT = st.floats(-0.5, 2.0)


@st.composite
def bezier_curve_text(draw, reach: st.SearchStrategy[float] = NEAR_THEIR_SEGMENT) -> str:
    """A well-formed bezier curve of 1–3 dimensions (0.1 to 5 wide a segment, outputs within 3)
    with handles anywhere near their segment: `reach`, a handle's length in widths of its
    segment (negative: behind its point)."""
    n = draw(st.integers(2, 5))
    dimension = draw(st.integers(1, 3))
    steps = draw(st.lists(st.floats(0.1, 5), min_size=n - 1, max_size=n - 1))
    xs = [0.0]
    for step in steps:
        xs.append(xs[-1] + step)
    value = st.floats(-3, 3)
    ys = [[draw(value) for _ in range(dimension)] for _ in xs]
    in_rows, out_rows = [], []
    for i, x in enumerate(xs):
        width_before = x - xs[i - 1] if i else 1.0
        width_after = xs[i + 1] - x if i + 1 < n else 1.0
        in_rows.append([c for d in range(dimension) for c in (x - draw(reach) * width_before, draw(value))])
        out_rows.append([c for d in range(dimension) for c in (x + draw(reach) * width_after, draw(value))])
    output = [y[0] for y in ys] if dimension == 1 and draw(st.booleans()) else ys
    return (
        "c = "
        + lua_text(
            {"input": xs, "output": output, "interpolation": "bezier", "in_tangent": in_rows, "out_tangent": out_rows}
        )
        + "\n"
    )
