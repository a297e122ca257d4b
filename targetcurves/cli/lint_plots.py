"""`targetcurves lint --plot DIR`: a plot of each curve that has findings (the glue between the
lint findings and `targetcurves.plot`, kept out of the lint engine so the engine and the
plotter stay side by side).

The drawing is `targetcurves.plot.plot_findings` (matplotlib, the `plot` extra); here the
findings of each file are handed to it grouped by curve: a finding belongs to the innermost
curve table whose text holds it. Imported only when --plot is given, so that `lint` itself
never imports numpy or matplotlib.
"""

from __future__ import annotations

import importlib.util
import os
from collections import defaultdict

from ..lint.findings import Finding

INSTALL_HINT = "plotting needs matplotlib: pip install 'targetcurves[plot]'"


def write_plots(findings: list[Finding], out_dir: str, settings_for) -> tuple[list[str], list[str]]:
    """(paths written, messages). `settings_for(path)` gives a file's lint settings."""
    if importlib.util.find_spec("matplotlib") is None or importlib.util.find_spec("targetcurves.plot") is None:
        return [], [INSTALL_HINT]
    from .. import plot
    from ..curves.reader import curve_from_table, find_curve_tables
    from ..data.loader import Loader

    by_file: dict[str, list[Finding]] = defaultdict(list)
    for finding in findings:
        if finding.start >= 0:
            by_file[finding.path].append(finding)
    written: list[str] = []
    messages: list[str] = []
    taken: set[str] = set()  # the names written, case folded: two curves never share a file
    for path, file_findings in sorted(by_file.items()):
        settings = settings_for(path)
        loaded = Loader(settings.include_roots, None, settings.allow_outside_roots).load(path)
        document = loaded.documents.get(os.path.realpath(path))
        if document is None:  # unreadable, or a syntax error: there is no curve to draw
            why = loaded.errors[0].message if loaded.errors else "it could not be read"
            messages.append(f"{path}: could not draw its curves: {why}")
            continue
        curves = []
        for name, table in find_curve_tables(loaded.table):
            span = table.span
            if span is not None and os.path.realpath(span.path) == os.path.realpath(path):
                curves.append((span.end - span.start, name, table, span))
        records: dict[str, tuple] = {}
        lacking: list[str] = []
        for finding in file_findings:
            holders = [c for c in curves if c[3].start <= finding.start and finding.end <= c[3].end]
            if not holders:
                continue
            _, name, table, _ = min(holders, key=lambda c: c[0])
            if name in lacking:
                continue
            if name not in records:
                if loaded.failure_in(table) is not None:  # it lacks what a failed include holds
                    lacking.append(name)
                    continue
                try:
                    curve = curve_from_table(table, name)
                except Exception:  # an unusable curve is drawn from its raw points
                    curve = None
                records[name] = (curve, [])
            records[name][1].append(finding.to_diagnostic(document.source))
        for name in lacking:
            messages.append(f"{path}: could not draw `{name or '(the file)'}`: an include it holds failed")
        if records:
            try:
                written += [str(p) for p in plot.plot_findings(path, records, out_dir, taken=taken)]
            except Exception as error:  # a plot must not fail the lint run
                names = ", ".join(f"`{name or '(the file)'}`" for name in records)
                messages.append(f"{path}: could not draw {names}: {type(error).__name__}: {error}")
    return written, messages
