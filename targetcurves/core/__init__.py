"""The ground every layer stands on: reading files and decoding them, spans, diagnostics, codes, writing files."""
