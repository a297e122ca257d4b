# TC001 `syntax-error`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC001
failing_example:
  findings:
  - '3:16 TC001 two separators in a row: write one `,` or `;` between entries'
cases: {}
