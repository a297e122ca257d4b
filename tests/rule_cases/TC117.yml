# TC117 `value-overflow`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC117
failing_example:
  findings:
  - '4:20 TC117 `post_behaviour = "gradient"` takes the curve beyond the largest float within one period after its last point (to about 2e+308 at x = 2.0): scale its outputs down, or choose another behaviour'
cases:
  cycle-relative-before:
    fail: |
      c = { input = { 0, 1 } output = { -1e308, 1e308 } pre_behaviour = "cycle_relative" }
    findings:
    - '1:67 TC117 `pre_behaviour = "cycle_relative"` takes the curve beyond the largest float within one period before its first point (to about -3e+308 at x = -1.0): scale its outputs down, or choose another behaviour'
  gradient-of-one-dimension:
    fail: |
      c = { input = { 0, 1 } output = { { 0, 0 }, { 1, 1e308 } } post_behaviour = "gradient" }
    findings:
    - '1:77 TC117 `post_behaviour = "gradient"` takes the curve (output dimension 2) beyond the largest float within one period after its last point (to about 2e+308 at x = 2.0): scale its outputs down, or choose another behaviour'
  bezier-handles-reach-beyond:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1e308 }
        interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.7, 1.7e308 } }
        out_tangent = { { 0.3, 0 }, { 1, 0 } }
        post_behaviour = "cycle_relative"
      }
    findings:
    - '7:20 TC117 `post_behaviour = "cycle_relative"` takes the curve beyond the largest float within one period after its last point (to about 2.7e+308 at x = 2.0): scale its outputs down, or choose another behaviour'
  a-steep-slope-that-stays-within:
    pass: |
      c = { input = { 0, 1e-300 } output = { 0, 1e300 } pre_behaviour = "gradient" }
  spans-beyond-the-floats-evaluate:
    pass: |
      c = { input = { -1e308, 1e308 } output = { -1.7e308, 1.7e308 } post_behaviour = "cycle" }
  cycle-relative-within:
    pass: |
      c = { input = { 0, 1 } output = { 0, 8e307 } post_behaviour = "cycle_relative" }
