"""Writing a user's file without losing what is there (docs/lint.md, "How files are written").

Every command that writes a file (`format`, `lint --fix`, `lint --add-noqa`, `convert`, the
cache) goes through `write_atomic`:

- A regular file is replaced atomically: the new bytes go to a temporary file in the same
  folder, which is given the old file's mode, owner and group, flushed to disk and renamed over
  it, so a reader (or a crash) sees the old file or the new one, never a mix.
- A symbolic link, or a chain of them, is followed: the file it finally names is written and
  the links stay. A broken link is followed too: the file it names is created.
- A file with several hard links is rewritten in place, so that every name sees the new text;
  so is a file whose owner or group a new file cannot be given (another user's file that we
  may write, as a user who is not root).
- A device, FIFO or other file that is not a regular file is written into, never replaced.
- A file the user may not write is not written, even when the folder would allow the rename;
  as root, a file without any write permission bit (write-protected, as `rm` calls it) is not
  written either.
- `expected`: the bytes read before the new ones were computed. If the file holds other bytes
  when it is about to be replaced, nothing is written (ChangedError). Cooperating writers (two
  runs of targetcurves) take an advisory lock on the file for the compare and the rename, so
  two runs at once on one tree lose nothing.
- Temporary files are removed on any error, on Ctrl-C and on SIGTERM.

Files the user did not name (the lint cache, the server's rule pages, the plots in a `--plot`
folder) are written by `write_unnamed` instead: only as a new regular file renamed into a folder
that `ensure_folder` checked (a real folder of this user, not a link), so a link, FIFO or device
planted at the name is replaced, never followed or written into (docs/lint.md, "How files are
written").

Failures are `WriteError` (an OSError) whose `str()` is the reason in words.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import sys
from collections.abc import Iterator
from pathlib import Path

#: How many symbolic links are followed before giving up (Linux's own limit).
MAX_LINKS = 40
#: The effective user's id, where the system has one (not on Windows).
_EUID = getattr(os, "geteuid", None)

# The POSIX-only pieces, each with its fallback (docs/lint.md, "How files are written"): where
# there is no `fcntl` (Windows), no advisory lock is taken (the bytes are still compared just
# before the rename, and the file is closed first, since Windows renames over no open file);
# where there is no O_NOFOLLOW, the lock's open follows a link (the identity check still sees a
# swap); owners are not kept where there are none (no fchown); a folder is synced where it can
# be opened (O_DIRECTORY).
try:
    import fcntl
except ImportError:  # Windows
    fcntl = None  # type: ignore[assignment]
_O_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_O_NONBLOCK = getattr(os, "O_NONBLOCK", 0)
_O_NOCTTY = getattr(os, "O_NOCTTY", 0)
_O_BINARY = getattr(os, "O_BINARY", 0)


class WriteError(OSError):
    """A file that was not written; `str(error)` (and `strerror`) says why, in words."""

    def __init__(self, code: int, reason: str, path: str | Path) -> None:
        super().__init__(code, reason, str(path))

    def __str__(self) -> str:
        return str(self.strerror)


class ChangedError(WriteError):
    """The file changed on disk between the moment it was read and the moment it was written."""


def write_atomic(
    path: str | Path, data: str | bytes, *, encoding: str = "utf-8", expected: bytes | None = None
) -> None:
    """Write `data` to `path` keeping what is there (see the module's docstring): the file a
    link names, the links, hard links, owner, group and mode, devices and FIFOs. With
    `expected` (the bytes read before), refuse with ChangedError when the file holds other
    bytes now. Raises WriteError (an OSError) when the file cannot be written."""
    payload = data.encode(encoding) if isinstance(data, str) else data
    path = Path(path)
    with _temporaries_removed_on_sigterm():
        try:
            status: os.stat_result | None = os.stat(path)  # through every link, /proc's too
        except FileNotFoundError:
            status = None
        except OSError as error:
            raise _write_error(error, path) from None
        if status is not None and stat.S_ISDIR(status.st_mode):
            raise WriteError(errno.EISDIR, "is a folder, not a file", path)
        if status is not None and not stat.S_ISREG(status.st_mode):
            _write_into(path, payload)  # a device, FIFO, `/dev/stdout`: written into
            return
        target = final_target(path)
        if status is None:
            if expected is not None:
                raise ChangedError(errno.ENOENT, "it was removed while being processed; run again", path)
            _replace(target, payload, None)  # nothing there, or a broken link: the file it names
            return
        try:
            named = os.stat(target)
            same = (named.st_dev, named.st_ino) == (status.st_dev, status.st_ino)
        except OSError:
            same = False
        # a link whose text names no path (`/proc/self/fd/1` of a deleted file): in place
        _write_regular(target if same else path, payload, expected, in_place=not same)


def ensure_folder(folder: str | Path, *, follow: bool = False) -> Path:
    """A folder the tool writes files of its own in, created (with its parents) when missing.
    Refused with WriteError: something that is not a folder, a folder of another user, and,
    unless `follow` (a folder the user named), a symbolic link."""
    folder = Path(folder)
    try:
        status = os.lstat(folder)
    except FileNotFoundError:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            status = os.lstat(folder)
        except OSError as error:
            raise _write_error(error, folder) from None
    except OSError as error:
        raise _write_error(error, folder) from None
    if stat.S_ISLNK(status.st_mode):
        if not follow:
            raise WriteError(errno.ELOOP, f"{folder} is a symbolic link, not a folder of targetcurves' own", folder)
        try:
            status = os.stat(folder)
        except OSError as error:
            raise _write_error(error, folder) from None
    if not stat.S_ISDIR(status.st_mode):
        raise WriteError(errno.ENOTDIR, f"{folder} is not a folder", folder)
    if _EUID is not None and status.st_uid != _EUID():
        raise WriteError(errno.EPERM, f"{folder} belongs to another user", folder)
    return folder


def user_cache_folder() -> Path:
    """targetcurves' folder in the user's cache folder (`$XDG_CACHE_HOME`, else `%LOCALAPPDATA%`
    on Windows, `~/Library/Caches` on macOS, `~/.cache`), both checked by `ensure_folder` (the
    user's cache folder may be a link of the user's; targetcurves' own folder in it may not)."""
    base = os.environ.get("XDG_CACHE_HOME")
    if not base and sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA")
    if not base:
        home = Path.home()
        base = str(home / "Library" / "Caches" if sys.platform == "darwin" else home / ".cache")
    return ensure_folder(ensure_folder(base, follow=True) / "targetcurves")


def write_unnamed(path: str | Path, data: str | bytes, *, encoding: str = "utf-8", durable: bool = True) -> None:
    """Write a file the user did not name, in a folder `ensure_folder` accepted: a new regular
    file (mode 0o666 less the umask) renamed over the name, so whatever is at the name (a link,
    even a broken one, a FIFO, a device) is replaced, never followed. WriteError on failure.
    `durable=False`: not synced to the disk (a cache, which a crash may leave old or empty and
    which is ignored then): the two syncs are most of a small lint's writing time."""
    payload = data.encode(encoding) if isinstance(data, str) else data
    path = Path(path)
    with _temporaries_removed_on_sigterm():
        _replace(path, payload, None, durable=durable)


def final_target(path: Path) -> Path:
    """The file a path finally names, following symbolic links (each relative to the folder
    of its link); the path itself when it is not a link. A broken link gives the missing file
    it names; a loop raises WriteError."""
    current = path
    for _ in range(MAX_LINKS):
        try:
            link = os.readlink(current)
        except OSError as error:
            if error.errno in (errno.EINVAL, errno.ENOENT, errno.ENOTDIR):
                return current  # not a link (or nothing there): this is the file
            raise _write_error(error, current) from None
        current = Path(link) if os.path.isabs(link) else current.parent / link
    raise WriteError(errno.ELOOP, "too many levels of symbolic links", path)


# ---- the kinds of target -------------------------------------------------------------------


def _write_regular(target: Path, payload: bytes, expected: bytes | None, in_place: bool = False) -> None:
    with _locked(target, follow=in_place) as (current, status):
        if not _may_write(target, status):
            raise WriteError(errno.EACCES, "permission denied: the file is read-only", target)
        if expected is not None and current != expected:
            if current == payload:
                return  # another run wrote the same text meanwhile: nothing is lost
            raise ChangedError(errno.EAGAIN, "changed while formatting; run again", target)
        if current == payload:
            return
        if in_place or status.st_nlink > 1 or not _replace(target, payload, status):
            _rewrite_in_place(target, payload, current)


#: how a temporary file is opened: created here (never an existing file or a planted link)
_NEW_FILE = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
_NEW_FILE |= getattr(os, "O_BINARY", 0)


def _new_temporary(folder: Path, name: str) -> tuple[int, str]:
    """A new file `.NAME.RANDOM.tmp` in `folder`, readable by its owner only, and its path: what
    tempfile.mkstemp makes, without importing tempfile (and shutil, random: start-up time,
    docs/lint.md#start-up-time)."""
    for _ in range(100):
        path = os.path.abspath(os.path.join(folder, f".{name}.{os.urandom(6).hex()}.tmp"))
        try:
            return os.open(path, _NEW_FILE, 0o600), path
        except FileExistsError:
            continue  # taken: another name
    raise FileExistsError(errno.EEXIST, "no unused name for a temporary file", str(folder))


def _replace(target: Path, payload: bytes, status: os.stat_result | None, *, durable: bool = True) -> bool:
    """Write through a temporary file renamed over `target`; False (nothing done) when the
    new file cannot be given the old one's owner and group."""
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, temporary = _new_temporary(folder, target.name)
    except OSError as error:
        if error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
            reason = f"the folder {folder} is not writable ({(error.strerror or 'permission denied').lower()})"
            raise WriteError(error.errno, reason, target) from None
        raise _write_error(error, target) from None
    try:
        if status is None:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        else:
            mode = stat.S_IMODE(status.st_mode)
            if _EUID is not None and (status.st_uid, status.st_gid) != (_EUID(), os.getegid()):
                try:
                    os.fchown(fd, status.st_uid, status.st_gid)
                except PermissionError:
                    os.close(fd)
                    fd = -1
                    os.unlink(temporary)
                    return False
        with os.fdopen(fd, "wb") as handle:
            fd = -1
            handle.write(payload)
            handle.flush()
            if durable:
                os.fsync(handle.fileno())
            if hasattr(os, "fchmod"):
                os.fchmod(handle.fileno(), mode)  # after fchown, which clears set-user-ID bits
        if not hasattr(os, "fchmod"):
            os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException as error:
        if fd >= 0:
            os.close(fd)
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        if isinstance(error, OSError) and not isinstance(error, WriteError):
            raise _write_error(error, target) from None
        raise
    if durable:
        _sync_folder(folder)
    return True


def _rewrite_in_place(target: Path, payload: bytes, original: bytes) -> None:
    """Write over the file's own bytes (hard links, another user's file). Not atomic: if the
    write fails half-way, the original bytes are put back."""
    try:
        fd = os.open(target, os.O_WRONLY | _O_BINARY)
    except OSError as error:
        raise _write_error(error, target) from None
    try:
        try:
            _write_all(fd, payload)
            os.ftruncate(fd, len(payload))
            os.fsync(fd)
        except BaseException:
            with contextlib.suppress(OSError):
                os.lseek(fd, 0, os.SEEK_SET)
                _write_all(fd, original)
                os.ftruncate(fd, len(original))
            raise
    except OSError as error:
        raise _write_error(error, target) from None
    finally:
        os.close(fd)


def _write_into(target: Path, payload: bytes) -> None:
    """A device, FIFO or other special file: open it for writing and write, as `cat >` does."""
    try:
        fd = os.open(target, os.O_WRONLY | _O_NOCTTY | _O_BINARY)
    except OSError as error:
        raise _write_error(error, target) from None
    try:
        _write_all(fd, payload)
    except OSError as error:
        raise _write_error(error, target) from None
    finally:
        os.close(fd)


# ---- helpers --------------------------------------------------------------------------------


@contextlib.contextmanager
def _locked(target: Path, follow: bool = False) -> Iterator[tuple[bytes, os.stat_result]]:
    """The bytes and status of the file now at `target`, under an exclusive advisory lock held
    for the block: another run that replaced the file while this one waited is noticed, and
    the new file locked instead. Without `fcntl` (Windows), no lock: the file is read and
    closed before the block (the comparison with `expected` still guards the write)."""
    flags = os.O_RDONLY | _O_NONBLOCK | _O_BINARY | (0 if follow else _O_NOFOLLOW)
    for _ in range(100):
        try:
            fd = os.open(target, flags)
        except OSError as error:
            raise _write_error(error, target) from None
        held = True
        try:
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX)
            status = os.fstat(fd)
            try:
                now = os.stat(target)
            except FileNotFoundError:
                raise ChangedError(errno.ENOENT, "it was removed while being processed; run again", target) from None
            if (now.st_dev, now.st_ino) == (status.st_dev, status.st_ino):
                current = _read_all(fd)
                if fcntl is None:
                    os.close(fd)
                    held = False
                yield current, status
                return
        finally:
            if held:
                os.close(fd)
    raise ChangedError(errno.EAGAIN, "it keeps being replaced by another program; run again", target)


def _may_write(target: Path, status: os.stat_result) -> bool:
    if not os.access(target, os.W_OK):
        return False
    # root may write anything: a file without any write bit is write-protected on purpose
    return _EUID is None or _EUID() != 0 or bool(status.st_mode & 0o222)


def _read_all(fd: int) -> bytes:
    os.lseek(fd, 0, os.SEEK_SET)  # (no os.pread on Windows)
    chunks: list[bytes] = []
    while True:
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def _write_all(fd: int, payload: bytes) -> None:
    view = memoryview(payload)
    while view:
        written = os.write(fd, view)
        view = view[written:]


def _sync_folder(folder: Path) -> None:
    """Make the rename durable (best effort: some file systems cannot sync a folder)."""
    if not hasattr(os, "O_DIRECTORY"):  # Windows: a folder cannot be opened (nor synced)
        return
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _write_error(error: OSError, target: Path) -> WriteError:
    reason = (error.strerror or str(error)).lower()
    if error.errno == errno.ELOOP:
        reason = "too many levels of symbolic links"
    return WriteError(error.errno or errno.EIO, reason, target)


class _Terminated(SystemExit):
    """SIGTERM during a write: unwinds (removing the temporary file) and exits 128 + 15."""


def _terminate(signum: int, frame: object) -> None:
    raise _Terminated(128 + signum)


@contextlib.contextmanager
def _temporaries_removed_on_sigterm() -> Iterator[None]:
    """While a file is written, SIGTERM unwinds like Ctrl-C does, so the temporary file is
    removed; where the signal is already handled (or outside the main thread), as it is."""
    # `_signal`, the C module under `signal`: the same calls, without the enums `signal` makes
    # when imported (half a millisecond of every lint that writes its cache; start-up time,
    # docs/lint.md#start-up-time)
    import _signal

    if _signal.getsignal(_signal.SIGTERM) != _signal.SIG_DFL:
        yield
        return
    try:
        _signal.signal(_signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread, where only a handler can be set: as it is
        yield
        return
    try:
        yield
    finally:
        _signal.signal(_signal.SIGTERM, _signal.SIG_DFL)
