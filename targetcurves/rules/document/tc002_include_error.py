"""TC002 `include-error`: an `include` that cannot be followed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...data.loader import IncludeErrorCode
from ..base import DocumentRule

if TYPE_CHECKING:  # pragma: no cover
    pass


class IncludeError(DocumentRule, IncludeErrorCode):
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
