"""The language server (`targetcurves server`): the library in the editor.

Modules, each a thin layer over the library:
- `positions`: character offsets and LSP positions (UTF-8, UTF-16 or UTF-32, as negotiated);
- `documents`: an open document and its lint (the lint engine's in-process API for text);
- `diagnostics`: findings as LSP diagnostics (codes, rule pages, notes as related information);
- `actions`: quick fixes, "fix all" and `-- noqa` comments, proved as `lint --fix` proves them;
- `formatting`: `format_text` for a document or a range;
- `hover` and `picture`: a curve's facts and its SVG picture, names' meanings, rule summaries;
- `outline`: symbols, folding ranges, go to an include; `completion`: names and curve keys;
- `workspace`: the whole workspace's findings (pull model, with the lint cache);
- `base`: the server's state (open documents, lints, settings) and its guards against what a
  client sends (oversized messages, invalid parameters, requests before `initialize`);
- `requests/`: the handlers, one module per request family (as ruff's server);
- `app`: the server with every family's handlers registered, and `serve`.

Importing this package imports neither pygls nor numpy; `base`, `requests` and `app` import pygls.
"""
