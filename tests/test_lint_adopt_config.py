"""Configuration for adopting the linter (issue 15): `extend`, `--config PATH` and
`--config KEY=VALUE`, `--show-settings`, `--show-files`; bad settings are exit 2 naming them
(invalid globs, NUL bytes); `--jobs` is capped."""

from __future__ import annotations

import pytest

from lint_support import BAD_ORDER, MISSPELT, lint, write
from targetcurves.lint.config import ConfigError, ConfigResolver
from targetcurves.settings.format import FormatConfig


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_extend_takes_the_base_then_ours(here, capsys):
    write(
        here,
        {
            "base.toml": 'ignore = ["TC111"]\nextend-exclude = ["vendor"]\n[format]\nindent = 2\nline-length = 80\n',
            "proj/targetcurves.toml": 'extend = "../base.toml"\nextend-select = ["TC111"]\nignore = ["TC106"]\n'
            "[format]\nline-length = 100\n",
            "proj/a.curve": BAD_ORDER,
            "proj/b.curve": MISSPELT,
            "proj/vendor/c.curve": MISSPELT,
        },
    )
    run = lint(capsys, "--output-format", "json", "proj")
    # ours: TC106 ignored; the base's `ignore = [TC111]` comes first, our extend-select over it
    assert run.codes == ["TC111"]  # b.curve's; vendor/ is excluded by the base's extend-exclude
    assert "vendor" not in run.out
    options = FormatConfig(ConfigResolver()).for_file(here / "proj" / "a.curve")
    assert (options.indent, options.line_length) == ("  ", 100)


def test_extend_paths_are_relative_to_each_file(here):
    write(
        here,
        {"shared/base.toml": 'include-roots = ["lib"]\n', "proj/targetcurves.toml": 'extend = "../shared/base.toml"\n'},
    )
    settings = ConfigResolver().for_folder(here / "proj")
    assert settings.include_roots == (str((here / "shared" / "lib").resolve()),)
    assert settings.chain == (str(here / "proj" / "../shared/base.toml"), str(here / "proj" / "targetcurves.toml"))


def test_an_extend_cycle_is_an_error(here, capsys):
    write(
        here,
        {
            "a.toml": 'extend = "b.toml"\n',
            "b.toml": 'extend = "a.toml"\n',
            "p/targetcurves.toml": 'extend = "../a.toml"\n',
            "p/x.curve": BAD_ORDER,
        },
    )
    run = lint(capsys, "p")
    assert run.code == 2 and "`extend` makes a cycle" in run.err and "a.toml" in run.err


def test_extending_a_missing_file_names_both(here, capsys):
    write(here, {"targetcurves.toml": 'extend = "nowhere.toml"\n', "x.curve": BAD_ORDER})
    run = lint(capsys, ".")
    assert run.code == 2 and "nowhere.toml does not exist" in run.err and "targetcurves.toml" in run.err


def test_config_key_value_overrides_the_file(here, capsys):
    write(here, {"targetcurves.toml": 'select = ["TC106"]\n', "a.curve": MISSPELT, "b.curve": BAD_ORDER})
    assert lint(capsys, "--output-format", "json", ".").codes == ["TC106"]
    run = lint(capsys, "--output-format", "json", "--config", 'select = ["TC111"]', ".")
    assert run.codes == ["TC111"]
    # a dedicated flag wins over --config KEY=VALUE, as in ruff
    run = lint(capsys, "--output-format", "json", "--config", 'select = ["TC111"]', "--select", "TC106", ".")
    assert run.codes == ["TC106"]


def test_config_path_and_settings_together(here, capsys):
    write(here, {"elsewhere.toml": 'select = ["TC106", "TC111"]\n', "a.curve": MISSPELT, "b.curve": BAD_ORDER})
    run = lint(capsys, "--output-format", "json", "--config", "elsewhere.toml", "--config", 'ignore = ["TC106"]', ".")
    assert run.codes == ["TC111"]


@pytest.mark.parametrize(
    "value, message",
    [
        ("select = [", "neither a configuration file nor a setting in TOML"),
        ("no-such-setting = 1", "unknown setting `no-such-setting`"),
        ('extend = "x.toml"', "belongs in a configuration file"),
        ('exclude = ["a\\u0000b"]', "NUL byte"),
        ('exclude = ["[abc"]', "invalid glob '[abc'"),
        ('per-file-ignores = { "x{a,{b}}" = ["TC106"] }', "alternatives do not nest"),
    ],
)
def test_bad_config_settings_are_usage_errors(here, capsys, value, message):
    write(here, {"a.curve": BAD_ORDER})
    run = lint(capsys, "--config", value, ".")
    assert run.code == 2 and message in run.err, run.err


def test_nul_and_bad_globs_in_a_file_name_the_setting(here, capsys):
    write(here, {"targetcurves.toml": 'extend-exclude = ["ok", "bad{"]\n', "a.curve": BAD_ORDER})
    run = lint(capsys, ".")
    assert run.code == 2 and "targetcurves.toml" in run.err and "`extend-exclude`" in run.err
    write(here, {"targetcurves.toml": 'include-roots = ["a\\u0000"]\n'})
    run = lint(capsys, ".")
    assert run.code == 2 and "`include-roots`" in run.err and "NUL" in run.err


def test_show_settings_says_where_each_comes_from(here, capsys):
    write(
        here,
        {
            "base.toml": 'ignore = ["TC111"]\n',
            "targetcurves.toml": 'extend = "base.toml"\ndocs-url = "https://x/"\n',
            "a.curve": BAD_ORDER,
        },
    )
    run = lint(capsys, "--show-settings", "--config", 'output-format = "pylint"', "a.curve")
    assert run.code == 0
    lines = {line.split(" = ")[0]: line for line in run.out.splitlines()[1:]}
    assert lines["select"].endswith("base.toml")
    assert '"TC111"' not in lines["select"] and '"TC106"' in lines["select"]
    assert lines["docs-url"].endswith("targetcurves.toml") and '"https://x/"' in lines["docs-url"]
    assert lines["output-format"].endswith("# the command line")
    assert lines["include"].endswith("# default")
    assert "base.toml" in next(line for line in lines if line.startswith("# extends:"))


def test_show_files_lists_what_would_be_linted(here, capsys):
    write(
        here,
        {
            "a.curve": BAD_ORDER,
            "vendor/b.curve": BAD_ORDER,
            "c.txt": "x",
            "targetcurves.toml": 'extend-exclude = ["vendor"]\n',
        },
    )
    run = lint(capsys, "--show-files", ".")
    assert run.out.splitlines() == ["a.curve"] and run.code == 0


def test_jobs_is_capped_to_files_and_cores(here, capsys, monkeypatch):
    from targetcurves.lint import runner

    seen = []
    real = runner.lint_files

    def spy(tasks, *, jobs, **kwargs):
        seen.append((len(tasks), jobs))
        return real(tasks, jobs=jobs, **kwargs)

    monkeypatch.setattr(runner, "lint_files", spy)
    write(here, {"a.curve": BAD_ORDER, "b.curve": BAD_ORDER, "c.curve": BAD_ORDER})
    run = lint(capsys, "--jobs", "100000", "--output-format", "concise", ".")
    assert run.code == 1 and run.out.count("TC106") == 3
    assert seen and seen[0][1] <= min(3, runner.default_jobs())


def test_config_resolver_refuses_a_cycle_directly(here):
    write(here, {"targetcurves.toml": 'extend = "targetcurves.toml"\n'})
    with pytest.raises(ConfigError, match="cycle"):
        ConfigResolver().for_folder(here)


def test_format_reads_the_shared_settings_without_the_linter(tmp_path):
    """Every command reads lint's configuration, so that an unknown setting or rule is an error
    everywhere (the one CLI contract): `format` imports the configuration and the catalogue of
    codes it checks selectors against, and no other part of the linter (no engine, runner,
    cache or output)."""
    import ast
    import subprocess
    import sys

    write(tmp_path, {"a.curve": "input = { 0, 1 }\noutput = { 0, 1 }\n", "targetcurves.toml": "[format]\nindent = 2\n"})
    probe = (
        "import sys\nfrom targetcurves.cli import main\ncode = main(['format', '--check', '.'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('targetcurves.lint')))\nprint(code)\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True, text=True)
    lines = done.stdout.splitlines()
    allowed = ["targetcurves.lint", "targetcurves.lint.codes", "targetcurves.lint.config", "targetcurves.lint.registry"]
    assert set(ast.literal_eval(lines[-2])) <= set(allowed), done.stdout + done.stderr
    assert lines[-1] in ("0", "1")
