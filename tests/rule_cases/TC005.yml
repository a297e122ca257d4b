# TC005 `include-backslash`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC005
failing_example:
  findings:
  - '1:9 TC005 include path `tests\hostile\empty.graphics` uses `\` as a separator, which only Windows reads: write `/` (`tests/hostile/empty.graphics`), which every system reads'
  fixed: |
    include "tests/hostile/empty.graphics"
cases:
  a-backslash-in-another-string:
    pass: |
      label = "tests\\hostile"
