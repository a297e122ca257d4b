"""The two USD converters (`usda`, `usdc`; converters/manifest.json)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from targetcurves.converter import ConversionError, Converter, Options
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.core.fileio import write_atomic
from targetcurves.core.reading import read_bytes
from targetcurves.data.model import Table

from .composition import Policy
from .messages import USD_NOT_OPENED, USD_WRITE_FAILED, Quiet, error_text
from .options import OPTIONS
from .read import open_stage, read_stage
from .write import build_layer


def rename_in(diagnostics: list[Diagnostic], path: str, name: str) -> None:
    """Messages name the input as the user gave it, never a temporary copy."""
    if path != name:
        for diagnostic in diagnostics:
            diagnostic.message = diagnostic.message.replace(path, name)


# ---- the converters -------------------------------------------------------------------------


class _UsdConverter(Converter):
    options = OPTIONS
    binary = True

    def read(self, source: Path | bytes, options: Options) -> Table:
        from pxr import Tf, Ts

        name = options.source_name or (str(source) if isinstance(source, Path) else "<input>")

        def report(diagnostic: Diagnostic) -> None:
            if diagnostic.message not in seen:  # USD's own warnings: once each
                seen.add(diagnostic.message)
                options.report(diagnostic)

        seen: set[str] = set()
        with tempfile.TemporaryDirectory(prefix="targetcurves-") as folder:
            path = str(source)
            if isinstance(source, bytes):  # standard input: USD opens files by name
                path = os.path.join(folder, "input" + (".usdc" if source.startswith(b"PXR-USDC") else ".usda"))
                Path(path).write_bytes(source)
            roots = options.get("include_root") or []
            policy = Policy(path, roots if isinstance(roots, (list, tuple)) else [roots])
            try:
                # reading a crate file authors its splines' knots: keep the handles as they are stored
                with Ts.AntiRegressionAuthoringSelector(Ts.AntiRegressionNone):
                    stage = open_stage(path, name, report, policy)
                    with Quiet(name, report):
                        table = read_stage(stage, options, policy)
            except Tf.ErrorException as error:  # a damaged file USD opened but can't read through
                error = ConversionError(
                    [Diagnostic(USD_NOT_OPENED, f"USD can't read the file: {error_text(error)}", path=name)]
                )
                rename_in(error.diagnostics + options.diagnostics, path, name)
                raise error from None
            except ConversionError as error:
                rename_in(error.diagnostics + options.diagnostics, path, name)
                raise
            rename_in(options.diagnostics, path, name)
            return table

    def write(self, table: Table, target: Path, options: Options) -> None:
        extension = self.default_extension or ".usda"
        with Quiet(options.source_name or str(target), code=USD_WRITE_FAILED):
            layer = build_layer(table, options, extension)
            # Sdf writes to a path: export next to nothing, then move the bytes in atomically
            with tempfile.TemporaryDirectory(prefix="targetcurves-") as folder:
                temporary = os.path.join(folder, "out" + extension)
                if not layer.Export(temporary):
                    raise ConversionError(
                        [Diagnostic(USD_WRITE_FAILED, f"USD could not write {target}", path=str(target))]
                    )
                data = read_bytes(temporary)
        write_atomic(target, data)


class UsdaConverter(_UsdConverter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".usda"
    binary = False

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"#usda")

    def dumps(self, table: Table, options: Options) -> str:
        with Quiet(options.source_name or "<output>", code=USD_WRITE_FAILED):
            return str(build_layer(table, options, ".usda").ExportToString())


class UsdcConverter(_UsdConverter):
    # name, description and suffixes: converters/manifest.json
    default_extension = ".usdc"

    def sniff(self, head: bytes) -> bool:
        return head.startswith(b"PXR-USDC")
