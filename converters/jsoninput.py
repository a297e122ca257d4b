"""Reading JSON input with messages a person can act on: the line and column of a syntax
error, the JSON path (`$.parts[2].input`) of a value that has no meaning in the format."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from targetcurves.converter import ConversionError, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.reading import io_error, read_bytes
from targetcurves.core.source import DecodeError, decode
from targetcurves.text.codes import SyntaxErrorCode
from targetcurves.text.lexer import MAX_DEPTH

from .codes import InvalidJsonStructure

#: valid JSON that is not a valid document / curves file (the message names the JSON path)
INVALID_JSON_STRUCTURE = InvalidJsonStructure.code
#: JSON that does not parse is a syntax error of its file, as Targetware text that does not
SYNTAX_ERROR = SyntaxErrorCode.code
#: arrays and objects nested deeper than this are refused (TC801 naming the JSON path): the same
#: bound as tables in Targetware text (targetcurves.text.lexer.MAX_DEPTH), so every document read
#: from JSON can be written as Targetware
MAX_JSON_DEPTH = MAX_DEPTH


def too_deep(value: Any, limit: int = MAX_JSON_DEPTH) -> str | None:
    """The JSON path of the first array or object nested deeper than `limit`, or None; without
    recursion, so any depth is safe."""
    stack: list[tuple[Any, str, int]] = [(value, "$", 1)]
    while stack:
        item, where, depth = stack.pop()
        if depth > limit:
            return where
        if isinstance(item, dict):
            stack.extend((v, f"{where}.{k}", depth + 1) for k, v in item.items() if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend((v, f"{where}[{i}]", depth + 1) for i, v in enumerate(item) if isinstance(v, (dict, list)))
    return None


def parse_json_text(text: str) -> Any:
    """json.loads with NaN/Infinity refused, nesting bounded and a key given twice in one object
    refused (json keeps the last one silently: docs/json.md#errors): ValueError (JSONDecodeError
    for a syntax error) with the JSON path, never RecursionError."""
    seen_twice: list[bool] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        made = dict(items)
        if len(made) == len(items):
            return made
        seen_twice.append(True)
        counted: dict[str, int] = {}
        for key, _ in items:
            counted[key] = counted.get(key, 0) + 1
        return _KeysTwice(made, [key for key, count in counted.items() if count > 1])

    try:
        value = json.loads(text, parse_constant=_refuse_constant, object_pairs_hook=pairs)
    except RecursionError:
        raise ValueError(f"$: arrays or objects nested deeper than {MAX_JSON_DEPTH} levels") from None
    where = too_deep(value)
    if where is not None:
        raise TooDeep(where)
    if seen_twice:
        where, key = _first_key_twice(value)
        raise ValueError(
            f"{where}.{key}: the key `{key}` is given twice in one object; JSON would keep the last one "
            "silently and lose the other: give it once"
        )
    return value


class _KeysTwice(dict[str, Any]):
    """An object in which some keys were given more than once (`twice`)."""

    def __init__(self, made: dict[str, Any], twice: list[str]):
        super().__init__(made)
        self.twice = twice


def _first_key_twice(value: Any) -> tuple[str, str]:
    """(JSON path of the first object with a key given twice, that key); without recursion."""
    stack: list[tuple[Any, str]] = [(value, "$")]
    while stack:
        item, where = stack.pop()
        if isinstance(item, _KeysTwice):
            return where, item.twice[0]
        if isinstance(item, dict):
            stack.extend((v, f"{where}.{k}") for k, v in reversed(item.items()) if isinstance(v, (dict, list)))
        elif isinstance(item, list):
            stack.extend(
                (v, f"{where}[{i}]") for i, v in reversed(list(enumerate(item))) if isinstance(v, (dict, list))
            )
    raise AssertionError("a key given twice was seen but not found again")  # our bug: loud


class TooDeep(ValueError):
    """JSON nested deeper than MAX_JSON_DEPTH: `path` is the full JSON path, the message a short one."""

    def __init__(self, path: str):
        self.path = path
        shown = path if len(path) <= 80 else path[:40] + "..." + path[-30:]
        super().__init__(f"{shown}: arrays or objects nested deeper than {MAX_JSON_DEPTH} levels")


def load_json(source: Path | bytes, options: Options) -> tuple[Any, str]:
    """The parsed JSON value of a file or of bytes, and its text; ConversionError on
    unreadable input."""
    name = options.source_name or (str(source) if isinstance(source, Path) else "<input>")
    try:
        data = source if isinstance(source, bytes) else read_bytes(source)
    except (OSError, ValueError) as error:
        raise ConversionError([io_error(name, error)]) from None
    try:
        text, _ = decode(data)
    except DecodeError as error:
        at = (error.line, error.column)
        raise ConversionError([Diagnostic(SYNTAX_ERROR, error.message, path=name, position=at)]) from None
    try:
        return parse_json_text(text), text
    except json.JSONDecodeError as error:
        message = f"invalid JSON: {error.msg}"
        raise ConversionError(
            [Diagnostic(SYNTAX_ERROR, message, path=name, position=(error.lineno, error.colno))]
        ) from None
    except TooDeep as error:
        position = locate(text, error.path)
        raise ConversionError([Diagnostic(INVALID_JSON_STRUCTURE, str(error), path=name, position=position)]) from None
    except ValueError as error:  # NaN / Infinity, or nesting beyond what json itself takes
        if str(error).startswith("$"):
            raise structure_error(options, str(error), text) from None
        raise ConversionError([Diagnostic(SYNTAX_ERROR, f"invalid JSON: {error}", path=name)]) from None


def _refuse_constant(name: str) -> NoReturn:
    raise ValueError(f"`{name}` is not a JSON number")


def structure_error(
    options: Options, message: str, text: str | None = None, one_based: bool = False
) -> ConversionError:
    """An error in valid JSON; `message` starts with the JSON path of the problem (`$.a[2]: ...`),
    which also gives the line and column when `text` is given."""
    name = options.source_name or "<input>"
    path = message.split(": ", 1)[0]
    position = locate(text, path, one_based) if text is not None and path.startswith("$") else None
    return ConversionError([Diagnostic(INVALID_JSON_STRUCTURE, message, path=name, position=position)])


_STEP = re.compile(r"\.([^.\[]*)|\[(-?[0-9]+)\]")
_SPACE = re.compile(r"[ \t\n\r]*")
_DECODER = json.JSONDecoder()
_scanstring: Callable[[str, int], tuple[str, int]] = getattr(json.decoder, "scanstring")  # noqa: B009 (untyped in typeshed)


def locate(text: str, path: str, one_based: bool = False) -> tuple[int, int] | None:
    """(line, column) of the value at a JSON path (`$.parts[2].input`) in `text`; None when the
    path can't be followed. `one_based`: array positions count from 1 (document JSON's paths
    name the Targetware key), else from 0."""
    steps = []
    position = 1
    while position < len(path):
        match = _STEP.match(path, position)
        if match is None:
            return None
        steps.append(match.group(1) if match.group(1) is not None else int(match.group(2)))
        position = match.end()
    try:
        offset = _skip(text, 0)
        for step in steps:
            opener = text[offset]
            found: int | None = None
            if opener == "{":
                found = _member(text, offset, step if type(step) is str else f"[{step}]")
            elif opener == "[" and type(step) is int:
                found = _element(text, offset, step - 1 if one_based else step)
            if found is None:
                return None
            offset = found
    except (IndexError, ValueError):
        return None
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, column


def _skip(text: str, offset: int) -> int:
    """Past the white space at offset."""
    match = _SPACE.match(text, offset)
    return match.end() if match else offset


def _member(text: str, offset: int, wanted: str) -> int | None:
    offset = _skip(text, offset + 1)
    while text[offset] == '"':
        key, offset = _scanstring(text, offset + 1)
        offset = _skip(text, offset) + 1  # past the colon
        offset = _skip(text, offset)
        if key == wanted:
            return offset
        offset = _next(text, offset)
    return None


def _element(text: str, offset: int, index: int) -> int | None:
    offset = _skip(text, offset + 1)
    for _ in range(index):
        if text[offset] == "]":
            return None
        offset = _next(text, offset)
    return None if text[offset] == "]" else offset


def _next(text: str, offset: int) -> int:
    """Past the value at offset and its comma: the next member or element (or the closer)."""
    _, offset = _DECODER.raw_decode(text, offset)
    offset = _skip(text, offset)
    if text[offset] == ",":
        offset = _skip(text, offset + 1)
    return offset


def read_json_document(
    source: Path | bytes, options: Options, convert: Callable[[Any], Any], one_based: bool = False
) -> Any:
    """Load JSON and convert it with `convert(value)`, which raises ValueError("$.path: ...")."""
    value, text = load_json(source, options)
    try:
        return convert(value)
    except ValueError as error:
        raise structure_error(options, str(error), text, one_based) from None
