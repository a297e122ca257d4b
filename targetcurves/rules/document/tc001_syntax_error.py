"""TC001 `syntax-error`: the file does not parse."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...text.codes import SyntaxErrorCode
from ..base import DocumentRule

if TYPE_CHECKING:  # pragma: no cover
    pass


class UnparsableFile(DocumentRule, SyntaxErrorCode):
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
