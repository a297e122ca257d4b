"""The lint rules: one class per rule (code, name, severity, docs with examples, check, fix).

CONTRACT (shared by the linter engine and the curve reader; owned by the rules module):
- `Rule` subclasses set `code` ("TC106"), `name` ("input-order"), `severity` ("error" or
  "warning"), `fixable` (bool), and have a docstring whose sections "**Failing example**" and
  "**Passing example**" hold fenced code blocks; those examples are run as the rule's tests and
  rendered as docs/rules/<code>.md.
- `all_rules()` returns the rule classes in code order; `get_rule(code_or_name)` finds one.
- `check(loaded)` (a `targetcurves.loader.Loaded`) returns every Diagnostic of every rule,
  each with code, severity, span of the offending value, and `fix` where the rule has one.
"""
