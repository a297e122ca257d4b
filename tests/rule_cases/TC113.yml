# TC113 `unknown-curve-key`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC113
failing_example:
  findings:
  - 4:3 TC113 a curve does not use the key `intepolation`; did you mean `interpolation`?
cases:
  positional-and-integer-keys:
    fail: |
      c = { input = { 0 } output = { 0 }, 5, ["Input"] = 1, [3] = 2 }
    findings:
    - '1:37 TC113 a curve has no positional entries: this value is not used'
    - 1:40 TC113 a curve does not use the key `Input`
    - 1:55 TC113 a curve does not use the key `[3]`
  no-suggestion-of-a-key-the-curve-has:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } outptu = { 1 } }
    findings:
    - 1:42 TC113 a curve does not use the key `outptu`
  suggests-a-key-the-curve-lacks:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behavoir = "cycle" }
    findings:
    - 1:42 TC113 a curve does not use the key `post_behavoir`; did you mean `post_behaviour`?
