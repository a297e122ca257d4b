"""TC001–TC004: problems the parser and the loader find; the rules pass their findings on."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ..core.diagnostics import Diagnostic
from .base import DocumentRule, plain_parts_readable

if TYPE_CHECKING:  # pragma: no cover
    from ..facts.curvefacts import CurveFacts, PlainCurve


class UnparsableFile(DocumentRule):
    """The file does not parse.

    The file is not valid Targetware syntax: an unbalanced brace, two separators in a row, an
    unterminated string, a character that cannot start anything. The parser recovers where it
    can, so one run reports several mistakes, one finding each. Bytes that are not UTF-8 text,
    or a NUL byte (a binary file), are reported under this code too. A file that cannot be read
    at all (missing, a folder, a FIFO or a device, larger than 128 MiB) is not: that is TC902
    (`io-error`), in every command and in `load()`. Nothing else is checked in a file that does
    not parse, and `--fix` never writes it.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0,, 1 }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
    }
    ```
    """

    code = "TC001"
    name = "syntax-error"


class IncludeError(DocumentRule):
    """An `include` that cannot be followed.

    `include "path"` splices another file in where it stands. The path is resolved against
    the including file's folder, then the configured include roots, in order. This finding is
    at the `include` statement when the file is not found, when files include each other in a
    cycle, when includes nest deeper than 64 files, or when the path resolves outside the
    allowed folders (the project root and the include roots: `..` escapes and absolute paths
    are refused), when the place is not a regular file (a FIFO, a device) or cannot be looked
    at (a path too long, a folder the user may not enter), and when includes splice more than
    200,000 entries into one document (an include bomb). Its notes give the chain of includes
    that led there.

    **Failing example**

    ```lua
    include "missing.graphics"
    curve = { input = { 0, 1 } output = { 0, 1 } }
    ```

    **Passing example**

    ```lua
    curve = { input = { 0, 1 } output = { 0, 1 } }
    ```
    """

    code = "TC002"
    name = "include-error"


class DuplicateKey(DocumentRule):
    """A key given twice in one table.

    As in Lua, the later entry wins and the earlier one is silently ignored, which is rarely
    what was meant: an edit lands in the copy that does not count. The finding is at the later
    key; a note names where the first one is. Overriding a key of an included file is not
    reported: that is what includes are for.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      output = { 0, 2 }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 2 }
    }
    ```
    """

    code = "TC003"
    name = "duplicate-key"
    severity = "warning"


class InvalidNumber(DocumentRule):
    """A numeral that overflows to infinity.

    A number too large for a double (above about 1.8e308) reads as infinity, which no curve
    can use and no JSON or USD file can hold. The finding is at the numeral. A curve holding
    such a number is unusable.

    **Failing example**

    ```lua
    curve = { input = { 0, 1e999 } output = { 0, 1 } }
    ```

    **Passing example**

    ```lua
    curve = { input = { 0, 1e99 } output = { 0, 1 } }
    ```
    """

    code = "TC004"
    name = "invalid-number"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return plain_parts_readable(plain) and plain.all_finite

    def check_curve(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        """Non-finite numbers in a curve's tables: the loader reports overflowing numerals in
        files; this also covers tables made in code (`check` drops the duplicates)."""
        for part in (facts.input, facts.output, facts.in_tangent, facts.out_tangent):
            for position, inner in part.nonfinite:
                where = f"{part.key} {position}" + (f", entry {inner}" if inner is not None else "")
                yield self.finding(
                    f"{where} is not a finite number",
                    facts.item_span(part.key, position, inner) or facts.curve_span,
                    notes=facts.notes,
                )
