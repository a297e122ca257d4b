# TC003 `duplicate-key`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC003
failing_example:
  findings:
  - 4:3 TC003 key `output` is given twice in one table; the later value wins
cases: {}
