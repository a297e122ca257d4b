"""Modules a library binds at import and uses only later are imported on first use
(targetcurves/core/deferred.py; docs/lint.md#start-up-time)."""

import subprocess
import sys

from bare_python import bare_env, bare_python

from targetcurves.core.deferred import DeferredModule, deferred


def test_a_stand_in_is_bound_and_imports_the_real_module_on_first_use(tmp_path, monkeypatch):
    (tmp_path / "tc_probe_real.py").write_text(
        "import sys\nsys.tc_probe_loads = getattr(sys, 'tc_probe_loads', 0) + 1\nVALUE = 42\n"
    )
    (tmp_path / "tc_probe_user.py").write_text("import tc_probe_real\n\ndef value():\n    return tc_probe_real.VALUE\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delattr(sys, "tc_probe_loads", raising=False)
    try:
        with deferred(["tc_probe_real"]):
            import tc_probe_user  # type: ignore[import-not-found]
        assert isinstance(tc_probe_user.tc_probe_real, DeferredModule)
        assert "tc_probe_real" not in sys.modules  # only bound, and only while importing
        assert not hasattr(sys, "tc_probe_loads")
        assert tc_probe_user.value() == 42  # the first use imports it
        assert sys.tc_probe_loads == 1  # type: ignore[attr-defined]
        real = sys.modules["tc_probe_real"]
        assert not isinstance(real, DeferredModule) and real.VALUE == 42
        assert tc_probe_user.value() == 42 and sys.tc_probe_loads == 1  # type: ignore[attr-defined]
    finally:
        for name in ("tc_probe_real", "tc_probe_user"):
            sys.modules.pop(name, None)


def test_a_module_already_imported_is_left_as_it_is():
    import json

    with deferred(["json"]):
        assert sys.modules["json"] is json


def test_read_during_the_import_it_is_the_real_module(tmp_path, monkeypatch):
    """A module read while the library is still being imported (a `from x import y`) is
    imported then, as usual."""
    (tmp_path / "tc_probe_early.py").write_text("VALUE = 7\n")
    (tmp_path / "tc_probe_early_user.py").write_text("import tc_probe_early\nSEEN = tc_probe_early.VALUE\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        with deferred(["tc_probe_early"]):
            import tc_probe_early_user  # type: ignore[import-not-found]
        assert tc_probe_early_user.SEEN == 7
        assert not isinstance(sys.modules["tc_probe_early"], DeferredModule)
    finally:
        for name in ("tc_probe_early", "tc_probe_early_user"):
            sys.modules.pop(name, None)


def test_lark_imported_by_the_parser_still_has_all_it_may_use(tmp_path):
    """In a process of its own (here pytest has imported them all): after a parse, what Lark's
    import bound for later (text/parser.py `_DEFERRED_FOR_LARK`) is not loaded, works when
    used (Lark's own default cache file, a logging handler's failure report), and an import of
    it elsewhere gets the real module."""
    script = (
        "import sys\n"
        "from targetcurves.text.parser import parse, _DEFERRED_FOR_LARK\n"
        "parse('a = { 1, 2 }\\n')\n"
        "print('LOADED', [m for m in _DEFERRED_FOR_LARK if m in sys.modules])\n"
        "import lark, lark.lark, logging\n"
        "print('STAND-IN', type(lark.lark.tempfile).__name__, type(logging.traceback).__name__)\n"
        "parser = lark.Lark('start: \"a\"', parser='lalr', cache=True)\n"
        "print('LARK', parser.parse('a').data)\n"
        "handler = logging.Handler()\n"
        "try:\n"
        "    raise ValueError('reported')\n"
        "except ValueError:\n"
        "    handler.handleError(logging.makeLogRecord({'msg': 'x'}))\n"
        "import tempfile\n"
        "print('REAL', type(tempfile).__name__, callable(tempfile.mkdtemp))\n"
    )
    done = subprocess.run(
        bare_python(script),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
        env=bare_env(XDG_CACHE_HOME=str(tmp_path / "cache")),
    )
    assert done.returncode == 0, done.stderr
    assert "LOADED []" in done.stdout, done.stdout
    assert "STAND-IN DeferredModule DeferredModule" in done.stdout, done.stdout
    assert "LARK start" in done.stdout and "REAL module True" in done.stdout, done.stdout
    assert "ValueError: reported" in done.stderr  # logging reported it with its traceback
