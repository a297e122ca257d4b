# TC105 `output-dimension`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC105
failing_example:
  findings:
  - 3:34 TC105 output 3 has 1 number, but the other outputs have 2
cases:
  table-among-numbers:
    fail: |
      c = { input = { 0, 1, 2 } output = { 0, { 1 }, 2 } }
    findings:
    - 1:41 TC105 output 2 is a table, but the other outputs are numbers (a scalar curve)
  one-row-short:
    fail: |
      c = {
        input = { 0, 1, 2, 3 }
        output = { {0, 0, 0}, {1, 1, 1}, {2, 2}, {3, 3, 3} }
      }
    findings:
    - 3:36 TC105 output 3 has 2 numbers, but the other outputs have 3
  number-among-tables:
    fail: |
      c = { input = { 0, 1, 2 } output = { { 0, 0 }, 1, { 2, 2 } } }
    findings:
    - 1:48 TC105 output 2 is a number, but the other outputs are tables of 2 numbers
  empty-tables:
    fail: |
      c = { input = { 0, 1 } output = { { }, { } } }
    findings:
    - '1:33 TC105 the outputs are empty tables: give each point''s D numbers'
