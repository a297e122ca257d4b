"""The rewrite gate: what a file means, and the proof a rewrite keeps it."""
