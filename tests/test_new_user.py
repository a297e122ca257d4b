"""What a new user hit (issue 18), one test each: the shell completes what it should, mistypes
get a "did you mean", and the commands say what they did in words that are true."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import targetcurves
from oracle import need_executable, need_module
from targetcurves.cli import main
from targetcurves.core.didyoumean import edit_distance, suggest_code

# ---- bash completion: files, folders and the choices of options ------------------------------

#: Completes the last word of argv[2:] with the script argv[1] as bash would on <Tab>.
_COMPLETE = r"""
source "$1"; shift
COMP_WORDS=("$@"); COMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 ))
COMP_LINE="${COMP_WORDS[*]}"; COMP_POINT=${#COMP_LINE}
function=$(complete -p targetcurves | sed -E 's/.* -F ([^ ]+) .*/\1/')
"$function" targetcurves "${COMP_WORDS[-1]}" "${COMP_WORDS[-2]}"
printf '%s\n' "${COMPREPLY[@]}"
"""


@pytest.fixture(scope="module")
def bash_script(tmp_path_factory) -> Path:
    need_module("shtab", "generates the completion scripts")
    script = tmp_path_factory.mktemp("completion") / "targetcurves.bash"
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "completion", "bash"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    script.write_text(done.stdout)
    return script


def _tab(script: Path, cwd: Path, *words: str) -> set[str]:
    bash = need_executable("bash", "runs the completion script")
    done = subprocess.run(
        [bash, "-c", _COMPLETE, "complete", str(script), "targetcurves", *words],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    return {line for line in done.stdout.splitlines() if line}


def test_bash_completes_files_folders_and_choices(bash_script, tmp_path):
    (tmp_path / "aircraft.graphics").write_text("x = 1\n")
    (tmp_path / "parts").mkdir()
    assert _tab(bash_script, tmp_path, "lint", "") == {"aircraft.graphics", "parts"}
    assert _tab(bash_script, tmp_path, "eval", "air") == {"aircraft.graphics"}
    assert _tab(bash_script, tmp_path, "convert", "aircraft.graphics", "-o", "") == {"aircraft.graphics", "parts"}
    assert _tab(bash_script, tmp_path, "lint", "--plot", "") == {"parts"}  # a folder: folders only
    assert _tab(bash_script, tmp_path, "lint", "--output-format", "sa") == {"sarif"}
    assert _tab(bash_script, tmp_path, "li") == {"lint"}


def test_bash_completes_the_choices_of_converter_options(bash_script, tmp_path):
    assert _tab(bash_script, tmp_path, "convert", "a.graphics", "--animation", "") == {"splines", "samples", "both"}


# ---- did you mean ----------------------------------------------------------------------------


def test_a_mistyped_subcommand_gets_did_you_mean(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["lnt", "x.graphics"])
    assert stop.value.code == 2
    assert "did you mean `lint`?" in capsys.readouterr().err


def test_a_mistyped_long_option_gets_did_you_mean(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["lint", "--outputformat", "json", "x.graphics"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "unrecognized arguments: --outputformat" in err and "did you mean `--output-format`?" in err
    assert err.startswith("usage: targetcurves lint")  # the usage of the subcommand, whose option it is


def test_a_mistyped_code_is_matched_by_edit_distance(capsys):
    assert main(["rule", "TC1O6"]) == 2
    assert "did you mean `TC106`?" in capsys.readouterr().err
    codes = ["TC101", "TC106", "TC116", "TC902"]
    assert suggest_code("tc1o6", codes) == "TC106"  # O for 0, any case
    assert suggest_code("TC9O2", codes) == "TC902"
    assert suggest_code("inputorder", codes, ["input-order"]) == "input-order"
    assert suggest_code("zzz", codes, ["input-order"]) is None
    assert edit_distance("TC106", "TC160") == 1  # neighbours swapped: one slip
    assert edit_distance("kitten", "sitting") == 3


# ---- --show-settings is TOML -----------------------------------------------------------------


def test_show_settings_prints_toml_that_reads_back_as_the_same_settings(tmp_path, monkeypatch, capsys):
    import tomllib

    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text(
        'ignore = ["TC111"]\ndocs-url = "https://x/\\"q\\""\n[per-file-ignores]\n"a b/*.curve" = ["TC106"]\n'
    )
    (tmp_path / "a.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    assert main(["lint", "--show-settings", "a.curve"]) == 0
    shown = capsys.readouterr().out
    settings = tomllib.loads(shown)  # valid TOML, each comment included
    assert "TC111" not in settings["select"] and "TC106" in settings["select"]
    assert settings["docs-url"] == 'https://x/"q"'
    assert settings["per-file-ignores"] == {"a b/*.curve": ["TC106"]}
    # ...and it is a configuration: read back, it resolves to the same settings
    (tmp_path / "targetcurves.toml").write_text(shown)
    assert main(["lint", "--show-settings", "a.curve"]) == 0
    again = tomllib.loads(capsys.readouterr().out)
    assert again == settings


# ---- rule --all -------------------------------------------------------------------------------


def test_rule_all_lists_one_line_a_code_and_verbose_prints_the_pages(capsys):
    from targetcurves.catalogue import catalogue

    assert main(["rule", "--all"]) == 0
    lines = capsys.readouterr().out.splitlines()
    codes = catalogue()
    for entry, line in zip(codes, lines, strict=False):
        assert line.split()[:2] == [entry.code, entry.name] and line.endswith(entry.summary())
    assert len([line for line in lines if line.startswith("TC")]) == len(codes)
    assert main(["rule", "--all", "--verbose"]) == 0
    pages = capsys.readouterr().out
    assert pages.count("\n# TC") + pages.startswith("# TC") == len(codes)


# ---- lint on a folder without files -----------------------------------------------------------


def test_lint_on_a_folder_without_files_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "notes.txt").write_text("not a curve file\n")
    for fmt in ("full", "concise"):
        assert main(["lint", "--no-cache", "--output-format", fmt, "."]) == 0
        out = capsys.readouterr().out
        assert out.startswith("No files found") and "All checks passed" not in out


# ---- Ctrl-C ends --watch quietly ---------------------------------------------------------------


def test_ctrl_c_ends_watch_quietly(tmp_path):
    import os
    import signal
    import threading

    need_module("watchfiles", "the watch extra")
    (tmp_path / "a.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    process = subprocess.Popen(
        [sys.executable, "-m", "targetcurves", "lint", "--no-cache", "--watch", "."],
        cwd=tmp_path,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    guard = threading.Timer(120, process.kill)  # a hang guard: a killed process ends the reads below
    guard.start()
    try:
        said = process.stderr.readline()
        assert "watching for changes" in said
        process.send_signal(signal.SIGINT)
        out, err = process.communicate()
    finally:
        guard.cancel()
    assert process.returncode == 0  # the last run's status: the file is fine
    assert err == "", err  # no traceback, no "interrupted", no watcher's warning
    assert "All checks passed!" in out


# ---- invalid UTF-8 is shown with its line ------------------------------------------------------


@pytest.mark.parametrize("command", [["lint", "--no-cache"], ["format", "--check"], ["curves"]])
def test_invalid_utf8_is_shown_with_its_line_and_a_caret(command, tmp_path, monkeypatch, capsys):
    """docs/format.md: the line, bad bytes as U+FFFD, and a caret under the first."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.graphics").write_bytes(b'a = 1\nname = "caf\xe9"\n')
    main([*command, "bad.graphics"])
    shown = capsys.readouterr()
    text = shown.out + shown.err
    assert "bad.graphics:2:12: TC001 invalid UTF-8 (byte 0xe9 at byte offset 17)" in text
    assert '2 | name = "caf\ufffd"\n  |            ^' in text


# ---- the wiki's single-point Bezier curve through curves JSON ----------------------------------


def test_curves_json_round_trip_of_the_single_point_bezier_curve_keeps_its_findings(tmp_path, capsys):
    source = Path(__file__).resolve().parent.parent / "examples" / "common" / "effects.graphics"
    out_json, back = tmp_path / "effects.curves.json", tmp_path / "effects.graphics"
    assert main(["convert", str(source), "--to", "curves-json", "-o", str(out_json)]) == 0
    assert main(["convert", str(out_json), "--to", "targetware", "-o", str(back)]) == 0
    capsys.readouterr()

    def codes(path: Path) -> list[str]:
        main(["lint", "--no-cache", "--output-format", "json", str(path)])
        import json

        return sorted(f["code"] for f in json.loads(capsys.readouterr().out))

    assert "TC115" not in codes(back)
    assert codes(back) == codes(source) == ["TC116", "TC116"]  # the two of the README, nothing more


# ---- the pre-commit snippets name a revision that a release has -------------------------------


def test_the_pre_commit_snippets_rev_is_the_release_tag_and_their_hooks_exist():
    """The `rev` of every snippet is the release's tag (`v` + the version: CONTRIBUTING.md, the
    release tags it), and every hook it names is in .pre-commit-hooks.yaml."""
    import re
    import tomllib

    root = Path(__file__).resolve().parent.parent
    version = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))["project"]["version"]
    hooks = set(re.findall(r"^- id: (\S+)", (root / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"), re.M))
    found = 0
    for page in [root / "README.md", *sorted((root / "docs").glob("*.md"))]:
        for block in re.findall(r"```yaml\n(.*?)```", page.read_text(encoding="utf-8"), re.S):
            if "targetcurves-" not in block or "rev:" not in block:
                continue
            found += 1
            assert re.search(r"rev: (\S+)", block).group(1) == f"v{version}", page  # type: ignore[union-attr]
            for hook in re.findall(r"id: (targetcurves-\S+)", block):
                assert hook in hooks, (page, hook)
    assert found >= 3


# ---- lint --plot: the titles fit the figure -----------------------------------------------------


@pytest.mark.parametrize("unusable", [False, True])
def test_lint_plot_titles_fit_the_figure(unusable):
    need_module("matplotlib", "draws the plots")
    from types import SimpleNamespace

    from matplotlib.backends.backend_agg import FigureCanvasAgg

    import targetcurves
    from targetcurves.plot import plot_curve_findings

    name = "some_very_long_table_name_for_engines." * 3 + "the_curve_with_a_long_name"
    file = "assets/" + "a_rather_long_folder_name/" * 4 + "aircraft.graphics"
    message = "unknown pre_behaviour `x`; did you mean `cycle`? " * 4
    findings = [SimpleNamespace(code="TC107", message=message, span=None, severity="error")] * 5
    curve = None if unusable else targetcurves.Curve([0.0, 1.0], [0.0, 1.0])
    figure = plot_curve_findings(name, curve, findings, file=file)
    FigureCanvasAgg(figure).draw()
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    box = figure.bbox
    texts = [figure._suptitle] if figure._suptitle is not None else []
    for ax in figure.axes:
        texts += [ax.title, ax._left_title, ax._right_title]
    shown = [t for t in texts if t is not None and t.get_text()]
    assert shown
    for text in shown:
        extent = text.get_window_extent(renderer)
        assert box.x0 - 1 <= extent.x0 and extent.x1 <= box.x1 + 1, (text.get_text(), extent, box)
        assert extent.y1 <= box.y1 + 1, (text.get_text(), extent, box)


# ---- --animation samples says which behaviours the samples lose --------------------------------


def test_samples_warn_per_curve_when_behaviours_past_the_baked_range_are_lost(tmp_path, capsys):
    need_module("pxr", "writes the USD layer")
    source = tmp_path / "fx.graphics"
    source.write_text(
        'wing = { input = { 0, 1, 2 }, output = { 0, 1, 0 }, post_behaviour = "cycle" }\n'
        "flat = { input = { 0, 1 }, output = { 0, 1 } }\n"
        'ramp = { input = { 0, 1 }, output = { 0, 1 }, pre_behaviour = "gradient" }\n'
    )
    out = tmp_path / "fx.usda"
    assert main(["convert", str(source), "--animation", "samples", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "curve `wing`: its post behaviour `cycle` is lost after 2 s" in err
    assert "curve `ramp`: its pre behaviour `gradient` is lost before 0 s" in err
    assert "`flat`" not in err and err.count("TC803") == 2
    # a range reaching past the knots keeps them there; splines (the default) keep them anyway
    assert (
        main(["convert", str(source), "--animation", "samples", "--bake-range", "-5", "10", "-o", str(out), "--force"])
        == 0
    )
    assert "TC803" not in capsys.readouterr().err
    assert main(["convert", str(source), "-o", str(out), "--force"]) == 0
    assert "is lost" not in capsys.readouterr().err


# ---- convert back from USD names its output after the recorded source --------------------------


def test_convert_back_from_usd_names_the_output_after_the_recorded_source(tmp_path, capsys):
    need_module("pxr", "writes and reads the USD layer")
    source = tmp_path / "aircraft.graphics"
    source.write_text("flap = { input = { 0, 1 }, output = { 0, 2 } }\n")
    layer = tmp_path / "plane.usda"
    assert main(["convert", str(source), "-o", str(layer)]) == 0
    back = tmp_path / "back"
    assert main(["convert", str(layer), "--to", "targetware", "-o", f"{back}/"]) == 0
    assert sorted(p.name for p in back.iterdir()) == ["aircraft.graphics"]
    assert targetcurves.loads((back / "aircraft.graphics").read_text()) == targetcurves.loads(source.read_text())
    # a file of that name there already: the layer's own name, nothing replaced
    (back / "aircraft.graphics").write_text("mine = 1\n")
    assert main(["convert", str(layer), "--to", "targetware", "-o", f"{back}/"]) == 0
    assert (back / "aircraft.graphics").read_text() == "mine = 1\n"
    assert (back / "plane.targetware").exists()
    capsys.readouterr()
