"""Seconds to time codes (frames) and back, exactly where the numbers as written allow
(docs/usd.md#time): the one time conversion of the USD converter and the Blender add-on. A
curve's input is in seconds; a time code, and a Blender frame, is input × fps.
"""

from __future__ import annotations

import math
from decimal import Decimal, InvalidOperation

# ---- time ----------------------------------------------------------------------------------


def _shorter(a: float, b: float) -> float:
    return a if len(repr(a)) <= len(repr(b)) else b


def time_code(x: float, fps: float) -> float:
    """The time code of input `x` seconds: x * fps, or, where the product of the numbers as
    written is shorter, that (0.1 s at 24 fps is 2.4, not 2.4000000000000004). Both are within
    an ulp of the true product; the short one keeps loop periods exact in Ts, which fails a
    verification evaluating a loop boundary of an inexact period (Ts 26.11)."""
    product = x * fps
    if len(repr(product)) < 16:
        return product  # already short: nothing shorter is within an ulp
    try:
        decimal = float(Decimal(repr(float(x))) * Decimal(repr(float(fps))))
    except (InvalidOperation, ValueError):
        return product
    return _shorter(product, decimal) if math.isfinite(decimal) else product


def seconds(code: float, fps: float) -> float:
    """The input of a time code, the inverse of time_code: 2.4 at 24 fps is 0.1 again."""
    quotient = code / fps
    if code.is_integer() and fps.is_integer() or len(repr(quotient)) < 16:
        return quotient  # a whole frame: the float quotient is the correctly rounded one
    try:
        decimal = float(Decimal(repr(float(code))) / Decimal(repr(float(fps))))
    except (InvalidOperation, ValueError, ZeroDivisionError):
        return quotient
    return _shorter(quotient, decimal) if math.isfinite(decimal) else quotient


__all__ = ["seconds", "time_code"]
