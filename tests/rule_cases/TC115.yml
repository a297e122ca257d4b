# TC115 `unused-tangents`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC115
failing_example:
  findings:
  - '4:3 TC115 the tangents have no effect: the curve''s interpolation is linear (the default)'
cases:
  step-curve:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "step" in_tangent = { { 0, 0 }, { 1, 1 } } out_tangent = { { 0, 0 }, { 1, 1 } } }
    findings:
    - '1:65 TC115 the tangents have no effect: the curve''s interpolation is step'
  no-bezier-point:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = { "step", "linear" } in_tangent = { { 0, 0 }, { 1, 1 } } out_tangent = { { 0, 0 }, { 1, 1 } } }
    findings:
    - '1:79 TC115 the tangents have no effect: no point''s interpolation is bezier'
