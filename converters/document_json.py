"""The document JSON form (targetcurves.data.jsonform): the whole data model, losing nothing but
comments and layout."""

from __future__ import annotations

from pathlib import Path

from targetcurves.converter import ConversionError, Converter, Options
from targetcurves.core.diagnostics import ParseError
from targetcurves.core.fileio import write_atomic
from targetcurves.data.model import Table

from .jsoninput import read_json_document


class DocumentJsonConverter(Converter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".json"

    def read(self, source: Path | bytes, options: Options) -> Table:
        from targetcurves.data.jsonform import from_json_value

        # its error paths name Targetware keys: array positions from 1
        table: Table = read_json_document(source, options, from_json_value, one_based=True)
        return table

    def dumps(self, table: Table, options: Options) -> str:
        from targetcurves.data.jsonform import dumps

        try:
            return dumps(table)
        except ParseError as error:  # a non-finite number, named where it is written
            raise ConversionError(error.diagnostics) from None

    def write(self, table: Table, target: Path, options: Options) -> None:
        write_atomic(target, self.dumps(table, options))
