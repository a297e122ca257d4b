# TC110 `missing-key`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC110
failing_example:
  findings:
  - 1:9 TC110 the curve has no `output`
cases:
  no-input:
    fail: |
      c = { output = { 0 } }
    findings:
    - 1:5 TC110 the curve has no `input`
  empty-input:
    fail: |
      c = { input = { } output = { } }
    findings:
    - '1:15 TC110 the curve has no points: `input` is empty'
