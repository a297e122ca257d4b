# TC006 `include-case`: what the rule finds (exactly: code, line:column, message), what it
# leaves alone, and what its fixes write. Run by tests/test_rule_cases.py; format: tests/rule_cases/README.md.
rule: TC006
failing_example:
  findings:
  - '1:9 TC006 include path `TESTS/hostile/EMPTY.graphics` names `tests/hostile/empty.graphics` in another letter case: found on Windows and macOS, not on Linux; write it as on disk'
  fixed: |
    include "tests/hostile/empty.graphics"
cases: {}
