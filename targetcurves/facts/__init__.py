"""Curve facts: which tables are curves and their paths, what reading a curve table finds."""
