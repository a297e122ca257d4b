"""The rules that check curves against what the project declares they mean (docs/schema.md):
the declaration comes with the curve's facts (`CurveFacts.declaration`, from the
configuration's `curves` tables); a curve without one is never reported.

One rule per module, named after its code and name (`tc118_declared_dimension.py`).
"""

from __future__ import annotations

from . import tc118_declared_dimension, tc119_output_range  # noqa: F401 - importing registers the rules
from .where import declared_at

__all__ = ["declared_at"]
