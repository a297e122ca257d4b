# TC103 `missing-tangents`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC103
failing_example:
  findings:
  - 4:19 TC103 a bezier segment needs handles, but the curve has no `in_tangent` and `out_tangent`
cases:
  per-point-bezier:
    fail: |
      c = {
        input = { 0, 1, 2 }
        output = { 0, 1, 0 }
        interpolation = { "linear", "bezier", "Step" }
      }
    findings:
    - 4:31 TC103 point 2 starts a bezier segment, but the curve has no `in_tangent` and `out_tangent`
    - '4:41 TC108 unknown interpolation of point 3 `"Step"`; did you mean `step`? (known: step, linear, bezier)'
  last-point-bezier-makes-no-segment:
    pass: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = { "linear", "bezier" } }
