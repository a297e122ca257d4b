"""Reading JSON input with messages a person can act on: the line and column of a syntax
error, the JSON path (`$.parts[2].input`) of a value that has no meaning in the format."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable

from targetcurves.converter import ConversionError, Options
from targetcurves.diagnostics import Diagnostic

#: valid JSON that is not a valid document / curves file (the message names the JSON path)
INVALID_JSON_STRUCTURE = "TC901"


def load_json(source: Path | bytes, options: Options) -> Any:
    """The parsed JSON value of a file or of bytes; ConversionError on unreadable input."""
    name = options.source_name or (str(source) if isinstance(source, Path) else "<input>")
    try:
        data = source if isinstance(source, bytes) else Path(source).read_bytes()
    except OSError as error:
        raise ConversionError([Diagnostic("TC001", f"cannot read the file: {error.strerror or error}", path=name)]) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        message = f"invalid UTF-8 at byte {error.start}"
        raise ConversionError([Diagnostic("TC001", message, path=name)]) from None
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as error:
        message = f"invalid JSON: {error.msg}"
        raise ConversionError([Diagnostic("TC001", message, path=name, position=(error.lineno, error.colno))]) from None
    except ValueError as error:  # NaN / Infinity
        raise ConversionError([Diagnostic("TC001", f"invalid JSON: {error}", path=name)]) from None


def _refuse_constant(name: str):
    raise ValueError(f"`{name}` is not a JSON number")


def structure_error(options: Options, message: str) -> ConversionError:
    """An error in valid JSON; `message` starts with the JSON path of the problem."""
    name = options.source_name or "<input>"
    return ConversionError([Diagnostic(INVALID_JSON_STRUCTURE, message, path=name)])


def read_json_document(source: Path | bytes, options: Options, convert: Callable[[Any], Any]):
    """Load JSON and convert it with `convert(value)`, which raises ValueError("$.path: ...")."""
    value = load_json(source, options)
    try:
        return convert(value)
    except ValueError as error:
        raise structure_error(options, str(error)) from None
