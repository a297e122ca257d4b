"""TC006 `include-case`: an include path in another letter case than the file on disk."""

from __future__ import annotations

from ...data.loader import IncludeCaseCode
from ..base import DocumentRule


class IncludeCase(DocumentRule, IncludeCaseCode):
    """An include path in another letter case than the file on disk.

    Windows and macOS find `include "Common/Effects.graphics"` when the file is
    `common/effects.graphics`; Linux does not. When an include is not found as written and
    exactly one file matches it ignoring case (each part of the path one name), it is followed,
    as Windows would, and this finding says to write the name as it is on disk; the fix writes
    it. See [docs/format.md](../format.md#includes).

    **Failing example**

    ```lua
    include "TESTS/hostile/EMPTY.graphics"
    ```

    **Passing example**

    ```lua
    include "tests/hostile/empty.graphics"
    ```
    """

    code = "TC006"
    name = "include-case"
    severity = "warning"
    fixable = True
