"""The codes the lint engine itself reports (TC9xx), declared as `targetcurves.core.codes.Code`."""

from __future__ import annotations

from ..core.codes import Code
from ..core.reading import IoError  # TC902 is the reader's (core.reading): every command reports it


class UnusedNoqa(Code):
    """A `noqa` comment that suppresses nothing, or names an unknown or disabled code.

    Like ruff's RUF100: a suppression comment that silences no finding on its line, or names a
    code that does not exist, is not enabled, or is given twice. The fix removes the comment, or
    only the codes it should not name. See [docs/lint.md](../lint.md#suppression-comments).
    """

    code = "TC901"
    name = "unused-noqa"
    severity = "warning"
    fixable = True
    reporter = "the linter itself (`targetcurves lint`)"
    tags = frozenset({"unnecessary"})


__all__ = ["IoError", "UnusedNoqa"]
