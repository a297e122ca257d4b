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


class UnusedDeclaration(Code):
    """A curve declaration that matches no curve of the project.

    Like an unused `noqa`: a `[tool.targetcurves.curves."pattern"]` table (docs/schema.md)
    whose pattern matches none of the curves of the files linted is a typo
    (`lights.*.intesity`) or a leftover, and whatever it declares is checked nowhere and
    written nowhere. Reported only by a run that lints the configuration's whole folder
    (`targetcurves lint .` at the project root, or the folder itself): a run over some files
    cannot tell. The finding is at the table's line in the configuration file and names the
    closest curve path when one is close. See [docs/schema.md](../schema.md#which-declaration-applies).
    """

    code = "TC903"
    name = "unused-declaration"
    severity = "warning"
    reporter = "the linter itself (`targetcurves lint`), over a whole project"


__all__ = ["IoError", "UnusedDeclaration", "UnusedNoqa"]
