"""Merging the reports of a sharded run (`lint --shard K/N`) into one: `targetcurves
merge-reports` (docs/lint.md#shards). JSON (`--output-format json` and `gitlab`): the arrays
joined, in order of file and place; SARIF: one run, the rules of every run once, the results of
all, successful when every run was.
"""

from __future__ import annotations

import json
from collections.abc import Sequence


class MergeError(ValueError):
    """A report that cannot be merged (named in the message)."""


def merge_reports(reports: Sequence[tuple[str, str]]) -> str:
    """(name, text) of each report, all of one format, merged; the text of the merged report."""
    if not reports:
        raise MergeError("no report to merge")
    logs = []
    for name, text in reports:
        try:
            logs.append(json.loads(text))
        except ValueError as error:
            raise MergeError(f"{name}: not a JSON or SARIF report ({error})") from None
    kinds = {_kind(name, log) for (name, _), log in zip(reports, logs, strict=True)}
    if len(kinds) > 1:
        raise MergeError(
            "the reports are of different formats (" + ", ".join(sorted(kinds)) + "); merge one format at a time"
        )
    if kinds == {"sarif"}:
        return json.dumps(_merge_sarif(logs), indent=2, ensure_ascii=False) + "\n"
    merged = [entry for log in logs for entry in log]
    merged.sort(key=_place)
    return json.dumps(merged, indent=2, ensure_ascii=False) + "\n"


def _kind(name: str, log: object) -> str:
    if isinstance(log, dict) and isinstance(log.get("runs"), list):
        return "sarif"
    if isinstance(log, list) and all(isinstance(entry, dict) for entry in log):
        return "json"
    raise MergeError(f"{name}: neither a JSON array of findings nor a SARIF log")


def _place(entry: dict) -> tuple:
    # lint's JSON (filename, location) and GitLab's Code Quality (location.path, lines.begin)
    location = entry.get("location") or {}
    if "filename" in entry:
        return (str(entry.get("filename")), location.get("row", 0), location.get("column", 0), str(entry.get("code")))
    lines = location.get("lines") or {}
    return (str(location.get("path", "")), lines.get("begin", 0), 0, str(entry.get("check_name", "")))


def _merge_sarif(logs: list[dict]) -> dict:
    runs = [run for log in logs for run in log["runs"]]
    if not runs:
        raise MergeError("the SARIF logs hold no run")
    first = runs[0]
    rules: list[dict] = []
    index: dict[str, int] = {}
    results = []
    successful = True
    for run in runs:
        driver = run.get("tool", {}).get("driver", {})
        if driver.get("name") != first.get("tool", {}).get("driver", {}).get("name"):
            raise MergeError("the SARIF logs come from different tools")
        for rule in driver.get("rules", []):
            if rule.get("id") not in index:
                index[rule.get("id")] = len(rules)
                rules.append(rule)
        for result in run.get("results", []):
            result = dict(result)
            if result.get("ruleId") in index:
                result["ruleIndex"] = index[result["ruleId"]]
            results.append(result)
        successful = successful and all(i.get("executionSuccessful", True) for i in run.get("invocations", []))
    merged = dict(first)
    merged["tool"] = {"driver": {**first["tool"]["driver"], "rules": rules}}
    merged["invocations"] = [{"executionSuccessful": successful}]
    merged["results"] = results
    return {**logs[0], "runs": [merged]}
