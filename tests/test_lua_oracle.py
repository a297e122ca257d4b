"""A real Lua 5.4 (lupa) as the oracle: on the Lua-compatible subset of the format, the data
model is what Lua itself builds from `return { <file> }`."""

from __future__ import annotations

import math

import pytest
from hypothesis import example, given

from oracle import need_module
from parse_strategies import documents_with_text
from targetcurves import Table, loads

lupa = need_module("lupa", "Lua, the reference reader of the format")
from lupa import lua54  # noqa: E402

_LUA = lua54.LuaRuntime()
_MATH_TYPE = _LUA.eval("math.type")


def lua_value(value):
    """A Lua value as plain Python: tables as dicts of their present keys."""
    if lua54.lua_type(value) == "table":
        return {lua_value(k): lua_value(v) for k, v in value.items()}
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        kind = _MATH_TYPE(value)
        assert (kind == "integer") == (type(value) is int), (value, kind)
    return value


def model_value(value):
    """The data model in Lua's terms: a positional nil is no entry at all."""
    if isinstance(value, Table):
        return {k: model_value(v) for k, v in value.items() if v is not None}
    return value


def same(a, b) -> bool:
    if type(a) is not type(b):
        return False
    if type(a) is dict:
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if type(a) is float:
        return (a == b and math.copysign(1, a) == math.copysign(1, b)) or (a != a and b != b)
    return a == b


def run_lua(text: str):
    return lua_value(_LUA.execute("return {" + text + "\n}"))


@given(documents_with_text(lua=True))
@example(([], "1, -2, 0x10, -0x10, 0xffffffffffffffff, 9223372036854775808, -9223372036854775808"))
@example(([], "1e400, -1e400, .5, 5., 007, -0.0, -0, 0x7FFFFFFFFFFFFFFF, 0x8000000000000000"))
@example(([], 'a = 1, a = 2, b = {}, c = nil, [1] = "x", ["k"] = true'))
@example(([], '"\\t\\n\\r\\"\\\\\\x41\\u{e9}\\u{1F600}", --[==[ ]] ]==] 3; -- end'))
@example(([], "[0x10] = 1, [-3] = 2, nested = { { 1, 2 }; { 3, 4 }, }, "))
def test_lua_builds_the_same_model(case):
    _, text = case
    assert same(model_value(loads(text)), run_lua(text)), text


@pytest.mark.parametrize(
    "text",
    [
        "0.1, 0.30000000000000004, 1.7976931348623157e308, 4.9406564584124654e-324, 2.2250738585072014e-308",
        "123456789012345678901234567890, 18446744073709551615, 9223372036854775807, -9223372036854775807",
        "0x0, 0xABCDEF, 0x10000000000000000, 0x1ffffffffffffffff",
        "1E5, 1e+5, 1e-5, 12.5e2, .5e1, 5.e1",
    ],
)
def test_lua_reads_numerals_as_we_do(text):
    assert same(model_value(loads(text)), run_lua(text))
