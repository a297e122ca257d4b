# TC102 `unpaired-tangent`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC102
failing_example:
  findings:
  - '5:3 TC102 `out_tangent` without `in_tangent`: give both tangent tables or neither'
cases:
  in-without-out:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "bezier" in_tangent = { { 0, 0 }, { 0.7, 1 } } }
    findings:
    - '1:67 TC102 `in_tangent` without `out_tangent`: give both tangent tables or neither'
