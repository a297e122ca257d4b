# TC104 `tangent-size`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC104
failing_example:
  findings:
  - '6:19 TC104 out_tangent 1 has 3 numbers, but a scalar curve needs 2: the handle''s input and output'
cases:
  tangents-for-another-dimension:
    fail: |
      c = {
        input = { 0, 1 }
        output = { {0, 0, 0}, {1, 1, 1} }
        interpolation = "bezier"
        in_tangent = { {0, 0}, {0.7, 1} }
        out_tangent = { {0.3, 0}, {1, 1} }
      }
    findings:
    - '5:18 TC104 every sub-table of `in_tangent` has 2 numbers, but a 3-dimensional curve needs 6: an input and an output per dimension'
    - '6:19 TC104 every sub-table of `out_tangent` has 2 numbers, but a 3-dimensional curve needs 6: an input and an output per dimension'
