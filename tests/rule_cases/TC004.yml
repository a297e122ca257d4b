# TC004 `invalid-number`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC004
failing_example:
  findings:
  - 1:24 TC004 numeral `1e999` overflows to infinity
cases:
  reported-once:
    fail: |
      c = { input = { 0, 1e999 } output = { { 0 }, { -1e999 } } }
    findings:
    - 1:20 TC004 numeral `1e999` overflows to infinity
    - 1:48 TC004 numeral `-1e999` overflows to infinity
