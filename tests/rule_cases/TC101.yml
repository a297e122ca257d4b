# TC101 `length-mismatch`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC101
failing_example:
  findings:
  - '3:12 TC101 `output` has 2 entries but `input` has 3: give one per point'
cases:
  too-many-and-too-few:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1, 2 } interpolation = { "step" } }
    findings:
    - '1:41 TC101 `output` has 3 entries but `input` has 2: give one per point'
    - '1:61 TC101 `interpolation` has 1 entry but `input` has 2: give one per point'
