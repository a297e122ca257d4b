# TC120 `oscillate-corner`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC120
failing_example:
  findings:
  - '7:20 TC120 "oscillate" turns the curve back at its last point (input 1) where its slope is 1: a corner; flatten that end for a smooth turn'
cases:
  first-point-of-a-2d-curve:
    fail: |
      c = { input = { 0, 1 } output = { { 0, 2 }, { 0, 1 } } interpolation = "bezier"
        in_tangent = { { 0, 0, 0, 2 }, { 0.5, 0, 0.5, 1 } } out_tangent = { { 0.5, 0, 0.5, 1.5 }, { 1, 0, 1, 1 } } pre_behaviour = "oscillate" }
    findings:
    - '2:126 TC120 "oscillate" turns the curve back at its first point (input 0) where its slope is -1 (output dimension 2): a corner; flatten that end for a smooth turn'
  a-linear-sweep-is-the-triangle-wave-asked-for:
    pass: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "oscillate" }
  a-bezier-handle-with-a-slope:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.5, 0.5 } } out_tangent = { { 0.5, 0 }, { 1, 1 } } post_behaviour = "oscillate" }
    findings:
    - '2:99 TC120 "oscillate" turns the curve back at its last point (input 1) where its slope is 1: a corner; flatten that end for a smooth turn'
  level-bezier-handles-turn-smoothly:
    pass: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.5, 1 } } out_tangent = { { 0.5, 0 }, { 1, 1 } }
        pre_behaviour = "oscillate" post_behaviour = "oscillate" }
  a-step-end-is-flat:
    pass: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "step" post_behaviour = "oscillate" }
  cycle-is-another-rule:
    pass: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "cycle" }
