"""TC005 `include-backslash`: an include path with `\\` as a separator."""

from __future__ import annotations

from ...data.loader import IncludeBackslashCode
from ..base import DocumentRule


class IncludeBackslash(DocumentRule, IncludeBackslashCode):
    """An include path with `\\` as a separator.

    A file written on Windows may name its includes the Windows way, `"common\\\\effects.graphics"`
    (the backslash escaped, as strings need). Targetware on Windows reads it; on Linux or macOS a
    backslash is a letter of a file name, not a separator. targetcurves reads `\\` as a separator
    wherever it runs, so the include is followed, and says to write `/`, which every system
    reads; the fix writes it. See [docs/format.md](../format.md#includes).

    **Failing example**

    ```lua
    include "tests\\\\hostile\\\\empty.graphics"
    ```

    **Passing example**

    ```lua
    label = "a\\\\b"
    ```
    """

    code = "TC005"
    name = "include-backslash"
    severity = "warning"
    fixable = True
