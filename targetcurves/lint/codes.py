"""The codes the lint engine itself reports (TC9xx), declared as `targetcurves.core.codes.Code`."""

from __future__ import annotations

from ..core.codes import Code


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


class IoError(Code):
    """A file or folder could not be read.

    Like ruff's E902: a path given on the command line, or found while walking a folder, that
    cannot be read (missing, permission denied, a folder that vanished during the run). It makes
    the exit status 2; the other files are still linted. It cannot be switched off or silenced:
    without it, nothing was linted and nothing says so.
    """

    code = "TC902"
    name = "io-error"
    reporter = "the linter itself (`targetcurves lint`)"


__all__ = ["IoError", "UnusedNoqa"]
