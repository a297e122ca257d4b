"""The built-in converters (shipped as `targetcurves.converters`; see targetcurves/converter.py).

One module per format family: `targetware` (the configuration files themselves),
`document_json` (the whole document as JSON), `curves_json` (every curve normalised, with a
JSON Schema), `usd` (OpenUSD Ts splines, `.usda` and `.usdc`).
"""

if __name__ != "targetcurves.converters":
    # In a source checkout this folder is also reachable as the top-level `converters` (the
    # checkout's root on sys.path): a second copy of every module, whose codes would be
    # declared twice. The package is only ever `targetcurves.converters` (its finder in
    # targetcurves/__init__.py; the wheel holds it there).
    raise ImportError(
        f"`{__name__}` is the top-level folder of a source checkout, not a package: import it as "
        "`targetcurves.converters`",
        name=__name__,
    )
