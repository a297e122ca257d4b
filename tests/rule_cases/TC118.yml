# TC118 `declared-dimension`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC118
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
  - 5:16 TC118 the outputs of `lights.beacon.intensity` are tables of 3 numbers, but its declaration says `dimension = 1`
cases:
  colour-as-number:
    fail: |
      lights = { beacon = { colour = { input = { 0, 1 } output = { 0, 1 } } } }
    findings:
    - 1:60 TC118 the outputs of `lights.beacon.colour` are numbers, but its declaration says `dimension = 3`
  undeclared-curve:
    pass: |
      lights = { beacon = { size = { input = { 0, 1 } output = { { 0, 0 }, { 1, 1 } } } } }
  dimension-as-declared:
    pass: |
      lights = { beacon = { colour = { input = { 0, 1 } output = { { 0, 0, 0 }, { 1, 1, 1 } } } } }
