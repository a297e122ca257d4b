# TC119 `output-out-of-range`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC119
declarations: |
  [curves."lights.*.intensity"]
  dimension = 1
  output-range = [0, 10]

  [curves."lights.*.colour"]
  dimension = 3
  output-range = [[0, 1], [0, 1], [0, 1]]

  [curves."camera.shake"]
  output-range = [-0.5, 0.5]
failing_example:
  findings:
  - 5:25 TC119 output 3 (12) is above the declared range [0, 10]
  - 7:23 TC119 between points 1 and 2 the curve reaches 10.71875 at input 0.8955078125, above the declared range [0, 10]
cases:
  below:
    fail: |
      lights = { beacon = { intensity = { input = { 0, 1 } output = { -1, 5 } } } }
    findings:
    - 1:65 TC119 output 1 (-1) is below the declared range [0, 10]
  component:
    fail: |
      lights = { beacon = { colour = { input = { 0, 1 } output = { { 0, 0.5, 1 }, { 1, 1.5, 1 } } } } }
    findings:
    - 1:82 TC119 component 2 of output 2 (1.5) is above the declared range [0, 1]
  segment-below:
    fail: |
      lights = { beacon = { intensity = {
        input = { 0, 1 }
        output = { 0, 5 }
        in_tangent = { { 0, 0 }, { 0.7, 5 } }
        out_tangent = { { 0.3, -4 }, { 1, 5 } }
        interpolation = "bezier"
      } } }
    findings:
    - 5:19 TC119 between points 1 and 2 the curve reaches -1.02479338842975 at input 0.172351615326822, below the declared range [0, 10]
  segment-component:
    fail: |
      camera = { shake = {
        input = { 0, 1 }
        output = { { 0, 0 }, { 0.5, 0 } }
        in_tangent = { { 0, 0, 0, 0 }, { 0.7, 0.9, 0.7, 0 } }
        out_tangent = { { 0.3, 0, 0.3, 0 }, { 1, 0.5, 1, 0 } }
        interpolation = "bezier"
      } }
    findings:
    - 5:19 TC119 between points 1 and 2 the curve (component 1) reaches 0.602479338842975 at input 0.827648384673178, above the declared range [-0.5, 0.5]
  linear-at-points-only:
    pass: |
      lights = { beacon = { intensity = { input = { 0, 1, 2 } output = { 0, 10, 0 } } } }
  cycle-relative-outside-points:
    pass: |
      lights = { beacon = { intensity = { input = { 0, 1 } output = { 0, 10 } post_behaviour = "cycle_relative" } } }
