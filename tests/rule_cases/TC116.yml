# TC116 `behaviour-without-effect`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC116
failing_example:
  findings:
  - '4:20 TC116 "cycle" has no effect on a curve with one point: it is constant everywhere'
cases:
  single-point-bezier-from-the-wiki:
    fail: |
      curve_0 =
      {
      pre_behaviour = "cycle"
      post_behaviour = "cycle"
      input = { 0.58333301544189453 }
      output = { 0 }
      in_tangent =
      {
      { 0.58333301544189453, 0 }
      }
      out_tangent =
      {
      { 0.58333301544189453, 0 }
      }
      interpolation = "bezier"
      }
    findings:
    - '3:17 TC116 "cycle" has no effect on a curve with one point: it is constant everywhere'
    - '4:18 TC116 "cycle" has no effect on a curve with one point: it is constant everywhere'
