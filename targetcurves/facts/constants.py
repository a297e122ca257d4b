"""The vocabulary of a curve and the limits of OpenUSD Ts: written once, used everywhere.

The names a curve may use (docs/curves.md#curves-in-files), and the anti-regression constants of
OpenUSD's Ts library (pxr/base/ts/regressionPreventer.cpp) that evaluation and lint rule TC114
share (docs/curves.md#handles-that-run-backwards-the-regression-rule). Imports nothing.
"""

from __future__ import annotations

#: The interpolation methods (docs/curves.md#interpolation).
INTERPOLATIONS = ("step", "linear", "bezier")
#: The out-of-range behaviours (docs/curves.md#outside-the-range-behaviours).
BEHAVIOURS = ("constant", "gradient", "cycle", "oscillate", "cycle_relative")
#: The keys a curve uses, canonical spellings first; `*_behavior` is accepted with a warning.
CURVE_KEYS = ("input", "output", "in_tangent", "out_tangent", "interpolation", "pre_behaviour", "post_behaviour")
#: The other spelling of each behaviour key -> its canonical spelling.
ALTERNATE_SPELLINGS = {"pre_behavior": "pre_behaviour", "post_behavior": "post_behaviour"}
KNOWN_KEYS = frozenset(CURVE_KEYS) | frozenset(ALTERNATE_SPELLINGS)
#: The interpolation and behaviours a curve has when it does not say.
DEFAULT_INTERPOLATION = "linear"
DEFAULT_BEHAVIOUR = "constant"

# Ts's anti-regression constants (pxr/base/ts/regressionPreventer.cpp).
#: kWritePadding: handles Keep Ratio corrects end this much inside the limit.
TS_WRITE_PADDING = 1e-5
#: kReadPadding: the margin Ts's regression test insists on.
TS_READ_PADDING = 1e-6
#: kContainedMax: handles within their segment (normalised width <= 1) never regress.
TS_CONTAINED_MAX = 1.0

__all__ = [
    "ALTERNATE_SPELLINGS",
    "BEHAVIOURS",
    "CURVE_KEYS",
    "DEFAULT_BEHAVIOUR",
    "DEFAULT_INTERPOLATION",
    "INTERPOLATIONS",
    "KNOWN_KEYS",
    "TS_CONTAINED_MAX",
    "TS_READ_PADDING",
    "TS_WRITE_PADDING",
]
