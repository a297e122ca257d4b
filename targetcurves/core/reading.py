"""Reading a user's file: the one reader of every command, the API, the server and the converters.

Whatever reads a file a user gave or a project holds (a curve file, an include, a JSON or USD
input, a configuration, a `.gitignore`, the lint cache) reads it here, so every command agrees
on what can be read: a regular file (a FIFO, a socket or a device is refused unread, and opening
never blocks), of at most MAX_FILE_BYTES (docs/format.md#limits), decoded as UTF-8 with an
optional BOM (docs/format.md#encoding-line-endings-positions). A file that cannot be read is one
TC902 finding worded by `cannot_read`, the same in every command.
"""

from __future__ import annotations

import errno
import os
import stat

from .codes import Code
from .diagnostics import Diagnostic
from .records import FrozenRecord
from .records import set_field as _set
from .source import decode

#: The most bytes read from one file (docs/format.md#limits): a larger file is refused unread.
MAX_FILE_BYTES = 128 * 1024 * 1024

#: why a FIFO, a socket or a device is not read
NOT_REGULAR = "not a regular file (a FIFO, socket or device)"
_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)


class IoError(Code):
    """A file or folder could not be read.

    Like ruff's E902: a path given on the command line, or found while walking a folder, that
    cannot be read (missing, permission denied, a folder that vanished during the run, not a
    regular file, larger than 128 MiB). Every command reports it the same way and exits with
    status 2; `lint` still lints the other files. It cannot be switched off or silenced:
    without it, nothing was read and nothing says so. See
    [docs/format.md](../format.md#limits).
    """

    code = "TC902"
    name = "io-error"
    reporter = "every command that reads a file (`targetcurves lint`, `format`, `convert`, ...)"


class FileBytes(FrozenRecord):
    """What reading a file gives: its bytes, and the status of the file they were read from."""

    __slots__ = ("data", "status")
    data: bytes
    status: os.stat_result

    def __init__(self, data: bytes, status: os.stat_result) -> None:
        _set(self, "data", data)
        _set(self, "status", status)


def read_file(
    path: str | os.PathLike[str],
    *,
    follow_symlinks: bool = True,
    identity: tuple[int, int] | None = None,
    limit: int | None = None,
) -> FileBytes:
    """The bytes of a regular file, at most `limit` of them (MAX_FILE_BYTES), with its status
    (fstat of the file read); OSError (whose reason `why` words) for anything else: a folder, a
    FIFO, a device, a socket, a file too large. Opening never blocks (a FIFO with no writer) and
    nothing is read from a device. `follow_symlinks=False` refuses a symbolic link as the last
    part of the path (O_NOFOLLOW): the include resolver opens the real path it checked, and a
    link there now is a swap; with `identity` (device, inode), a file that is not the one
    checked is refused too."""
    if limit is None:
        limit = MAX_FILE_BYTES
    fd, status = _open_regular(path, follow_symlinks=follow_symlinks, identity=identity, limit=limit)
    try:
        # One read of the whole file in the common case: no buffer larger than the file.
        parts: list[bytes] = []
        total = 0
        want = status.st_size + 1
        while total <= limit:
            chunk = os.read(fd, min(max(want - total, 1 << 16), limit + 1 - total))
            if not chunk:
                break
            parts.append(chunk)
            total += len(chunk)
        if total > limit:  # it grew while being read
            raise OSError(errno.EFBIG, _too_large(limit), str(path))
        return FileBytes(parts[0] if len(parts) == 1 else b"".join(parts), status)
    finally:
        os.close(fd)


def read_bytes(path: str | os.PathLike[str], **options: object) -> bytes:
    """`read_file(path, ...).data`: the bytes of a regular file (OSError as `read_file`)."""
    return read_file(path, **options).data  # type: ignore[arg-type]


def read_text(path: str | os.PathLike[str]) -> str:
    """The text of a regular file, decoded as UTF-8 (a BOM skipped): OSError as `read_file`,
    `source.DecodeError` (naming the byte, line and column) for bytes that are not text."""
    return decode(read_bytes(path))[0]


def check_file(path: str | os.PathLike[str]) -> os.stat_result:
    """The status of a file another library will read (usd-core opens its layers itself): it is
    checked as `read_file` checks, without reading it; OSError when `read_file` would refuse it."""
    fd, status = _open_regular(path, follow_symlinks=True, identity=None, limit=MAX_FILE_BYTES)
    os.close(fd)
    return status


def read_head(path: str | os.PathLike[str], size: int) -> bytes:
    """The first `size` bytes of a regular file (to tell its format); OSError for anything else,
    without blocking on a FIFO or reading a device."""
    fd, _ = _open_regular(path, follow_symlinks=True, identity=None, limit=None)
    try:
        return os.read(fd, size)
    finally:
        os.close(fd)


def why(error: OSError | ValueError) -> str:
    """Why a file could not be read, in words (no errno numbers, no repr): one wording for
    every command."""
    if isinstance(error, ValueError):  # os functions refuse a NUL in a path this way
        return "the path contains a NUL character"
    if isinstance(error, IsADirectoryError) or error.errno == errno.EISDIR:
        return "is a folder, not a file"
    if error.errno == errno.ENAMETOOLONG:
        return "the path is longer than the system allows"
    if error.errno == errno.ENOENT:
        return "No such file or directory"
    return error.strerror or str(error)


def cannot_read(error: OSError | ValueError, what: str = "the file") -> str:
    """The message for a file that cannot be read: `cannot read the file: <why>`."""
    return f"cannot read {what}: {why(error)}"


def io_error(path: str | os.PathLike[str], error: OSError | ValueError | str, what: str = "the file") -> Diagnostic:
    """The TC902 finding for the file at `path`, which cannot be read (`error`: the system's
    error, or a message that `cannot_read` made)."""
    message = error if isinstance(error, str) else cannot_read(error, what)
    return Diagnostic(IoError.code, message, path=str(path), name=IoError.name)


def _open_regular(
    path: str | os.PathLike[str],
    *,
    follow_symlinks: bool,
    identity: tuple[int, int] | None,
    limit: int | None,
) -> tuple[int, os.stat_result]:
    """An open descriptor of a regular file (the caller closes it), and its status."""
    flags = _OPEN_FLAGS if follow_symlinks else _OPEN_FLAGS | getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except OSError as error:
        if error.errno == errno.ENXIO:  # a socket, or a device with nothing behind it
            raise OSError(errno.ENXIO, NOT_REGULAR, str(path)) from None
        if error.errno == errno.ELOOP and not follow_symlinks:
            raise OSError(errno.ELOOP, "is a symbolic link (it changed while being read)", str(path)) from None
        raise
    try:
        status = os.fstat(fd)
        if identity is not None and (status.st_dev, status.st_ino) != identity:
            raise OSError(errno.ESTALE, "it was replaced while being read", str(path))
        if stat.S_ISDIR(status.st_mode):
            raise IsADirectoryError(errno.EISDIR, "is a folder, not a file", str(path))
        if not stat.S_ISREG(status.st_mode):
            raise OSError(errno.EINVAL, NOT_REGULAR, str(path))
        if limit is not None and status.st_size > limit:
            raise OSError(errno.EFBIG, _too_large(limit), str(path))
    except BaseException:
        os.close(fd)
        raise
    return fd, status


def _too_large(limit: int) -> str:
    size = f"{limit // (1024 * 1024)} MiB" if limit % (1024 * 1024) == 0 else f"{limit:,} bytes"
    return f"larger than {size}, the most read from one file"


__all__ = [
    "MAX_FILE_BYTES",
    "NOT_REGULAR",
    "FileBytes",
    "IoError",
    "cannot_read",
    "check_file",
    "io_error",
    "read_bytes",
    "read_file",
    "read_head",
    "read_text",
    "why",
]
