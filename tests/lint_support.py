"""What the lint tests share: writing small trees of files and running `targetcurves lint`."""

from __future__ import annotations

import json
import textwrap
from dataclasses import dataclass
from pathlib import Path

from targetcurves.cli import main

GOOD = "input = { 0, 1 }\noutput = { 0, 1 }\n"
#: TC106 (error) at 1:14
BAD_ORDER = "input = { 1, 0 }\noutput = { 0, 1 }\n"
#: TC111 (warning, safe fix) at 3:1
MISSPELT = 'input = { 0, 1 }\noutput = { 0, 1 }\npre_behavior = "constant"\n'
#: TC114 (warning, safe fix) at 6:21: handles that overreach (the rule's failing example)
REGRESSIVE = """curve = {
  input = { 0, 1 }
  output = { 0, 1 }
  interpolation = "bezier"
  in_tangent = { { 0, 0 }, { 0.5, 1 } }
  out_tangent = { { 1.5, 0 }, { 1, 1 } }
}
"""


def write(root: Path, files: dict[str, str | bytes]) -> None:
    for name, content in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(textwrap.dedent(content) if content.startswith("\n") else content, encoding="utf-8")


@dataclass
class Run:
    code: int
    out: str
    err: str

    def json(self):
        return json.loads(self.out)

    @property
    def codes(self) -> list[str]:
        return [item["code"] for item in self.json()]


def lint(capsys, *args: str) -> Run:
    """`targetcurves lint ARGS` in this process (the test's current folder), with no cache
    unless the arguments name a --cache-dir."""
    argv = ["lint", *args]
    if "--cache-dir" not in args:
        argv.append("--no-cache")
    capsys.readouterr()
    code = main(argv)
    captured = capsys.readouterr()
    return Run(code, captured.out, captured.err)
