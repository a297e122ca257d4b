"""Curves: the reader (records, usable or not by the rules) and the numeric Curve."""
