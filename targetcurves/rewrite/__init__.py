"""Rewriting text: the canonical style (format), text edits at spans, the model written as text."""
