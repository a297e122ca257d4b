# ST101 `light-cycles`: the cases, in targetcurves' form (its tests/rule_cases/README.md).
rule: ST101
failing_example:
  findings:
  - '4:20 ST101 a light''s curve cycles: its post_behaviour is "constant", not "cycle"'
  fixed: |
    light = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycle"
    }
cases:
  a-light-deeper-in-the-path-without-a-behaviour:
    fail: |
      lamp = { light = { input = { 0, 1 } output = { 0, 1 } } }
    findings:
    - '1:18 ST101 a light''s curve cycles: give it post_behaviour = "cycle"'
  not-a-light:
    pass: |
      door = { input = { 0, 1 } output = { 0, 1 } }
