"""Globs match in time linear in the path, whatever the pattern (issue 11): patterns with many
stars finish at once, and the automaton that matches them agrees with the regular-expression
translation (the reference: `glob_to_regex`, gitignore's dialect) on random patterns and paths."""

from __future__ import annotations

import re
import time

from hypothesis import given, settings
from hypothesis import strategies as st

from targetcurves.settings.globs import Glob, GlobSet, _Automaton, _expand_braces, glob_problem, glob_to_regex

PIECES = st.sampled_from(["a", "b", "/", "*", "**/", "?", "[ab]", "[!a]", ".", "{a,b}", "x"])
PATHS = st.text(alphabet="ab/x.", max_size=14)


def _reference(pattern: str, text: str) -> bool:
    return re.compile(f"(?s:{glob_to_regex(pattern)})\\Z").match(text) is not None


@settings(max_examples=400, deadline=None)
@given(st.lists(PIECES, max_size=8).map("".join), PATHS)
def test_the_automaton_agrees_with_the_regular_expression(pattern, text):
    automata = [_Automaton(p) for p in _expand_braces(pattern)]
    assert any(a.matches(text) for a in automata) == _reference(pattern, text)


@settings(max_examples=200, deadline=None)
@given(st.lists(PIECES, max_size=8).map("".join), PATHS, st.booleans())
def test_a_glob_set_agrees_with_its_globs_one_by_one(pattern, text, is_dir):
    name = text.rsplit("/", 1)[-1]
    glob = Glob.compile(pattern)
    alone = glob.matches(text, name, is_dir)
    assert GlobSet([pattern]).matches_entry(text, name, is_dir) == alone
    assert GlobSet(["zzz", pattern]).matches_entry(text, name, is_dir) == alone


def test_pathological_patterns_finish_at_once():
    cases = [
        ("**/" * 40 + "x", "a/" * 2000 + "y"),
        ("*a" * 30 + "b", "a" * 5000),
        ("**/*a*a*a*a*a*a*a*b", "/".join(["a" * 200] * 20)),
        ("{a,b}*" * 6 + "c", "ab" * 1000),
    ]
    started = time.perf_counter()
    for pattern, text in cases:
        glob = Glob.compile(pattern)
        assert glob.matches(text, text.rsplit("/", 1)[-1]) is False
    # linear: the four together take well under a second even on a loaded machine (the
    # regular expressions alone take minutes to years on them)
    assert time.perf_counter() - started < 5


def test_invalid_globs_are_named():
    assert glob_problem("[abc") is not None
    assert glob_problem("a{b,c") is not None
    assert glob_problem("{a,{b,c}}") is not None
    assert glob_problem("a\0b") is not None
    assert glob_problem("") is not None
    for fine in ["*.curve", "**/x/**", "[!a]b", "{a,b}/c", "\\[x", "vendor/"]:
        assert glob_problem(fine) is None, fine
