"""The codes the parser reports, declared where they are found (the rules of these codes,
`targetcurves.rules.document`, refine these classes: they hold the pages and examples)."""

from __future__ import annotations

from ..core.codes import Code


class SyntaxErrorCode(Code):
    """The file does not parse (docs/format.md#errors)."""

    code = "TC001"
    name = "syntax-error"


class InvalidNumberCode(Code):
    """A numeral that is not a finite number (docs/format.md#numbers)."""

    code = "TC004"
    name = "invalid-number"


__all__ = ["InvalidNumberCode", "SyntaxErrorCode"]
