# TC114 `regressive-tangent`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC114
failing_example:
  findings:
  - 6:21 TC114 the handles of the bezier segment from point 1 to point 2 reach 1.5 and 0.5 of its width, so the curve runs backwards in time; evaluation shortens them to 1.32 and 0.441 (OpenUSD keep-ratio)
  fixed: |
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.5590830148023941, 1 } }
      out_tangent = { { 1.3227709555928178, 0 }, { 1, 1 } }
    }
cases:
  backwards-in-handle-in-dimension-2:
    fail: |
      c = {
        input = { 0, 2.50 }
        output = { { 0, 1 }, { 1, 3e0 } }
        interpolation = "bezier"
        in_tangent = { { 0, 0, 0, 1 }, { 1.5, 1, 3, 3 } }
        out_tangent = { { 1, 0, 1, 1 }, { 3, 1, 3, 3 } }
      }
    findings:
    - 5:44 TC114 the in handle of point 2 (output dimension 2) lies after its point, so the curve runs backwards in time; evaluation moves it onto the point
    fixed: |
      c = {
        input = { 0, 2.50 }
        output = { { 0, 1 }, { 1, 3e0 } }
        interpolation = "bezier"
        in_tangent = { { 0, 0, 0, 1 }, { 1.5, 1, 2.50, 3 } }
        out_tangent = { { 1, 0, 1, 1 }, { 3, 1, 3, 3 } }
      }
  no-fix-where-keep-ratio-flips-a-nearly-zero-handle:
    fail: |
      c = { input = { 3, 4 } output = { 0, 1 } interpolation = "bezier"
        in_tangent = { { 3, 0 }, { 3.999999, 0 } } out_tangent = { { 5, 0 }, { 4, 1 } } }
    findings:
    - '2:64 TC114 the handles of the bezier segment from point 1 to point 2 reach 2 and 1e-06 of its width, so the curve runs backwards in time; evaluation shortens them to 1 and -9.5e-06 (OpenUSD keep-ratio);
      no fix is offered: handles written there would not evaluate the same'
  backwards-out-handle:
    fail: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.5, 1 } } out_tangent = { { -0.5, 0 }, { 1, 1 } } }
    findings:
    - 2:59 TC114 the out handle of point 1 lies before its point, so the curve runs backwards in time; evaluation moves it onto the point
    fixed: |
      c = { input = { 0, 1 } output = { 0, 1 } interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.5, 1 } } out_tangent = { { 0, 0 }, { 1, 1 } } }
