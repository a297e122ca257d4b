# TC111 `behaviour-spelling`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC111
failing_example:
  findings:
  - '4:3 TC111 `pre_behavior` is the other spelling of `pre_behaviour`: write `pre_behaviour`'
  fixed: |
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
    }
cases:
  name-key:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } pre_behavior = "cycle" }
    findings:
    - '1:42 TC111 `pre_behavior` is the other spelling of `pre_behaviour`: write `pre_behaviour`'
    fixed: |
      c = { input = { 0, 1 } output = { 0, 1 } pre_behaviour = "cycle" }
  bracketed-string-key:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } ["pre_behavior"] = "cycle" }
    findings:
    - '1:42 TC111 `pre_behavior` is the other spelling of `pre_behaviour`: write `pre_behaviour`'
    fixed: |
      c = { input = { 0, 1 } output = { 0, 1 } ["pre_behaviour"] = "cycle" }
  post-side:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behavior = "cycle" }
    findings:
    - '1:42 TC111 `post_behavior` is the other spelling of `post_behaviour`: write `post_behaviour`'
    fixed: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "cycle" }
