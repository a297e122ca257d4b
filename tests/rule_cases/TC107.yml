# TC107 `unknown-behaviour`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC107
failing_example:
  findings:
  - '4:20 TC107 unknown post_behaviour `"cycel"`; did you mean `cycle`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
  fixed: |
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycle"
    }
cases:
  certain-fix-cycel:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "cycel" -- kept
      }
    findings:
    - '4:19 TC107 unknown pre_behaviour `"cycel"`; did you mean `cycle`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
    fixed: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "cycle" -- kept
      }
  certain-fix-oscillate:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "Oscillate" -- kept
      }
    findings:
    - '4:19 TC107 unknown pre_behaviour `"Oscillate"`; did you mean `oscillate`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
    fixed: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "oscillate" -- kept
      }
  certain-fix-cycle-relative:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "cycle-relative" -- kept
      }
    findings:
    - '4:19 TC107 unknown pre_behaviour `"cycle-relative"`; did you mean `cycle_relative`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
    fixed: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "cycle_relative" -- kept
      }
  certain-fix-osc:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "osc" -- kept
      }
    findings:
    - '4:19 TC107 unknown pre_behaviour `"osc"`; did you mean `oscillate`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
    fixed: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "oscillate" -- kept
      }
  certain-fix-constnat:
    fail: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "constnat" -- kept
      }
    findings:
    - '4:19 TC107 unknown pre_behaviour `"constnat"`; did you mean `constant`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
    fixed: |
      c = {
        input = { 0, 1 }
        output = { 0, 1 }
        pre_behaviour = "constant" -- kept
      }
  only-a-suggestion-relative:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "relative" }
    findings:
    - '1:59 TC107 unknown post_behaviour `"relative"`; did you mean `cycle_relative`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
  only-a-suggestion-cyc:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "cyc" }
    findings:
    - '1:59 TC107 unknown post_behaviour `"cyc"`; did you mean `cycle`? (known: constant, gradient, cycle, oscillate, cycle_relative)'
  only-a-suggestion-hold:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } post_behaviour = "hold" }
    findings:
    - '1:59 TC107 unknown post_behaviour `"hold"` (known: constant, gradient, cycle, oscillate, cycle_relative)'
