# TC112 `conflicting-spelling`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC112
failing_example:
  findings:
  - '5:3 TC112 both `pre_behaviour` and `pre_behavior` are given: they are one setting, keep one'
cases:
  not-also-a-spelling-warning:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behavior = "cycle" post_behaviour = "cycle" }
    findings:
    - '1:66 TC112 both `post_behavior` and `post_behaviour` are given: they are one setting, keep one'
