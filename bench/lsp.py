"""Latency of the language server (`targetcurves server`), in one run.

    python bench/lsp.py                  # a 1 MB file, a 100-point curve, typing on 1 MB and 10 MB
    python bench/lsp.py --size 200000 --typing-sizes 200000   # a quick look

Measured over stdio against the real server process (debounce 0):
- diagnostics: from sending the whole new text of a 1 MB file (didChange) to receiving its
  publishDiagnostics, beside the time the lint engine spends parsing and checking the same text
  in this process (`engine.check_text`, what `lint -` runs); target: at most 2x;
- hover on the key of a 100-point Bezier curve: request to response (the first one, which
  imports numpy, shown apart); target: at most 100 ms.
- typing: --keystrokes one-character incremental didChange notifications in the middle of a
  1 MB and a 10 MB file, sent without a pause: the time until the server answers a request
  sent after them (every keystroke accepted), and from the last keystroke to the diagnostics of
  its version (debounce 0; at most one lint of a document runs, the newest text linted next);
  the edit is applied where it is (positions.EditableText), so accepting a keystroke does not
  grow with the file.
Medians of --repeat runs. The machine is shared: the ratio, measured side by side, matters more
than the seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def curve(rng: random.Random, name: str, points: int, flawed: bool) -> str:
    xs, x = [], 0.0
    for _ in range(points):
        x += rng.uniform(0.01, 1.0)
        xs.append(x)
    ys = [rng.uniform(-100, 100) for _ in range(points)]
    if flawed:
        xs[points // 2], xs[points // 2 + 1] = xs[points // 2 + 1], xs[points // 2]
    ins = [f"{{ {a - 0.001:.6g}, {b:.6g} }}" for a, b in zip(xs, ys, strict=True)]
    outs = [f"{{ {a + 0.001:.6g}, {b:.6g} }}" for a, b in zip(xs, ys, strict=True)]
    return (
        f"{name} =\n{{\n\tinput = {{ {', '.join(f'{v:.6g}' for v in xs)} }}\n"
        f"\toutput = {{ {', '.join(f'{v:.6g}' for v in ys)} }}\n"
        f"\tin_tangent = {{ {', '.join(ins)} }}\n\tout_tangent = {{ {', '.join(outs)} }}\n"
        f'\tinterpolation = "bezier"\n\tpost_behaviour = "cycle"\n}}\n'
    )


def big_file(size: int) -> str:
    rng = random.Random(13)
    parts, total, number = [], 0, 0
    while total < size:
        text = curve(rng, f"curve_{number}", rng.randint(4, 40), flawed=number % 50 == 7)
        parts.append(text)
        total += len(text)
        number += 1
    return "".join(parts)


class Connection:
    """A minimal LSP client over the server's stdio (no library between the two)."""

    def __init__(self, cwd: str):
        env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "targetcurves", "server"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            cwd=cwd,
            env=env,
        )
        self.next_id = 0

    def send(self, method: str, params: object, request: bool = False) -> int | None:
        message: dict = {"jsonrpc": "2.0", "method": method, "params": params}
        ident = None
        if request:
            self.next_id += 1
            ident = message["id"] = self.next_id
        body = json.dumps(message).encode("utf-8")
        assert self.process.stdin is not None
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()
        return ident

    def receive(self) -> dict:
        stream = self.process.stdout
        assert stream is not None
        length = 0
        while True:
            line = stream.readline()
            if not line:
                raise RuntimeError("the server closed the connection")
            if line in (b"\r\n", b"\n"):
                break
            name, _, value = line.decode("ascii").partition(":")
            if name.lower() == "content-length":
                length = int(value)
        return json.loads(stream.read(length))

    def until(self, test) -> dict:
        while True:
            message = self.receive()
            if test(message):
                return message

    def request(self, method: str, params: object) -> dict:
        ident = self.send(method, params, request=True)
        return self.until(lambda m: m.get("id") == ident)

    def close(self) -> None:
        self.request("shutdown", None)
        self.send("exit", None)
        self.process.wait(timeout=30)


def in_process_lint(text: str, path: str, repeat: int) -> float:
    from targetcurves.lint.config import ConfigResolver
    from targetcurves.lint.engine import check_text

    settings = ConfigResolver().for_file(path)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        check_text(text, path, settings)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1_000_000, help="characters of the big file (default 1 MB)")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--keystrokes", type=int, default=100, help="keystrokes typed in the typing measure")
    parser.add_argument(
        "--typing-sizes", type=int, nargs="*", default=[1_000_000, 10_000_000], help="file sizes typed in"
    )
    args = parser.parse_args(argv)

    folder = tempfile.mkdtemp(prefix="bench-lsp-")
    Path(folder, "targetcurves.toml").write_text("", encoding="utf-8")
    big_path = str(Path(folder, "big.graphics"))
    text = big_file(args.size)
    uri = Path(big_path).as_uri()

    lint_time = in_process_lint(text, big_path, args.repeat)

    connection = Connection(folder)
    connection.request(
        "initialize",
        {
            "processId": None,
            "rootUri": Path(folder).as_uri(),
            "capabilities": {},
            "initializationOptions": {"debounce": 0},
        },
    )
    connection.send("initialized", {})

    def published(version: int):
        return lambda m: (
            m.get("method") == "textDocument/publishDiagnostics"
            and m["params"]["uri"] == uri
            and m["params"].get("version") == version
        )

    start = time.perf_counter()
    connection.send(
        "textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "targetware", "version": 1, "text": text}}
    )
    first = connection.until(published(1))
    open_time = time.perf_counter() - start
    findings = len(first["params"]["diagnostics"])
    change_times = []
    for version in range(2, args.repeat + 2):
        changed = text + f"-- edit {version}\n"
        start = time.perf_counter()
        connection.send(
            "textDocument/didChange",
            {"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": changed}]},
        )
        connection.until(published(version))
        change_times.append(time.perf_counter() - start)
    change_time = statistics.median(change_times)

    small_uri = Path(folder, "one.curves").as_uri()
    connection.send(
        "textDocument/didOpen",
        {
            "textDocument": {
                "uri": small_uri,
                "languageId": "targetware",
                "version": 1,
                "text": curve(random.Random(1), "ramp", 100, False),
            }
        },
    )
    hover = {"textDocument": {"uri": small_uri}, "position": {"line": 0, "character": 1}}
    start = time.perf_counter()
    answer = connection.request("textDocument/hover", hover)
    first_hover = time.perf_counter() - start
    assert "points: 100" in answer["result"]["contents"]["value"], answer
    picture_bytes = len(answer["result"]["contents"]["value"].split("base64,")[1])
    hovers = []
    for _ in range(max(args.repeat, 10)):
        start = time.perf_counter()
        connection.request("textDocument/hover", hover)
        hovers.append(time.perf_counter() - start)
    typing = [typed_in(connection, folder, size, args.keystrokes) for size in args.typing_sizes]
    connection.close()

    print(f"file: {len(text):,} characters, {text.count(chr(10)):,} lines, {findings} findings")
    print("| measure | time | target |")
    print("|---|---|---|")
    print(f"| lint in-process (parse + check), median | {lint_time * 1000:.0f} ms | |")
    print(f"| server: didOpen → publishDiagnostics | {open_time * 1000:.0f} ms | |")
    print(
        f"| server: didChange → publishDiagnostics, median | {change_time * 1000:.0f} ms "
        f"({change_time / lint_time:.2f}× lint) | ≤ 2× |"
    )
    print(f"| hover, 100-point curve, first (imports numpy) | {first_hover * 1000:.0f} ms | |")
    print(f"| hover, 100-point curve, median | {statistics.median(hovers) * 1000:.1f} ms | ≤ 100 ms |")
    print(f"| hover picture (base64) | {picture_bytes:,} bytes | a few KB |")
    for size, accepted, settled in typing:
        print(
            f"| typing {args.keystrokes} keystrokes in {size / 1e6:g} MB: all accepted | {accepted * 1000:.0f} ms "
            f"({accepted * 1000 / args.keystrokes:.1f} ms each) | |"
        )
        print(f"| typing in {size / 1e6:g} MB: last keystroke → its diagnostics | {settled * 1000:.0f} ms | |")
    return 0


def typed_in(connection: Connection, folder: str, size: int, keystrokes: int) -> tuple[int, float, float]:
    """(size, seconds until every keystroke is accepted, seconds from the last keystroke to the
    diagnostics of its version) for keystrokes typed in the middle of a file of `size`."""
    text = big_file(size)
    uri = Path(folder, f"typed-{size}.graphics").as_uri()
    connection.send(
        "textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "targetware", "version": 1, "text": text}}
    )

    def published(version: int):
        return lambda m: (
            m.get("method") == "textDocument/publishDiagnostics"
            and m["params"]["uri"] == uri
            and m["params"].get("version") == version
        )

    connection.until(published(1))
    line = text.count("\n") // 2
    start = time.perf_counter()
    for number in range(keystrokes):
        where = {"line": line, "character": number}
        connection.send(
            "textDocument/didChange",
            {
                "textDocument": {"uri": uri, "version": number + 2},
                "contentChanges": [{"range": {"start": where, "end": where}, "text": " "}],
            },
        )
    last = time.perf_counter()
    ident = connection.send("targetcurves/status", None, request=True)
    seen_last = False

    def answered(message: dict) -> bool:
        nonlocal seen_last
        seen_last = seen_last or published(keystrokes + 1)(message)
        return message.get("id") == ident

    connection.until(answered)
    accepted = time.perf_counter() - start
    if not seen_last:
        connection.until(published(keystrokes + 1))
    settled = time.perf_counter() - last
    connection.send("textDocument/didClose", {"textDocument": {"uri": uri}})
    return size, accepted, settled


if __name__ == "__main__":
    sys.exit(main())
