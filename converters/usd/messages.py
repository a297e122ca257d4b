"""USD's messages, caught and made safe to print, and the codes of our own findings
(docs/usd.md#messages).
"""

from __future__ import annotations

import io
import os
import re
import sys
import tempfile
from collections.abc import Callable
from typing import Any

from targetcurves.converter import ConversionError
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.text.codes import SyntaxErrorCode

from .. import codes

#: a spline (or stage) feature with no Targetware equivalent, converted as told in the message
USD_UNSUPPORTED = codes.UsdUnsupported.code
#: a curve feature a Ts spline can't hold (a vertical handle), written as told in the message
USD_UNREPRESENTABLE = codes.Unrepresentable.code
#: samples mode would write more samples than MAX_SAMPLES for one curve
USD_TOO_MANY_SAMPLES = codes.TooManySamples.code
#: customData of ours that is out of range or of the wrong type (a hostile or damaged layer)
USD_BAD_METADATA = codes.InvalidCustomData.code
#: USD could not write a layer (Sdf's Export failed)
USD_WRITE_FAILED = codes.WriteFailed.code
#: a layer with animation that gives no curve at all
USD_NO_CURVES = codes.NothingToConvert.code
#: a layer of the stage that the composition policy does not open (docs/usd.md#composition)
USD_LAYER_REFUSED = codes.UsdLayerRefused.code
#: two prims of the stage claim one place (a duplicated prim, two roots with one name): read apart
USD_DUPLICATE = codes.UsdDuplicate.code
#: a converter option's pattern that matches no curve of the file
USD_PATTERN_UNUSED = codes.PatternUnused.code
#: a file usd-core can't open or read (its reason): a syntax error of that file
USD_NOT_OPENED = SyntaxErrorCode.code


# Ts diagnostics that say nothing to our users (we author no inner loops; crate upgrades are
# what a spline needs)
QUIET = ("inner looping is deprecated", "Upgrading crate file")


def clean_text(text: str, limit: int = 500) -> str:
    """A message from USD made safe to print: bytes that were not UTF-8 (surrogates) and control
    characters escaped, USD's C++ location prefix dropped, at most `limit` characters."""
    text = _LOCATION.sub("", str(text).strip()).strip("'")
    out = "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)
    return out if len(out) <= limit else out[: limit - 3] + "..."


#: "Error in 'pxrInternal_...::UsdStage::Open' at line 1287 in file /opt/USD/...cpp : '...'"
_LOCATION = re.compile(r"^(?:Error|Warning|Status|Coding error|Runtime error) in '[^']*' at line \d+ in file \S+ : ")
NOT_UTF8 = "(a message from USD that is not valid UTF-8)"


def commentary(diagnostic: Any) -> str:
    """The text of a Tf diagnostic or error, whatever bytes USD put in it."""
    try:
        text = diagnostic.commentary if not isinstance(diagnostic, str) else diagnostic
    except UnicodeDecodeError:
        return NOT_UTF8
    except AttributeError:
        return clean_text(str(type(diagnostic).__name__))
    return clean_text(text)


def error_text(error: BaseException) -> str:
    """The first message of a Tf.ErrorException (the cause; the last is "Failed to open layer"),
    safe to print."""
    texts = [commentary(arg) for arg in error.args]
    return texts[0] if texts else "(no reason given)"


class Quiet:
    """Trap Tf diagnostics: drop the noise, report each warning once (TC802, through `report`),
    turn errors into ConversionError naming the file (`code`: USD_NOT_OPENED while reading a
    layer, USD_WRITE_FAILED while writing one). With `report`, whatever USD
    prints itself on the standard error stream (fd 2: crate and memory-mapping messages that
    bypass Tf) is captured too and reported the same way, escaped: never printed raw."""

    #: the most bytes of USD's own printing kept for the messages
    CAPTURE_LIMIT = 64 * 1024

    def __init__(self, name: str, report: Callable[[Diagnostic], None] | None = None, *, code: str = USD_NOT_OPENED):
        self.name = name
        self.report = report
        self.code = code
        self._saved: int | None = None

    def __enter__(self) -> Quiet:
        from pxr import Tf

        if self.report is not None:
            sys.stderr.flush()
            self._capture = tempfile.TemporaryFile()
            self._saved = os.dup(2)
            os.dup2(self._capture.fileno(), 2)
            # what Python itself prints from inside USD's callbacks goes to sys.stderr
            self._python_stderr, sys.stderr = sys.stderr, io.StringIO()
        self._trap = Tf.DiagnosticTrap()
        self.trap = self._trap.__enter__()
        return self

    def _printed(self) -> list[str]:
        if self._saved is None:
            return []
        captured = sys.stderr
        python_text = captured.getvalue() if isinstance(captured, io.StringIO) else ""
        sys.stderr = self._python_stderr
        os.dup2(self._saved, 2)
        os.close(self._saved)
        self._saved = None
        self._capture.seek(0)
        data = self._capture.read(self.CAPTURE_LIMIT)
        self._capture.close()
        text = data.decode("utf-8", "backslashreplace") + python_text[: self.CAPTURE_LIMIT]
        return [clean_text(line) for line in text.splitlines() if line.strip() and not any(q in line for q in QUIET)]

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None, traceback: Any) -> None:
        trap = self.trap
        try:
            trap.EraseMatching(lambda d: any(q in commentary(d) for q in QUIET))
            errors = [commentary(e) for e in trap.GetErrors()]
            warnings = [commentary(w) for w in [*trap.GetWarnings(), *trap.GetStatuses()]]
            trap.Clear()
            self._trap.__exit__(None, None, None)
        finally:
            printed = self._printed()
        if self.report is not None:
            for warning in dict.fromkeys(warnings + printed):
                self.report(Diagnostic(USD_UNSUPPORTED, f"USD: {warning}", severity="warning", path=self.name))
        if errors and kind is None:
            raise ConversionError([Diagnostic(self.code, f"USD: {errors[0]}", path=self.name)])
