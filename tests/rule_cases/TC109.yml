# TC109 `wrong-type`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC109
failing_example:
  findings:
  - 2:16 TC109 input 2 is a string (`"1"`), not a number
  - 4:20 TC109 `post_behaviour` must be a string (`"constant"`, `"cycle"`...), not a number
cases:
  nil-is-not-an-order-problem:
    fail: |
      c = { input = { 0, nil, 2 } output = { 0, 1, 2 } }
    findings:
    - 1:20 TC109 input 2 is nil, not a number
  named-key-in-a-list:
    fail: |
      c = { input = { 0, 1, x = 2 } output = { 0, 1 } }
    findings:
    - 1:23 TC109 `input` must be a list of points, but has the key `x`
  string-in-an-output-row:
    fail: |
      c = { input = { 0, 1 } output = { {0, 1}, {1, "a"} } }
    findings:
    - 1:47 TC109 output 2, entry 2 is a string (`"a"`), not a number
  at-each-value:
    fail: |
      c = {
        input = { 0, true, {1}, 3 }
        output = { 0, "x", 2, 3 }
        interpolation = { "linear", 2, "step", "step" }
        pre_behaviour = { }
      }
    findings:
    - 2:16 TC109 input 2 is a boolean (`true`), not a number
    - 2:22 TC109 input 3 is a table, not a number
    - 3:17 TC109 output 2 is a string (`"x"`), not a number or a table of numbers
    - 4:31 TC109 interpolation 2 is a number, not a string
    - 5:19 TC109 `pre_behaviour` must be a string (`"constant"`, `"cycle"`...), not a table
  no-cascade:
    fail: |
      c = { input = "0, 1" output = { 0, 1, 2 } interpolation = "bezier" }
    findings:
    - 1:15 TC109 `input` must be a table of numbers, not a string (`"0, 1"`)
  named-key-in-an-output-row:
    fail: |
      c = { input = { 0, 1 } output = { {0, 1}, {1, y = 2} } }
    findings:
    - 1:43 TC105 output 2 has 1 number, but the other outputs have 2
    - 1:47 TC109 output 2 must be a list of numbers, but has the key `y`
