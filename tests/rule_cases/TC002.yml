# TC002 `include-error`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC002
failing_example:
  findings:
  - 1:1 TC002 included file `missing.graphics` not found (looked in .)
cases: {}
