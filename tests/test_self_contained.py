"""The repository is self-contained: no code comment or document cites a specification that is
not in it; the decisions are written into docs/format.md, docs/curves.md, docs/usd.md and
docs/lint.md, which are cited instead."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# spelled in two parts, so that this file does not cite it
OUTSIDE = re.compile(r"\b" + "SP" + r"EC\b")
TEXT_SUFFIXES = {".py", ".md", ".lark", ".toml", ".yaml", ".yml", ".txt", ".sh", ".cfg", ".json"}


def repository_files() -> list[Path]:
    try:
        listed = subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
            timeout=60,
        ).stdout.split("\0")
        paths = [ROOT / name for name in listed if name]
    except (OSError, subprocess.CalledProcessError):
        paths = [p for p in ROOT.rglob("*") if ".git" not in p.parts]
    return [p for p in paths if p.is_file() and (p.suffix in TEXT_SUFFIXES or p.parent.name == ".ci")]


def test_nothing_cites_an_outside_specification() -> None:
    files = repository_files()
    assert any(p.name == "curve.py" for p in files)
    found = []
    for path in files:
        for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not found, "cite docs/format.md, docs/curves.md, docs/usd.md or docs/lint.md instead:\n" + "\n".join(found)


def test_the_cited_pages_and_anchors_exist() -> None:
    """Every `docs/<page>.md#anchor` cited in the code names a heading of that page."""
    pages: dict[str, set[str]] = {}
    for page in (ROOT / "docs").glob("*.md"):
        headings = re.findall(r"^#+ (.+)$", page.read_text(encoding="utf-8"), re.MULTILINE)
        pages[page.name] = {_anchor(h) for h in headings}
    cited = re.compile(r"docs/(\w+\.md)#([a-z0-9-]+)")
    missing = []
    for path in repository_files():
        if path.suffix not in (".py", ".lark"):
            continue
        for page, anchor in cited.findall(path.read_text(encoding="utf-8")):
            if anchor not in pages.get(page, set()):
                missing.append(f"{path.relative_to(ROOT)}: docs/{page}#{anchor}")
    assert not missing, missing


def _anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to `-`."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")
