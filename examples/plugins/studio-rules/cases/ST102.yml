# ST102 `rotation-starts-at-zero`: the cases, in targetcurves' form (its tests/rule_cases/README.md).
rule: ST102
failing_example:
  findings:
  - 1:42 ST102 a rotation starts at 0 (the rest pose), not at 90 degrees
cases:
  as-written:
    fail: |
      arm = { rotation = { input = { 0, 1 } output = { -4.50, 0 } } }
    findings:
    - 1:50 ST102 a rotation starts at 0 (the rest pose), not at -4.50 degrees
  another-key:
    pass: |
      arm = { spin = { input = { 0, 1 } output = { 90, 0 } } }
