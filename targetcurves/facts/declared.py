"""What a curve is declared to mean (docs/schema.md): the plain data of one declaration, as
the project's configuration reads it (targetcurves/settings/curves.py: the tables, their
patterns, which apply to a curve) and as the rules that check curves against it see it
(`CurveFacts.declaration`). Pure data: nothing here reads a file or matches a pattern.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

INPUTS = ("time", "untimed")


@dataclass(frozen=True)
class UsdTarget:
    """What a curve drives in USD: `attribute` on the prim of the table that holds the curve,
    the prim of `prim_type` (None: what the attribute needs, an Xform for `xformOp:*`), the
    outputs times `scale`."""

    attribute: str
    prim_type: str | None = None
    scale: float = 1.0


@dataclass(frozen=True)
class CurveDeclaration:
    """One declaration: a table as written, or (from `CurveDeclarations.for_path`) what every
    table matching one curve says together.

    `file` and `line` say where the table is (None, None from the command line); for a
    merged declaration they are those of the last table that matched, and `origin(key)` names
    the table that gave a key."""

    pattern: str
    input: str = "time"
    dimension: int | None = None
    #: one (low, high) for every component, or one per component
    output_range: tuple[tuple[float, float], ...] | None = None
    usd: UsdTarget | None = None
    description: str | None = None
    file: str | None = None
    line: int | None = None
    #: the keys written (kebab-case), so a later table sets only what it says
    keys: frozenset[str] = frozenset()
    #: for a merged declaration: key -> the table that gave it
    origins: Mapping[str, CurveDeclaration] = field(default_factory=dict, compare=False, repr=False)

    @property
    def untimed(self) -> bool:
        return self.input == "untimed"

    @property
    def where(self) -> str:
        """`file:line` (or `file`, or "the command line") of the table."""
        if self.file is None:
            return "the command line"
        return f"{self.file}:{self.line}" if self.line is not None else self.file

    def origin(self, key: str) -> CurveDeclaration:
        """The table that gave `key` (kebab-case) to this declaration: itself when written."""
        return self.origins.get(key, self)

    def range_of(self, component: int) -> tuple[float, float] | None:
        """The output range of one component (0-based), or None."""
        if self.output_range is None:
            return None
        if len(self.output_range) == 1:
            return self.output_range[0]
        return self.output_range[component] if component < len(self.output_range) else None


__all__ = ["INPUTS", "CurveDeclaration", "UsdTarget"]
