"""fileio.write_atomic keeps what is there: links, hard links, owner, group and mode, devices
and FIFOs, read-only files and folders, and a file changed since it was read (docs/lint.md,
"How files are written"). One property over every kind of target."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from users import IS_ROOT, NOBODY, as_unprivileged

from targetcurves.core.fileio import ChangedError, WriteError, final_target, write_atomic

ROOT = IS_ROOT

KINDS = [
    "missing",
    "regular",
    "symlink",
    "relative-chain",
    "broken-link",
    "hard-link",
    "fifo",
    "dev-null",
    "link-to-dev-null",
    "read-only-file",
    "write-protected-file",
    "read-only-folder",
    "other-owner",
    "changed-on-disk",
    "folder",
]

contents = st.binary(max_size=200)
modes = st.sampled_from([0o600, 0o644, 0o640, 0o664, 0o755])


def _as_a_user(action) -> str:
    """`action()` as a user who is not root: "ok", or the WriteError's text."""

    def outcome() -> str:
        try:
            action()
        except WriteError as error:
            return str(error)
        return "ok"

    return as_unprivileged(outcome)


def _check_kind(kind: str, old: bytes, new: bytes, mode: int) -> None:
    with tempfile.TemporaryDirectory(dir="/tmp") as folder_name:
        folder = Path(folder_name)
        os.chmod(folder, 0o755)
        real = folder / "real.curve"
        name = real
        if kind != "missing" and kind not in ("broken-link", "fifo", "dev-null", "link-to-dev-null", "folder"):
            real.write_bytes(old)
            os.chmod(real, mode)
        if kind == "symlink":
            name = folder / "link.curve"
            name.symlink_to(real)
        elif kind == "relative-chain":
            (folder / "sub").mkdir()
            (folder / "sub" / "one").symlink_to("../real.curve")
            name = folder / "two"
            name.symlink_to("sub/one")
        elif kind == "broken-link":
            name = folder / "link.curve"
            name.symlink_to("real.curve")
        elif kind == "hard-link":
            name = folder / "other-name.curve"
            os.link(real, name)
        elif kind == "fifo":
            os.mkfifo(real)
        elif kind in ("dev-null", "link-to-dev-null"):
            real = Path("/dev/null")
            name = real if kind == "dev-null" else folder / "null"
            if kind == "link-to-dev-null":
                name.symlink_to("/dev/null")
        elif kind == "folder":
            real.mkdir()

        if kind == "fifo":
            received: list[bytes] = []
            reader = threading.Thread(target=lambda: received.append(real.read_bytes()))
            reader.start()
            write_atomic(name, new)
            reader.join(10)
            assert received == [new]
            assert stat.S_ISFIFO(os.lstat(real).st_mode)
        elif kind in ("dev-null", "link-to-dev-null"):
            write_atomic(name, new)
            assert stat.S_ISCHR(os.lstat("/dev/null").st_mode)
            if kind == "link-to-dev-null":
                assert os.readlink(name) == "/dev/null"
        elif kind == "folder":
            with pytest.raises(WriteError, match="folder"):
                write_atomic(name, new)
            assert real.is_dir()
        elif kind == "read-only-file":
            os.chown(folder, NOBODY, NOBODY) if ROOT else None
            os.chown(real, NOBODY, NOBODY) if ROOT else None
            os.chmod(real, 0o444)
            answer = _as_a_user(lambda: write_atomic(name, new, expected=old))
            assert "read-only" in answer
            assert real.read_bytes() == old
        elif kind == "write-protected-file":
            os.chmod(real, 0o444)
            with pytest.raises(WriteError, match="read-only"):
                write_atomic(name, new, expected=old)
            assert real.read_bytes() == old
        elif kind == "read-only-folder":
            os.chmod(real, 0o666)
            os.chmod(folder, 0o555)
            try:
                answer = _as_a_user(lambda: write_atomic(name, new, expected=old))
            finally:
                os.chmod(folder, 0o755)
            if old == new:
                assert answer == "ok"
            else:
                assert "not writable" in answer, answer
            assert real.read_bytes() == old
        elif kind == "changed-on-disk":
            real.write_bytes(old + b"-- edited meanwhile\n")
            with pytest.raises(ChangedError, match="changed while formatting; run again"):
                write_atomic(name, new, expected=old)
            assert real.read_bytes() == old + b"-- edited meanwhile\n"
        else:
            if kind == "other-owner":
                if not ROOT:
                    return
                os.chown(real, NOBODY, NOBODY)
            before = os.lstat(name) if kind != "missing" else None
            write_atomic(name, new, expected=None if kind in ("missing", "broken-link") else old)
            assert real.read_bytes() == new
            assert name.read_bytes() == new
            after_real = os.stat(real)
            if kind not in ("missing", "broken-link"):
                assert stat.S_IMODE(after_real.st_mode) == mode
            if kind == "other-owner":
                assert (after_real.st_uid, after_real.st_gid) == (NOBODY, NOBODY)
            if kind in ("symlink", "relative-chain", "broken-link"):
                assert before is not None and os.lstat(name).st_ino == before.st_ino and name.is_symlink()
            if kind == "hard-link":
                assert os.stat(name).st_ino == os.stat(real).st_ino and os.stat(real).st_nlink == 2
        leftovers = [p.name for p in folder.rglob("*.tmp")]
        assert not leftovers


@given(st.sampled_from(KINDS), contents, contents, modes)
def test_every_kind_of_target_keeps_what_is_there(kind, old, new, mode):
    _check_kind(kind, old, new, mode)


@pytest.mark.parametrize("kind", KINDS)
def test_each_kind_once(kind):
    _check_kind(kind, b"a = 1\n", b"a = 2\n", 0o640)


def test_a_link_loop_is_an_error(tmp_path):
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    with pytest.raises(WriteError, match="symbolic links"):
        write_atomic(tmp_path / "a", "x")


def test_final_target_follows_relative_links_from_their_own_folder(tmp_path):
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "link").symlink_to("../file")
    assert final_target(tmp_path / "d" / "link") == tmp_path / "d" / ".." / "file"


def test_two_runs_at_once_lose_nothing(tmp_path):
    """Writers that read the same bytes and compute different texts: one wins, the others are
    told the file changed; none overwrites what another wrote without having read it."""
    path = tmp_path / "a.curve"
    path.write_bytes(b"0")
    script = (
        "import sys\n"
        "from targetcurves.core.fileio import write_atomic, ChangedError\n"
        "try:\n"
        f"    write_atomic({str(path)!r}, sys.argv[1], expected=b'0')\n"
        "    print('wrote')\n"
        "except ChangedError:\n"
        "    print('changed')\n"
    )
    runs = [
        subprocess.Popen([sys.executable, "-c", script, str(n)], stdout=subprocess.PIPE, text=True) for n in range(1, 6)
    ]
    answers = [run.communicate()[0].strip() for run in runs]
    assert answers.count("wrote") == 1, answers
    assert answers.count("changed") == 4
    winner = str(answers.index("wrote") + 1)
    assert path.read_text() == winner


def test_sigterm_during_a_write_removes_the_temporary_file(tmp_path):
    path = tmp_path / "a.curve"
    path.write_text("old")
    script = (
        "import os, signal\n"
        "import targetcurves.core.fileio as fileio\n"
        "real_fsync = os.fsync\n"
        "def fsync(fd):\n"
        "    os.kill(os.getpid(), signal.SIGTERM)\n"
        "    real_fsync(fd)\n"
        "os.fsync = fsync\n"
        f"fileio.write_atomic({str(path)!r}, 'new')\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 128 + signal.SIGTERM, done.stderr
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.curve"]


def test_ctrl_c_during_a_write_removes_the_temporary_file(tmp_path, monkeypatch):
    path = tmp_path / "a.curve"
    path.write_text("old")

    def interrupted(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(path, "new")
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.curve"]


def test_a_proc_link_to_a_pipe_is_written_into():
    """`-o /dev/stdout` when standard output is a pipe: /proc/self/fd/N names no path."""
    read, write = os.pipe()
    try:
        write_atomic(f"/proc/self/fd/{write}", b"through the pipe")
        os.close(write)
        write = -1
        with os.fdopen(read, "rb") as handle:
            read = -1
            assert handle.read() == b"through the pipe"
    finally:
        for fd in (read, write):
            if fd >= 0:
                os.close(fd)


def test_a_proc_link_to_a_deleted_file_is_written_in_place(tmp_path):
    path = tmp_path / "gone.json"
    path.write_bytes(b"old")
    fd = os.open(path, os.O_RDWR)
    try:
        path.unlink()
        write_atomic(f"/proc/self/fd/{fd}", b"new text")
        assert os.pread(fd, 100, 0) == b"new text"
        assert list(tmp_path.iterdir()) == []
    finally:
        os.close(fd)
