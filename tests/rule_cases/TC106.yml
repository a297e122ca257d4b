# TC106 `input-order`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC106
failing_example:
  findings:
  - '1:27 TC106 input 3 (1) is less than input 2 (2): inputs must be strictly increasing'
cases:
  equal-inputs:
    fail: |
      c = { input = { 0, 1, 1, 2 } output = { 0, 1, 2, 3 } }
    findings:
    - '1:23 TC106 input 3 (1) equals input 2 (1): inputs must be strictly increasing'
