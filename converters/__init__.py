"""The built-in converters (shipped as `targetcurves.converters`; see targetcurves/converter.py).

One module per format family: `targetware` (the configuration files themselves),
`document_json` (the whole document as JSON), `curves_json` (every curve normalised, with a
JSON Schema), `usd` (OpenUSD Ts splines, `.usda` and `.usdc`).
"""
