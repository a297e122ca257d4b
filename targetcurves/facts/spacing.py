"""Evenly spaced inputs between two floats, even where their distance is beyond the floats
(from -1e308 to 1e308): what `eval --range`, plots and the editor's pictures sample."""

from __future__ import annotations

import math


def evenly_spaced(low: float, high: float, count: int) -> list[float]:
    """`count` inputs from `low` to `high`, both included (one: `low`): low + (high - low) i /
    (count - 1), each computed so that it does not overflow (in halves where the distance
    itself does), so every input is a finite float."""
    if count <= 1:
        return [low]
    last = count - 1
    width = high - low
    if not math.isfinite(width):
        half_low, half_width = low / 2, high / 2 - low / 2
        inputs = [2 * (half_low + half_width * (i / last)) for i in range(count)]
    else:
        inputs = [low + width * i / last for i in range(count)]
        if not math.isfinite(width * last):  # width * i overflowed somewhere: divide first
            inputs = [low + width * (i / last) for i in range(count)]
    inputs[-1] = high
    return inputs
