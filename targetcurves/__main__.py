"""The command: the `targetcurves` console script (`targetcurves.__main__:main`) and
`python -m targetcurves`.

Before the command's modules are imported, its process is set up as a command's
(docs/lint.md#start-up-time): the collector paused for the start-up (core/gcpause.py
`StartUp`), and pathlib imported without the `ipaddress` module that its urllib.parse binds for
checking a URL's bracketed host, which no command does (core/deferred.py; a fifth of pathlib's
import). Only then is the command line read (targetcurves/cli).
"""

import sys


def main() -> int:
    from .core.gcpause import StartUp

    start_up = StartUp()
    from .core.deferred import deferred

    with deferred(("ipaddress",)):
        import pathlib  # noqa: F401  (first imported here, in the command's process)
    from .cli import main as run_command

    return run_command(start_up=start_up)


if __name__ == "__main__":
    sys.exit(main())
