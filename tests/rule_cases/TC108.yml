# TC108 `unknown-interpolation`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC108
failing_example:
  findings:
  - '4:19 TC108 unknown interpolation `"linaer"`; did you mean `linear`? (known: step, linear, bezier)'
  fixed: |
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "linear"
    }
cases:
  per-point-fixes:
    fail: |
      c = { input = { 0, 1, 2 } output = { 0, 1, 0 } interpolation = { "Linear", "stpe", "linear" } }
    findings:
    - '1:66 TC108 unknown interpolation of point 1 `"Linear"`; did you mean `linear`? (known: step, linear, bezier)'
    - '1:76 TC108 unknown interpolation of point 2 `"stpe"`; did you mean `step`? (known: step, linear, bezier)'
    fixed: |
      c = { input = { 0, 1, 2 } output = { 0, 1, 0 } interpolation = { "linear", "step", "linear" } }
