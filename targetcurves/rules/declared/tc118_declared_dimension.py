"""TC118 `declared-dimension`: outputs of another dimension than the curve's declaration says."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, ClassVar

from ...core.diagnostics import Diagnostic
from ...facts.declared import CurveDeclaration
from ..base import CurveRule
from .where import declared_at

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class DeclaredDimension(CurveRule):
    """A curve's outputs have another dimension than its declaration says.

    The project declares what its curves mean once, in its configuration (docs/schema.md):
    `dimension = 1` says each output of the matching curves is one number (a rotation, an
    intensity), `dimension = 3` a table of three (an offset, a colour). A curve whose outputs
    have another size drives the wrong thing: a converter writing it to `xformOp:rotateZ` or
    `inputs:color` cannot. The finding is at the curve's `output` and names the declaration
    (its file and line); the curve's dimension is the one most of its outputs have (TC105
    reports outputs that differ among themselves). The examples run under this configuration:

    ```toml
    [tool.targetcurves.curves."lights.*.intensity"]
    dimension = 1
    output-range = [0, 10]
    ```

    **Failing example**

    ```lua
    lights = {
      beacon = {
        intensity = {
          input = { 0, 1 }
          output = { { 0, 0, 0 }, { 1, 1, 1 } }
        }
      }
    }
    ```

    **Passing example**

    ```lua
    lights = {
      beacon = {
        intensity = {
          input = { 0, 1 }
          output = { 0, 1 }
        }
      }
    }
    ```
    """

    code = "TC118"
    name = "declared-dimension"
    #: the declaration the examples run under (the TOML above; tests/test_declared_rules.py
    #: reads that TOML and checks they agree)
    example_declaration: ClassVar[CurveDeclaration] = CurveDeclaration(
        "lights.*.intensity",
        dimension=1,
        output_range=((0.0, 10.0),),
        file="pyproject.toml",
        line=1,
        keys=frozenset({"dimension", "output-range"}),
    )

    messages = {
        "other-dimension": "the outputs of `{path}` are {shape}, but its declaration says `dimension = {declared}`",
    }

    def plainly_fine(self, plain: PlainCurve) -> bool:
        # The readers (whose fast path asks this) never give a declaration: without one the
        # check finds nothing, and what a curve means never makes it unusable there.
        return True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        declaration = facts.declaration
        if declaration is None or declaration.dimension is None:
            return
        found = facts.dimension
        if found is None or found == declaration.dimension:
            return
        shape = "numbers" if found == 1 else f"tables of {found} numbers"
        message = self.message("other-dimension", path=facts.path, shape=shape, declared=declaration.dimension)
        span = facts.value_span("output") or facts.curve_span
        yield self.finding(message, span, notes=(*facts.notes, declared_at(declaration, "dimension")))
