"""Includes stay inside their roots, read only regular files of bounded size, and cannot explode:
the security and include-bomb guarantees of docs/format.md (Includes, Limits)."""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from users import as_unprivileged

from targetcurves import Loader, load
from targetcurves.core import reading
from targetcurves.data import loader as loader_module
from targetcurves.data.loader import MAX_SPLICED_ENTRIES

needs_symlinks = pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links here")
needs_fifo = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")


@pytest.fixture
def tree(tmp_path):
    """tmp/proj (the project root) and tmp/outside, with a secret outside."""
    proj = tmp_path / "proj"
    proj.mkdir()
    (proj / "targetcurves.toml").write_text("")
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.graphics").write_text('secret = "outside"')
    return proj


def errors_of(loaded):
    return [(d.code, d.message) for d in loaded.errors]


@pytest.fixture
def opened(monkeypatch):
    """Every path the loader opens, as real paths."""
    paths: list[str] = []
    real_read = reading.read_bytes

    def spy(path, **options):
        paths.append(os.path.realpath(path))
        return real_read(path, **options)

    monkeypatch.setattr(loader_module, "read_bytes", spy)
    return paths


# ---- escapes ------------------------------------------------------------------------------------


@needs_symlinks
def test_dotdot_after_a_linked_folder_reads_what_the_system_resolves_never_outside(tree, opened):
    # proj/x -> proj/sub/deep: the system resolves x/../../secret.graphics to proj/secret.graphics;
    # the text (normpath) would name tmp/secret.graphics, outside. Only the first may be read.
    (tree / "sub" / "deep").mkdir(parents=True)
    os.symlink(tree / "sub" / "deep", tree / "x")
    (tree / "secret.graphics").write_text('secret = "inside"')
    (tree.parent / "secret.graphics").write_text('secret = "outside"')
    main = tree / "main.graphics"
    main.write_text('include "x/../../secret.graphics"')
    loaded = Loader().load(main)
    assert not loaded.errors
    assert loaded.table.to_python() == {"secret": "inside"}
    assert str(tree.parent / "secret.graphics") not in opened
    # it is named by its real path, since the text would name another file
    assert loaded.table.value_span("secret").path == str(tree / "secret.graphics")


@needs_symlinks
def test_dotdot_after_a_linked_folder_that_leads_outside_is_refused(tree, opened):
    # proj/x -> outside/a/b: x/../../secret.graphics is outside/secret.graphics for the system
    deep = tree.parent / "outside" / "a" / "b"
    deep.mkdir(parents=True)
    os.symlink(deep, tree / "x")
    main = tree / "main.graphics"
    main.write_text('include "x/../../secret.graphics"')
    loaded = Loader().load(main)
    assert [code for code, _ in errors_of(loaded)] == ["TC002"]
    assert "resolves outside the allowed folders" in loaded.errors[0].message
    assert opened == [str(main)]


@needs_symlinks
def test_a_link_to_a_device_is_never_read(tree, opened):
    os.symlink("/dev/zero", tree / "zero.graphics")
    main = tree / "main.graphics"
    main.write_text('include "zero.graphics"')
    assert "resolves outside" in Loader().load(main).errors[0].message
    loaded = Loader(allow_outside_roots=True).load(main)
    assert errors_of(loaded) == [("TC002", "included `zero.graphics` is not a regular file (a FIFO, socket or device)")]
    assert opened == [str(main), str(main)]


@needs_fifo
def test_a_fifo_include_is_an_error_not_a_hang(tree):
    os.mkfifo(tree / "pipe.graphics")
    main = tree / "main.graphics"
    main.write_text('include "pipe.graphics"\na = 1')
    loaded = Loader().load(main)
    assert errors_of(loaded) == [("TC002", "included `pipe.graphics` is not a regular file (a FIFO, socket or device)")]
    assert loaded.table.to_python() == {"a": 1}


def test_a_file_swapped_after_the_check_is_not_read(tree, monkeypatch):
    (tree / "part.graphics").write_text("a = 1")
    main = tree / "main.graphics"
    main.write_text('include "part.graphics"')
    real_stat = os.stat

    def stale_stat(path, *args, **kwargs):  # the check saw another file than the one opened
        status = real_stat(path, *args, **kwargs)
        if str(path).endswith("part.graphics"):
            return os.stat_result((status.st_mode, status.st_ino + 1, *tuple(status)[2:]))
        return status

    monkeypatch.setattr(loader_module.os, "stat", stale_stat)
    loaded = Loader().load(main)
    assert errors_of(loaded) == [
        ("TC002", f"cannot read included file `{tree / 'part.graphics'}`: it was replaced while being read")
    ]


# Random trees: folders inside and outside the project, links between them (and to files and
# devices), include paths of names and `..`. Whatever the path, no file outside the roots is read.

_NAMES = ("a", "b", "c", "x")


@st.composite
def trees(draw):
    folders = draw(st.lists(st.sampled_from(["a", "b", "a/b", "b/c", "a/b/c"]), max_size=4, unique=True))
    links = draw(
        st.lists(
            st.tuples(
                st.sampled_from(["x", "a/x", "b/x", "a/b/x", "c"]),
                st.sampled_from(
                    [
                        "../outside",
                        "../outside/o",
                        "a",
                        "a/b",
                        "..",
                        "../..",
                        "/dev/zero",
                        "/dev",
                        "b/c",
                        "../outside/secret.graphics",
                    ]
                ),
            ),
            max_size=3,
        )
    )
    parts = draw(st.lists(st.sampled_from([*_NAMES, "..", "."]), min_size=0, max_size=6))
    name = draw(st.sampled_from(["secret.graphics", "inside.graphics", "zero"]))
    return folders, links, "/".join([*parts, name])


@needs_symlinks
@settings(max_examples=80)
@given(trees())
def test_no_include_path_reads_a_file_outside_the_roots(spec):
    folders, links, include = spec
    base = Path(tempfile.mkdtemp())
    try:
        proj = base / "proj"
        outside = base / "outside"
        for folder in (proj, outside / "o"):
            folder.mkdir(parents=True)
        (proj / "targetcurves.toml").write_text("")
        for secret_folder in (base, outside, outside / "o"):
            (secret_folder / "secret.graphics").write_text('leak = "outside"')
        for folder in folders:
            (proj / folder).mkdir(parents=True, exist_ok=True)
            (proj / folder / "inside.graphics").write_text(f'inside = "{folder}"')
        for where, to in links:
            link = proj / where
            if link.parent.is_dir() and not os.path.lexists(link):
                os.symlink(to if to.startswith("/") else os.path.relpath(proj / to, link.parent), link)
        main = proj / "main.graphics"
        main.write_text(f'include "{include}"\ninclude "{include}"')
        read: list[str] = []
        real_read = reading.read_bytes

        def spy(path, **options):
            read.append(os.path.realpath(path))
            return real_read(path, **options)

        loader_module.read_file_bytes = spy
        try:
            loaded = Loader().load(main)
        finally:
            loader_module.read_file_bytes = real_read
        real_proj = os.path.realpath(proj)
        for path in read:
            assert path.startswith(real_proj + os.sep), (include, links, path)
        assert "leak" not in loaded.table
        assert all(d.code == "TC002" for d in loaded.errors), [d.render() for d in loaded.errors]
    finally:
        shutil.rmtree(base)


# ---- paths the system refuses -------------------------------------------------------------------


def test_an_include_path_longer_than_the_system_allows_is_tc002(tree):
    main = tree / "main.graphics"
    main.write_text(f'include "{"d" * 5000}/x.graphics"\na = 1')
    loaded = Loader().load(main)
    assert [code for code, _ in errors_of(loaded)] == ["TC002"]
    assert "the path is longer than the system allows" in loaded.errors[0].message
    assert loaded.table.to_python() == {"a": 1}


def test_a_folder_that_cannot_be_entered_is_tc002(tree, monkeypatch):
    locked = tree / "locked"
    locked.mkdir()
    (locked / "x.graphics").write_text("x = 1")
    main = tree / "main.graphics"
    main.write_text('include "locked/x.graphics"')
    real_stat = os.stat

    def denied(path, *args, **kwargs):  # as for a user without search permission (not root)
        if "locked" in str(path):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real_stat(path, *args, **kwargs)

    monkeypatch.setattr(loader_module.os, "stat", denied)
    loaded = Loader().load(main)
    assert errors_of(loaded) == [
        ("TC002", f"cannot look for included file `locked/x.graphics` at `{locked / 'x.graphics'}`: Permission denied")
    ]


def test_a_folder_that_cannot_be_entered_for_real():
    # root enters every folder: as `nobody` then (tests/users.py), in a folder nobody can reach
    # (pytest's own temporary folders are root's alone)
    tree = Path(tempfile.mkdtemp(prefix="tc-locked-", dir="/tmp"))
    locked = tree / "locked"
    locked.mkdir()
    (locked / "x.graphics").write_text("x = 1")
    main = tree / "main.graphics"
    main.write_text('include "locked/x.graphics"')
    tree.chmod(0o755)
    main.chmod(0o644)
    locked.chmod(0)
    try:
        errors = as_unprivileged(lambda: [(d.code, d.message) for d in Loader().load(main).errors])
    finally:
        locked.chmod(0o755)
        shutil.rmtree(tree, ignore_errors=True)
    assert [code for code, _ in errors] == ["TC002"]
    assert "Permission denied" in errors[0][1]


def test_a_nul_in_an_include_path_is_tc002(tree):
    main = tree / "main.graphics"
    main.write_text('include "a\\x00b"')
    assert errors_of(Loader().load(main)) == [("TC002", "include path with a NUL character")]


# ---- size ---------------------------------------------------------------------------------------


def test_files_larger_than_the_limit_are_refused_unread(tree, monkeypatch):
    assert reading.MAX_FILE_BYTES == 128 * 1024 * 1024  # as docs/format.md says
    monkeypatch.setattr(reading, "MAX_FILE_BYTES", 1024)
    (tree / "big.graphics").write_text("a = 1\n" * 400)
    main = tree / "main.graphics"
    main.write_text('include "big.graphics"\nb = 2')
    loaded = Loader().load(main)
    assert errors_of(loaded) == [
        (
            "TC002",
            f"cannot read included file `{tree / 'big.graphics'}`: "
            "larger than 1,024 bytes, the most read from one file",
        )
    ]
    assert loaded.table.to_python() == {"b": 2}
    top = Loader().load(tree / "big.graphics")
    assert [d.code for d in top.errors] == ["TC902"] and "the most read from one file" in top.errors[0].message


@needs_fifo
def test_read_file_bytes_refuses_what_is_not_a_regular_file(tmp_path):
    os.mkfifo(tmp_path / "pipe")
    for path, reason in [
        (tmp_path / "pipe", "not a regular file (a FIFO, socket or device)"),
        (Path("/dev/zero"), "not a regular file (a FIFO, socket or device)"),
        (tmp_path, "is a folder, not a file"),
    ]:
        with pytest.raises(OSError) as raised:
            reading.read_bytes(path)
        assert raised.value.strerror == reason
    (tmp_path / "f").write_bytes(b"x" * 2000)
    with pytest.raises(OSError) as raised:
        reading.read_bytes(tmp_path / "f", limit=1000)
    assert raised.value.errno == errno.EFBIG


# ---- include bombs ------------------------------------------------------------------------------


def _chain(root: Path, files: int, includes: int, leaf: str, nested: bool = False) -> Path:
    for i in range(files):
        line = f'include "f{i + 1}.graphics"'
        body = [f"t{j} = {{ {line} }}" if nested else line for j in range(includes)]
        (root / f"f{i}.graphics").write_text("\n".join(body))
    (root / f"f{files}.graphics").write_text(leaf)
    return root / "f0.graphics"


def test_a_bomb_of_keys_collapses_to_its_meaning(tree):
    # 20**6 splices of the same keys: later wins, so the result is the leaf's keys, at once
    loaded = Loader().load(_chain(tree, 6, 20, "a = 1 b = { 1, 2 } c = { x = 1 }"))
    assert not loaded.errors
    assert loaded.table.to_python() == {"a": 1, "b": [1, 2], "c": {"x": 1}}


def test_thirty_files_of_two_includes_finish(tree):
    loaded = Loader().load(_chain(tree, 30, 2, "a = 1 b = { 1, 2 }"))
    assert not loaded.errors and loaded.table.to_python() == {"a": 1, "b": [1, 2]}


def test_nested_tables_of_an_included_file_are_built_once_and_shared(tree):
    loaded = Loader().load(_chain(tree, 10, 2, "a = 1", nested=True))
    assert not loaded.errors
    table = loaded.table
    assert table["t0"] is not table["t1"] and table["t0"]["t0"] is table["t1"]["t0"]
    for _ in range(9):
        table = table["t1"]
    assert table["t0"].to_python() == {"a": 1}


def test_a_bomb_of_nested_tables_stops_at_the_limit_since_walking_it_would_not(tree):
    # 2**30 tables for whoever walks the model (rules, converters), shared or not
    loaded = Loader().load(_chain(tree, 30, 2, "a = 1", nested=True))
    [error] = loaded.errors
    assert error.message.startswith(f"includes splice more than {MAX_SPLICED_ENTRIES:,} entries")
    seen = 0
    stack = [loaded.table]
    while stack:
        table = stack.pop()
        seen += len(table)
        stack.extend(v for v in table.values() if isinstance(v, type(table)))
    assert seen <= MAX_SPLICED_ENTRIES + 100


def test_a_bomb_of_positional_entries_stops_at_the_limit_naming_the_chain(tree):
    loaded = Loader().load(_chain(tree, 6, 20, "1 2 { 3 }"))
    [error] = loaded.errors
    assert error.code == "TC002"
    names = " → ".join(f"f{i}.graphics" for i in range(7))
    assert error.message == (
        f"includes splice more than {MAX_SPLICED_ENTRIES:,} entries into one document "
        f"(each include splices the whole file again): {names}"
    )
    assert error.filename == str(tree / "f5.graphics")
    assert len(error.notes) == 5  # the include chain above f5
    assert loaded.failure_in(loaded.table) is error  # the document is incomplete
    assert len(loaded.table) <= MAX_SPLICED_ENTRIES


def test_warnings_inside_an_included_file_are_reported_once_per_place(tree):
    (tree / "dup.graphics").write_text("k = 1\nk = 2\nv = 1e999")
    main = tree / "main.graphics"
    main.write_text(
        "\n".join(f't{i} = {{ include "dup.graphics" }}' for i in range(5)) + '\ninclude "dup.graphics"' * 3
    )
    loaded = Loader().load(main)
    assert sorted((d.code, d.line) for d in loaded.notes) == [("TC003", 2), ("TC004", 3)]


# Splicing the same file of keys again right after itself is skipped: the result must be what
# a plain later-wins dictionary gives for every sequence of includes and entries.
_KEYS = ("a", "b", "c")
_ops = st.lists(
    st.one_of(
        st.just(("include", None)),
        st.tuples(st.sampled_from(_KEYS), st.one_of(st.none(), st.integers(0, 9))),
    ),
    max_size=8,
)


@settings(max_examples=80)
@given(
    included=st.lists(st.tuples(st.sampled_from(_KEYS), st.one_of(st.none(), st.integers(0, 9))), max_size=5), main=_ops
)
def test_repeated_splices_of_keys_mean_what_later_wins_says(included, main):
    def text(ops):
        return "\n".join(
            'include "d.graphics"' if key == "include" else f"{key} = {'nil' if value is None else value}"
            for key, value in ops
        )

    expected: dict = {}
    for key, value in main:
        for k, v in included if key == "include" else [(key, value)]:
            if v is None:
                expected.pop(k, None)
            else:
                expected[k] = v
    base = Path(tempfile.mkdtemp())
    try:
        (base / "targetcurves.toml").write_text("")
        (base / "d.graphics").write_text(text(included))
        (base / "main.graphics").write_text(text(main))
        table = load(base / "main.graphics")
    finally:
        shutil.rmtree(base)
    assert (table.to_python() if len(table) else {}) == expected
