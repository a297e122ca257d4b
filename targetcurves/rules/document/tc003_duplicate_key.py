"""TC003 `duplicate-key`: a key given twice in one table."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...data.loader import DuplicateKeyCode
from ..base import DocumentRule

if TYPE_CHECKING:  # pragma: no cover
    pass


class DuplicateKey(DocumentRule, DuplicateKeyCode):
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
