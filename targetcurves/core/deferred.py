"""Importing a library while some modules it binds at import, and calls only in functions our
runs do not reach, are stand-ins that import the real module on first use (start-up time,
docs/lint.md#start-up-time).

`importlib.util.LazyLoader` does not serve here: on Python 3.11 an `import x` statement of a
lazily loaded module reads its `__spec__`, which loads it. A stand-in has its own `__spec__`
(None), so the importing module's `import x` binds it as it is; its first attribute read imports
the real module (now in `sys.modules` as usual) and reads from that. Stand-ins are in
`sys.modules` only while the library is imported: any other import, then or later, gets the
real module.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any


class DeferredModule(ModuleType):
    """Stands in for the module of the same name until an attribute of it is first read."""

    def __getattr__(self, name: str) -> Any:  # only for what the stand-in itself lacks
        return getattr(self._real(), name)

    def _real(self) -> ModuleType:
        full_name = self.__name__
        if sys.modules.get(full_name) is self:  # read while the library is still being imported
            del sys.modules[full_name]
        return importlib.import_module(full_name)


@contextmanager
def deferred(names: Iterable[str]) -> Iterator[None]:
    """Within the block, an import of one of `names` not imported yet binds a stand-in."""
    placed = []
    for name in names:
        if name not in sys.modules:
            stand_in = sys.modules[name] = DeferredModule(name)
            placed.append((name, stand_in))
    try:
        yield
    finally:
        for name, stand_in in placed:
            if sys.modules.get(name) is stand_in:
                del sys.modules[name]
