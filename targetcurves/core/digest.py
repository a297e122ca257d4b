"""The one digest of the lint cache's keys and of the files it checks: BLAKE2b, 16 bytes, hex.

Taken from CPython's own `_blake2` module, which is what `hashlib.blake2b` is: `import
hashlib` also loads OpenSSL (`_hashlib`), a few milliseconds of every lint's start-up that
nothing on its path needs (docs/lint.md#start-up-time). Another Python gets it from hashlib.
"""

from __future__ import annotations

try:
    from _blake2 import blake2b
except ImportError:  # pragma: no cover - not CPython
    from hashlib import blake2b


def digest(data: bytes) -> str:
    """32 hex digits that change when `data` does."""
    return blake2b(data, digest_size=16).hexdigest()
