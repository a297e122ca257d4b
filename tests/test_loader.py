"""Includes (docs/format.md#includes): splicing, resolution order, and every include error with the statement's
position and the chain of files; duplicate keys and `nil` across files."""

from __future__ import annotations

import os

import pytest

from targetcurves import Loader, ParseError, load, loads
from targetcurves.data.loader import MAX_INCLUDE_DEPTH


@pytest.fixture
def project(tmp_path):
    root = tmp_path / "project"
    root.mkdir()
    (root / "targetcurves.toml").write_text("")

    def write(name: str, text: str):
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path

    write.root = root
    return write


def load_all(path, **options):
    return Loader(**options).load(path)


def only_error(loaded):
    assert len(loaded.errors) == 1, [d.render() for d in loaded.errors]
    return loaded.errors[0]


# ---- splicing ---------------------------------------------------------------------------------


def test_include_splices_at_the_statement(project):
    project("parts/common.graphics", '20\n21\nshared = "common"\nmode = "default"')
    main = project("main.graphics", '10\ninclude "parts/common.graphics"\n30\nmode = "mine"')
    assert load(main).to_python() == {1: 10, 2: 20, 3: 21, 4: 30, "shared": "common", "mode": "mine"}


def test_include_inside_a_sub_table(project):
    project("rows.graphics", "2, 3")
    project("settings.graphics", "speed = 2")
    main = project("main.graphics", 't = { 1, include "rows.graphics" 4 }\ns = { include "settings.graphics" }')
    assert load(main).to_python() == {"t": [1, 2, 3, 4], "s": {"speed": 2}}


def test_later_entries_override_included_keys_and_includes_override_earlier_ones(project):
    project("defaults.graphics", "a = 1\nb = 1")
    main = project("main.graphics", 'a = 0\ninclude "defaults.graphics"\nb = 2')
    assert load(main).to_python() == {"a": 1, "b": 2}


def test_nil_removes_an_included_key(project):
    project("defaults.graphics", "a = 1\nb = 1")
    main = project("main.graphics", 'include "defaults.graphics"\na = nil')
    assert load(main).to_python() == {"b": 1}


def test_includes_nest_and_each_resolves_from_its_own_folder(project):
    project("a/b/leaf.graphics", "leaf = true")
    project("a/mid.graphics", 'include "b/leaf.graphics"\nmid = true')
    main = project("main.graphics", 'include "a/mid.graphics"')
    assert load(main).to_python() == {"leaf": True, "mid": True}


def test_a_file_included_twice_is_parsed_once(project):
    project("row.graphics", "1, 2")
    main = project("main.graphics", 'a = { include "row.graphics" }\nb = { include "row.graphics" }')
    loaded = load_all(main)
    assert loaded.table.to_python() == {"a": [1, 2], "b": [1, 2]}
    assert len(loaded.documents) == 2
    assert loaded.table["a"].value_span(2).path == loaded.table["b"].value_span(2).path


def test_spans_of_included_values_name_their_file(project):
    other = project("other.graphics", "\n\nspeed = { 1, 2.5 }")
    main = project("main.graphics", 'include "other.graphics"')
    span = load(main)["speed"].value_span(2)
    assert (span.path, span.line, span.column, span.text) == (str(other), 3, 14, "2.5")


def test_loads_resolves_includes_from_the_given_path(project):
    project("sub/x.graphics", "x = 1")
    assert loads('include "sub/x.graphics"', path=project.root / "main.graphics").to_python() == {"x": 1}


# ---- resolution order -------------------------------------------------------------------------


def test_resolution_order_folder_then_include_roots_in_order(project):
    first = project("roots/first/shared.graphics", 'from = "first"')
    project("roots/second/shared.graphics", 'from = "second"')
    project("roots/second/only_second.graphics", "second = true")
    main = project("main.graphics", 'include "shared.graphics"\ninclude "only_second.graphics"')
    roots = [first.parent, project.root / "roots/second"]
    assert load(main, include_roots=roots).to_python() == {"from": "first", "second": True}
    assert load(main, include_roots=roots[::-1]).to_python() == {"from": "second", "second": True}
    project("shared.graphics", 'from = "beside"')
    assert load(main, include_roots=roots).to_python() == {"from": "beside", "second": True}


def test_probes_are_the_places_looked_in_before_the_file_found(project):
    project("roots/first/other.graphics", "other = 1")
    project("roots/second/shared.graphics", 'from = "second"')
    project("beside.graphics", "beside = true")
    main = project("main.graphics", 'include "shared.graphics"\ninclude "beside.graphics"\ninclude "shared.graphics"')
    roots = [project.root / "roots/first", project.root / "roots/second"]
    loaded = load_all(main, include_roots=roots)
    assert not loaded.errors and loaded.table.to_python() == {"from": "second", "beside": True}
    # each once, absolute; nothing for `beside.graphics`, found at the first place
    assert loaded.probes == [str(project.root / "shared.graphics"), str(project.root / "roots/first/shared.graphics")]


def test_probes_of_an_include_not_found_are_every_place(project, monkeypatch):
    project("sub/inner.graphics", 'include "../missing.graphics"')
    main = project("main.graphics", 'include "sub/inner.graphics"')
    monkeypatch.chdir(project.root)
    loaded = Loader(include_roots=["roots"]).load("main.graphics")
    assert [d.code for d in loaded.errors] == ["TC002"]
    # made absolute but not normalised: `..` is resolved by the system, as when it was probed
    assert loaded.probes == [
        str(project.root / "sub/../missing.graphics"),
        str(project.root / "roots/../missing.graphics"),
    ]
    assert Loader().load(main).probes == [str(project.root / "sub/../missing.graphics")]


def test_no_probes_without_includes_or_when_found_beside(project):
    project("part.graphics", "x = 1")
    assert load_all(project("main.graphics", 'include "part.graphics"')).probes == []
    assert Loader().loads("x = 1").probes == []


def test_include_roots_outside_the_project_are_allowed(tmp_path, project):
    outside = tmp_path / "library"
    outside.mkdir()
    (outside / "lib.graphics").write_text("lib = 1")
    main = project("main.graphics", 'include "lib.graphics"')
    assert load(main, include_roots=[outside]).to_python() == {"lib": 1}


# ---- errors -------------------------------------------------------------------------------------


def test_not_found(project):
    main = project("main.graphics", 'a = 1\n  include "missing.graphics"\nb = 2')
    loaded = load_all(main, include_roots=[project.root / "roots"])
    error = only_error(loaded)
    assert (error.code, error.line, error.column) == ("TC002", 2, 3)
    assert error.message == (
        f"included file `missing.graphics` not found (looked in {project.root}, {project.root / 'roots'})"
    )
    assert loaded.table.to_python() == {"a": 1, "b": 2}  # the rest still loads


def test_errors_in_an_included_file_name_the_chain(project):
    project("c.graphics", "x = +1")
    project("b.graphics", 'include "c.graphics"')
    main = project("main.graphics", '\ninclude "b.graphics"')
    error = only_error(load_all(main))
    assert (error.filename, error.line, error.column) == (str(project.root / "c.graphics"), 1, 5)
    assert error.notes == (
        f"in the file included at {project.root / 'b.graphics'}:1:1",
        f"in the file included at {main}:2:1",
    )
    assert "= in the file included at" in error.render()


def test_include_error_deep_in_the_chain(project):
    project("b.graphics", 'include "nowhere.graphics"')
    main = project("main.graphics", 'x = { include "b.graphics" }')
    error = only_error(load_all(main))
    assert (error.filename, error.line, error.column) == (str(project.root / "b.graphics"), 1, 1)
    assert error.notes == (f"in the file included at {main}:1:7",)


@pytest.mark.parametrize("names", [["self"], ["a", "b"], ["a", "b", "c"]])
def test_include_cycle(project, names):
    for name, following in zip(names, names[1:] + names[:1], strict=True):
        project(f"{name}.graphics", f'v_{name} = 1\ninclude "{following}.graphics"')
    error = only_error(load_all(project.root / f"{names[0]}.graphics"))
    assert (error.code, error.line, error.column) == ("TC002", 2, 1)
    assert error.filename == str(project.root / f"{names[-1]}.graphics")
    chain = " → ".join(f"{n}.graphics" for n in names + names[:1])
    assert error.message == f"include cycle: {chain}"
    assert len(error.notes) == len(names) - 1


def test_include_depth(project):
    count = MAX_INCLUDE_DEPTH + 3
    for i in range(count):
        project(f"d{i}.graphics", f'level_{i} = {i}\ninclude "d{i + 1}.graphics"')
    project(f"d{count}.graphics", "end_ = true")
    loaded = load_all(project.root / "d0.graphics")
    error = only_error(loaded)
    assert error.message == f"includes nested deeper than {MAX_INCLUDE_DEPTH} files"
    assert error.filename == str(project.root / f"d{MAX_INCLUDE_DEPTH}.graphics")
    assert (error.line, error.column) == (2, 1)
    assert len(error.notes) == 8 and "more includes" in error.notes[5]  # a long chain is shortened
    assert loaded.table[f"level_{MAX_INCLUDE_DEPTH}"] == MAX_INCLUDE_DEPTH
    assert f"level_{MAX_INCLUDE_DEPTH + 1}" not in loaded.table


def test_include_depth_just_inside_the_limit(project):
    for i in range(MAX_INCLUDE_DEPTH):
        project(f"d{i}.graphics", f'include "d{i + 1}.graphics"')
    project(f"d{MAX_INCLUDE_DEPTH}.graphics", "deepest = true")
    assert load(project.root / "d0.graphics").to_python() == {"deepest": True}


def test_escape_of_the_allowed_roots_is_refused(tmp_path, project):
    (tmp_path / "elsewhere.graphics").write_text("x = 1")
    main = project("main.graphics", '\n\tinclude "../elsewhere.graphics"')
    error = only_error(load_all(main))
    assert (error.code, error.line, error.column) == ("TC002", 2, 2)
    assert error.message.startswith("include `../elsewhere.graphics` resolves outside the allowed folders")
    assert load(main, allow_outside_roots=True).to_python() == {"x": 1}


def test_dot_dot_inside_the_project_is_fine(project):
    project("shared/x.graphics", "x = 1")
    main = project("sub/main.graphics", 'include "../shared/x.graphics"')
    assert load(main).to_python() == {"x": 1}


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symlinks")
def test_a_symlink_out_of_the_roots_is_refused(tmp_path, project):
    (tmp_path / "secret.graphics").write_text("x = 1")
    os.symlink(tmp_path / "secret.graphics", project.root / "link.graphics")
    main = project("main.graphics", 'include "link.graphics"')
    assert "outside the allowed folders" in only_error(load_all(main)).message


def test_absolute_path_is_refused(tmp_path, project):
    target = tmp_path / "abs.graphics"
    target.write_text("x = 1")
    main = project("main.graphics", f'include "{target.as_posix()}"')
    error = only_error(load_all(main))
    assert (error.line, error.column) == (1, 1)
    assert error.message.startswith(f"absolute include path `{target.as_posix()}` is refused")
    assert load(main, allow_outside_roots=True).to_python() == {"x": 1}


def test_empty_include_path(project):
    main = project("main.graphics", 'include ""')
    assert only_error(load_all(main)).message == "include of an empty file name"


def test_include_of_a_folder_or_unreadable_file(project):
    (project.root / "folder.graphics").mkdir()
    main = project("main.graphics", 'include "folder.graphics"')
    assert "not found" in only_error(load_all(main)).message


def test_nesting_limit_counts_included_files(project):
    project("inner.graphics", "b = " + "{" * 251 + "}" * 251)
    main = project("main.graphics", "a = " + "{" * 6 + 'include "inner.graphics"' + "}" * 6)
    error = only_error(load_all(main))
    assert error.message == "tables nested deeper than 256 levels (counting included files)"
    assert (error.filename, error.line, error.column) == (str(project.root / "inner.graphics"), 1, 5 + 250)
    assert error.notes == (f"in the file included at {main}:1:11",)
    project("inner.graphics", "b = " + "{" * 250 + "}" * 250)
    load(main)  # 6 + 250 = 256: just inside


def test_nesting_limit_counts_number_tables_across_includes(project):
    project("inner.graphics", "b = {{1, 2}}")
    main = project("main.graphics", "a = " + "{" * 255 + 'include "inner.graphics"' + "}" * 255)
    assert "deeper than 256" in only_error(load_all(main)).message
    project("main.graphics", "a = " + "{" * 254 + 'include "inner.graphics"' + "}" * 254)
    load(main)


def test_unreadable_top_file_is_tc902_not_a_traceback(tmp_path):
    loaded = Loader().load(tmp_path / "missing.graphics")
    assert loaded.errors[0].code == "TC902" and "cannot read the file" in loaded.errors[0].message
    with pytest.raises(FileNotFoundError) as raised:
        load(tmp_path / "missing.graphics")
    assert isinstance(raised.value, ParseError)  # both ways of catching a failed load see it
    assert raised.value.diagnostics[0].code == "TC902"
    assert str(raised.value).endswith("TC902 cannot read the file: No such file or directory")
    assert "is a folder" in Loader().load(tmp_path).errors[0].message
    with pytest.raises(IsADirectoryError):
        load(tmp_path)


def test_invalid_utf8_in_an_included_file(project):
    (project.root / "bad.graphics").write_bytes(b'x = "\xff"')
    main = project("main.graphics", 'include "bad.graphics"')
    error = only_error(load_all(main))
    assert (error.filename, error.line, error.column) == (str(project.root / "bad.graphics"), 1, 6)
    assert error.notes == (f"in the file included at {main}:1:1",)


# ---- duplicate keys -----------------------------------------------------------------------------


def test_duplicate_keys_in_one_table_are_warnings(project):
    main = project("main.graphics", 'a = 1\nb = { x = 1, "x" = 2 }\na = 3\n[1] = 4\n5')
    loaded = load_all(main)
    assert not loaded.errors
    notes = [(d.code, d.severity, d.line, d.column, d.message, d.notes) for d in loaded.notes]
    assert notes == [
        (
            "TC003",
            "warning",
            2,
            14,
            "key `x` is given twice in one table; the later value wins",
            ("first given at line 2, column 7",),
        ),
        (
            "TC003",
            "warning",
            3,
            1,
            "key `a` is given twice in one table; the later value wins",
            ("first given at line 1, column 1",),
        ),
        (
            "TC003",
            "warning",
            5,
            1,
            "key `[1]` is given twice in one table; the later value wins",
            ("first given at line 4, column 1",),
        ),
    ]
    assert loaded.table.to_python() == {1: 5, "a": 3, "b": {"x": 2}}


def test_overriding_a_key_of_an_included_file_is_no_warning(project):
    project("defaults.graphics", "a = 1")
    main = project("main.graphics", 'include "defaults.graphics"\na = 2')
    loaded = load_all(main)
    assert loaded.notes == [] and loaded.table["a"] == 2


def test_duplicate_inside_an_included_file_is_reported_there(project):
    inner = project("inner.graphics", "a = 1\na = 2")
    main = project("main.graphics", 'include "inner.graphics"')
    (note,) = load_all(main).notes
    assert (note.code, note.filename, note.line) == ("TC003", str(inner), 2)


def test_a_loader_that_does_not_follow_includes_notes_them(tmp_path):
    (tmp_path / "other.graphics").write_text("b = 2\n")
    main = tmp_path / "main.graphics"
    main.write_text('a = 1\ninclude "other.graphics"\nt = { include "missing.graphics" }\n')
    loaded = Loader(follow_includes=False).load(main)
    assert not loaded.errors  # a missing file is not looked for
    assert loaded.table.to_python() == {"a": 1, "t": []}
    assert loaded.includes == ["other.graphics", "missing.graphics"]
    followed = Loader().load(main)
    assert followed.table.get("b") == 2 and followed.includes == []
