"""What a curve is declared to mean (docs/schema.md): the plain data of one declaration, as
the project's configuration reads it (targetcurves/settings/curves.py: the tables, their
patterns, which apply to a curve) and as the rules that check curves against it see it
(`CurveFacts.declaration`). Pure data: nothing here reads a file or matches a pattern.
"""

from __future__ import annotations

from collections.abc import Mapping

from ..core.records import FrozenRecord
from ..core.records import set_field as _set

INPUTS = ("time", "untimed")


class UsdTarget(FrozenRecord):
    """What a curve drives in USD: `attribute` on the prim of the table that holds the curve,
    the prim of `prim_type` (None: what the attribute needs, an Xform for `xformOp:*`), the
    outputs times `scale`."""

    __slots__ = ("attribute", "prim_type", "scale")
    attribute: str
    prim_type: str | None
    scale: float

    def __init__(self, attribute: str, prim_type: str | None = None, scale: float = 1.0) -> None:
        _set(self, "attribute", attribute)
        _set(self, "prim_type", prim_type)
        _set(self, "scale", scale)


class CurveDeclaration(FrozenRecord):
    """One declaration: a table as written, or (from `CurveDeclarations.for_path`) what every
    table matching one curve says together.

    `file` and `line` say where the table is (None, None from the command line); for a
    merged declaration they are those of the last table that matched, and `origin(key)` names
    the table that gave a key."""

    __slots__ = (
        "pattern",
        "input",
        "dimension",
        "output_range",
        "usd",
        "description",
        "file",
        "line",
        "keys",
        "origins",
    )
    _uncompared = ("origins",)
    pattern: str
    input: str
    dimension: int | None
    #: one (low, high) for every component, or one per component
    output_range: tuple[tuple[float, float], ...] | None
    usd: UsdTarget | None
    description: str | None
    file: str | None
    line: int | None
    #: the keys written (kebab-case), so a later table sets only what it says
    keys: frozenset[str]
    #: for a merged declaration: key -> the table that gave it
    origins: Mapping[str, CurveDeclaration]

    def __init__(
        self,
        pattern: str,
        input: str = "time",
        dimension: int | None = None,
        output_range: tuple[tuple[float, float], ...] | None = None,
        usd: UsdTarget | None = None,
        description: str | None = None,
        file: str | None = None,
        line: int | None = None,
        keys: frozenset[str] = frozenset(),
        origins: Mapping[str, CurveDeclaration] | None = None,
    ) -> None:
        _set(self, "pattern", pattern)
        _set(self, "input", input)
        _set(self, "dimension", dimension)
        _set(self, "output_range", output_range)
        _set(self, "usd", usd)
        _set(self, "description", description)
        _set(self, "file", file)
        _set(self, "line", line)
        _set(self, "keys", keys)
        _set(self, "origins", {} if origins is None else origins)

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
