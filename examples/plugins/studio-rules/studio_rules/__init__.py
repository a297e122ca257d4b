"""A studio's conventions as targetcurves lint rules (ST1xx); the rules are in `studio_rules.rules`."""
