"""The lint cache: hits, misses, invalidation by content, configuration, included files and
the linter itself; a broken or unwritable cache never fails a run."""

from __future__ import annotations

import json
import os
import time

import pytest

from lint_support import BAD_ORDER, GOOD, MISSPELT, lint, write
from targetcurves.lint import LintOptions, cache, engine, lint_paths


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()  # the project root
    write(
        tmp_path,
        {
            "a.curve": BAD_ORDER,
            "b.curve": MISSPELT,
            "uses.graphics": 'fx = {\n  include "shared.curves"\n}\n',
            "shared.curves": GOOD,
        },
    )
    return tmp_path


def run(**options):
    report = lint_paths(["."], LintOptions(**options))
    hits = {r.path: r.from_cache for r in report.results}
    return report, hits


def test_second_run_hits_and_gives_the_same_findings(here):
    first, hits = run()
    assert not any(hits.values())
    second, hits = run()
    assert all(hits.values()) and len(hits) == 4
    assert second.findings == first.findings
    folder = here / ".targetcurves_cache"
    assert (folder / ".gitignore").read_text().strip().endswith("*")
    assert (folder / "CACHEDIR.TAG").read_text().startswith("Signature: 8a477f597d28d172789f06886806bc55")


def test_the_cache_is_written_without_syncing_the_disk(here, monkeypatch):
    """A cache that a crash leaves old or empty is ignored: its writing skips the syncs, most
    of a small lint's writing time (docs/lint.md#cache); what the user named is still synced."""
    synced = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real(fd))[1])
    run()
    assert (here / ".targetcurves_cache" / "lint-v2.json").is_file() and synced == []
    from targetcurves.core.fileio import write_atomic

    write_atomic(here / "a.curve", GOOD)
    assert synced


def test_content_change_misses(here):
    run()
    write(here, {"a.curve": GOOD})
    report, hits = run()
    assert hits == {"a.curve": False, "b.curve": True, "shared.curves": True, "uses.graphics": True}
    assert [f.code for f in report.findings] == ["TC111"]


def test_included_file_change_misses_for_its_includer(here):
    run()
    write(here, {"shared.curves": BAD_ORDER})
    report, hits = run()
    assert hits == {"a.curve": True, "b.curve": True, "shared.curves": False, "uses.graphics": False}
    assert [(f.path, f.code) for f in report.findings] == [
        ("a.curve", "TC106"),
        ("b.curve", "TC111"),
        ("shared.curves", "TC106"),
    ]
    # cached again, with the finding inside the included file named after that file
    again, hits = run()
    assert all(hits.values()) and again.findings == report.findings


def test_configuration_change_misses(here):
    run()
    write(here, {"targetcurves.toml": 'ignore = ["TC111"]\n'})
    report, hits = run()
    assert not any(hits.values())
    assert [f.code for f in report.findings] == ["TC106"]
    # a setting that does not change results (an exclude) keeps the entries
    write(here, {"targetcurves.toml": 'ignore = ["TC111"]\nextend-exclude = ["nothing"]\n'})
    assert all(run()[1].values())


def test_command_line_selection_is_part_of_the_key(here):
    run()
    report, hits = run(overrides={"select": ["TC111"]})
    assert not any(hits.values()) and [f.code for f in report.findings] == ["TC111"]


def test_a_new_linter_misses(here, monkeypatch):
    run()
    cache.linter_fingerprint.cache_clear()
    monkeypatch.setattr("targetcurves.__version__", "999.0")
    try:
        assert not any(run()[1].values())
    finally:
        monkeypatch.undo()
        cache.linter_fingerprint.cache_clear()


def test_an_installed_linter_is_known_by_its_record(tmp_path, monkeypatch):
    """An installed copy (its dist-info beside it) is fingerprinted by its RECORD alone, which
    every install writes anew: no walk over its source files (docs/lint.md#cache)."""
    import targetcurves

    package = tmp_path / "site-packages" / "targetcurves"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("")
    record = tmp_path / "site-packages" / f"targetcurves-{targetcurves.__version__}.dist-info" / "RECORD"
    record.parent.mkdir()
    record.write_text("targetcurves/__init__.py,sha256=one,0\n")
    monkeypatch.setattr(targetcurves, "__file__", str(package / "__init__.py"))
    monkeypatch.setattr(cache.os, "walk", lambda *a, **k: pytest.fail("walked the installed package"))
    try:
        cache.linter_fingerprint.cache_clear()
        first = cache.linter_fingerprint()
        cache.linter_fingerprint.cache_clear()
        assert cache.linter_fingerprint() == first
        record.write_text("targetcurves/__init__.py,sha256=another,0\n")  # installed again
        cache.linter_fingerprint.cache_clear()
        assert cache.linter_fingerprint() != first
    finally:
        monkeypatch.undo()
        cache.linter_fingerprint.cache_clear()


def test_include_errors_are_not_cached(here):
    write(here, {"uses.graphics": 'include "missing.curves"\n'})
    run()
    assert run()[1]["uses.graphics"] is False


@pytest.mark.parametrize(
    "content",
    [
        "garbage{",
        "[]",
        '{"format": 2, "entries": []}',
        '{"format": 2, "entries": {"x": 1}}',
        '{"format": 1, "entries": {}}',
    ],
)
def test_a_corrupt_cache_is_ignored_and_replaced(here, content):
    run()
    data_file = here / ".targetcurves_cache" / "lint-v2.json"
    entries = json.loads(data_file.read_text())["entries"]
    data_file.write_text(content)
    report, hits = run()
    assert not any(hits.values()) and len(report.findings) == 2
    assert json.loads(data_file.read_text())["entries"].keys() == entries.keys()


def test_a_tampered_entry_is_a_miss_not_a_crash(here):
    run()
    data_file = here / ".targetcurves_cache" / "lint-v2.json"
    data = json.loads(data_file.read_text())
    for entry in data["entries"].values():
        entry["findings"] = [["not", "a", "record"]]
    data_file.write_text(json.dumps(data))
    report, hits = run()
    assert not any(hits.values()) and len(report.findings) == 2


def test_an_unwritable_cache_is_ignored(here, capsys):
    write(here, {"blocker": "a file where the cache folder should go"})
    result = lint(capsys, "--cache-dir", "blocker/cache", "--output-format", "concise", ".")
    assert result.code == 1 and "TC106" in result.out and result.err == ""


def test_no_cache_reads_and_writes_nothing(here):
    run(cache=False)
    assert not (here / ".targetcurves_cache").exists()


def test_cache_dir_option_and_environment(here, monkeypatch):
    run(cache_dir=str(here / "elsewhere"))
    assert (here / "elsewhere" / "lint-v2.json").is_file()
    monkeypatch.setenv("TARGETCURVES_CACHE_DIR", str(here / "fromenv"))
    run()
    assert (here / "fromenv" / "lint-v2.json").is_file()


def test_fix_relints_a_cached_file_with_fixes(here):
    run()
    report, hits = run(fix=True)
    assert hits["b.curve"] is False and hits["a.curve"] is True
    assert report.fixed == 1 and "pre_behaviour" in (here / "b.curve").read_text()


def test_entries_of_deleted_files_are_dropped(here):
    run()
    (here / "b.curve").unlink()
    write(here, {"a.curve": GOOD})
    run()
    entries = json.loads((here / ".targetcurves_cache" / "lint-v2.json").read_text())["entries"]
    assert {name.rsplit("/", 1)[-1] for name in entries} == {"a.curve", "uses.graphics", "shared.curves"}


def _age(path, seconds=60):
    """Make a file's modification time `seconds` old (as files are, between edits)."""
    old = time.time_ns() - seconds * 1_000_000_000
    os.utime(path, ns=(old, old))


def test_unchanged_old_files_are_not_read_again(here, monkeypatch):
    for path in here.glob("*.*"):
        _age(path)
    run()
    reads = []
    real = engine.read_stamped
    monkeypatch.setattr(engine, "read_stamped", lambda p: reads.append(p) or real(p))
    report, hits = run()
    assert all(hits.values()) and reads == []  # size and time answered
    assert [f.code for f in report.findings] == ["TC106", "TC111"]


def test_a_change_that_keeps_size_and_time_is_seen_while_the_stamp_is_fresh(here):
    # git's "racy" case: written again within the same clock tick as it was hashed
    path = here / "a.curve"
    run()
    status = path.stat()
    path.write_text(BAD_ORDER.replace("1, 0", "2, 0"))  # same size
    os.utime(path, ns=(status.st_atime_ns, status.st_mtime_ns))  # same time
    report, hits = run()
    assert hits["a.curve"] is False
    assert "input 2 (0) is less than input 1 (2)" in [f.message for f in report.findings][0]


def test_a_file_hashed_again_unchanged_gets_a_trusted_stamp(here, monkeypatch):
    run()  # the files were just written: their stamps are too fresh to be trusted
    for path in here.glob("*.*"):
        _age(path)  # a new time, the same bytes: read and hashed again, found unchanged
    report, hits = run()
    assert all(hits.values())
    entries = json.loads((here / ".targetcurves_cache" / "lint-v2.json").read_text())["entries"]
    assert entries[str(here / "a.curve")]["stamp"][1] == (here / "a.curve").stat().st_mtime_ns
    reads = []
    real = engine.read_stamped
    monkeypatch.setattr(engine, "read_stamped", lambda p: reads.append(p) or real(p))
    assert all(run()[1].values()) and reads == []


def test_a_new_file_shadowing_an_include_misses(here, capsys):
    write(
        here,
        {
            "targetcurves.toml": 'include-roots = ["shared"]\n',
            "assets/uses.graphics": 'fx = {\n  include "x.graphics"\n}\n',
            "shared/x.graphics": GOOD,
        },
    )
    args = ("--cache-dir", str(here / "cache"), "--output-format", "concise", "assets/uses.graphics")
    first = lint(capsys, *args)
    assert first.code == 0 and "All checks passed!" in first.out
    assert lint(capsys, *args).out == first.out
    entries = json.loads((here / "cache" / "lint-v2.json").read_text())["entries"]
    assert entries[str(here / "assets" / "uses.graphics")]["probes"] == [str(here / "assets" / "x.graphics")]
    # a file now found first for the include, beside the including file
    write(here, {"assets/x.graphics": BAD_ORDER})
    second = lint(capsys, *args)
    assert second.code == 1 and f"{os.path.join('assets', 'x.graphics')}:1:14: TC106" in second.out
    # and that result is cached in turn, with the file it now depends on
    assert lint(capsys, *args).out == second.out


def test_probes_keep_an_unchanged_run_a_hit(here):
    write(
        here,
        {
            "targetcurves.toml": 'include-roots = ["shared"]\n',
            "uses.graphics": 'include "x.curves"\n',
            "shared/x.curves": GOOD,
        },
    )
    run()
    report, hits = run()
    assert all(hits.values())
    hit = next(r for r in report.results if r.path == "uses.graphics")
    assert hit.probes == [str(here / "x.curves")]


def test_an_entry_without_probes_is_a_miss(here):
    run()
    data_file = here / ".targetcurves_cache" / "lint-v2.json"
    data = json.loads(data_file.read_text())
    for entry in data["entries"].values():
        del entry["probes"]  # as written before probes were recorded
    data_file.write_text(json.dumps(data))
    assert not any(run()[1].values())


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links here")
def test_re_pointing_a_linked_include_folder_misses_even_with_the_same_bytes(here):
    # uses -> lib/x.curves, lib a link to v1 then to v2: the same bytes in both, other files
    for version in ("v1", "v2"):
        (here / "versions" / version).mkdir(parents=True)
        (here / "versions" / version / "x.curves").write_text(GOOD)
    os.symlink(here / "versions" / "v1", here / "lib")
    write(here, {"via.graphics": 'fx = {\n  include "lib/x.curves"\n}\n'})
    run()
    report, hits = run()
    assert hits["via.graphics"]
    entries = json.loads((here / ".targetcurves_cache" / "lint-v2.json").read_text())["entries"]
    assert entries[str(here / "via.graphics")]["places"] == {
        str(here / "lib/x.curves"): str(here / "versions/v1/x.curves")
    }
    os.unlink(here / "lib")
    os.symlink(here / "versions" / "v2", here / "lib")
    _, hits = run()
    assert hits["via.graphics"] is False


def test_a_file_replaced_by_one_with_the_same_size_and_time_is_read_again(here, monkeypatch):
    for path in here.glob("*.*"):
        _age(path)
    run()
    status = (here / "a.curve").stat()
    replacement = here / "new.tmp"
    replacement.write_text(BAD_ORDER.replace("1, 0", "2, 0"))  # same size
    os.utime(replacement, ns=(status.st_atime_ns, status.st_mtime_ns))  # same time
    os.replace(replacement, here / "a.curve")  # another inode (and change time)
    reads = []
    real = engine.read_stamped
    monkeypatch.setattr(engine, "read_stamped", lambda p: reads.append(p) or real(p))
    report, hits = run()
    assert hits["a.curve"] is False and any(p.endswith("a.curve") for p in reads)
    assert "input 2 (0) is less than input 1 (2)" in [f.message for f in report.findings][0]
