"""Targetware configuration files: read with the loader (includes spliced), written by the writer."""

from __future__ import annotations

from pathlib import Path

from targetcurves.converter import ConversionError, Converter, Option, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.fileio import write_atomic
from targetcurves.data.model import Table

from .codes import Unrepresentable


class TargetwareConverter(Converter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".targetware"
    keep_name = True
    options = (
        Option(
            "include_root",
            "a folder to resolve includes against (repeatable)",
            direction="read",
            metavar="DIR",
            repeat=True,
        ),
    )

    def read(self, source: Path | bytes, options: Options) -> Table:
        from targetcurves.data.loader import Loader

        roots = options.get("include_root", [])
        outside = bool(options.get("allow_outside_roots", False))
        loader = Loader(roots if isinstance(roots, (list, tuple)) else [roots], None, outside)
        loaded = loader.loads(source, options.source_name) if isinstance(source, bytes) else loader.load(source)
        if loaded.errors:
            raise ConversionError(loaded.errors)
        return loaded.table

    def dumps(self, table: Table, options: Options) -> str:
        return write_text(table, options.source_name)

    def write(self, table: Table, target: Path, options: Options) -> None:
        write_atomic(target, self.dumps(table, options))

    def output_name(self, source: Path, source_converter: Converter | None) -> str:
        # `fx.particles.json` becomes `fx.particles` again; a name left without an ending
        # gets `.targetware`
        name = super().output_name(source, source_converter)[: -len(self.default_extension)]
        return name if Path(name).suffix else name + self.default_extension


def write_text(table: Table, source_name: str | None = None) -> str:
    """Canonical Targetware text of a table (targetcurves.rewrite.writer); ConversionError naming the
    key path of a value Targetware can't hold."""
    from targetcurves.gate.verify import RewriteRefused, verify
    from targetcurves.rewrite.writer import WriteError, write_table

    try:
        text = write_table(table)
        verify(table, text, "data", path=source_name)  # the rewrite gate: the text holds the data read
    except WriteError as error:
        raise ConversionError(
            [Diagnostic(Unrepresentable.code, f"cannot be written as Targetware: {error}", path=source_name)]
        ) from None
    except RewriteRefused as refused:
        raise ConversionError(
            [Diagnostic(Unrepresentable.code, f"not written as Targetware: {refused}", path=source_name)]
        ) from None
    return text
