#!/usr/bin/env -S /usr/bin/python3
"""In-situ cost of BTIT*'s termination checks, from btit's trial records.

Reads results directories written by `btit run` (descriptor.json and trials.jsonl; see
experiments/README.md) and prints a Markdown table (or JSON with --json) per lab and termination
policy over the BTIT* trials whose progress properties include `termination seconds`:

- share of planning time in termination checks: `termination seconds` / `planning_time`
  (median and maximum over trials);
- termination checks per vertex expansion: `termination checks` / `vertex expansions`
  (median over trials);
- vertex expansions to the first solution: the progress property
  `first solution expansions` when the planner reports it (median over solved trials), else "-".

The lab is the problem file's name without `.problem.json` (descriptor.json "problem"), or the
world's name when descriptor.json is resolved (the problem inlined, as `btit run` writes it); the policy
is the trial's `parameters.termination`. Trials without the properties are counted and skipped.

Example:
    /usr/bin/python3 analysis/termination_overhead.py results/dir results/lq
"""

import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import trial_records  # noqa: E402

SECONDS = "termination seconds"
CHECKS = "termination checks"
EXPANSIONS = "vertex expansions"
FIRST = "first solution expansions"


class OverheadError(Exception):
    """Bad input: the message names the file, the line and the field."""


def read_results(path):
    """(lab, [records]) of one results directory (or a trials.jsonl beside descriptor.json)."""
    directory = path if os.path.isdir(path) else os.path.dirname(os.path.abspath(path))
    descriptor = os.path.join(directory, "descriptor.json")
    lab = "unknown"
    if os.path.exists(descriptor):
        try:
            with open(descriptor, encoding="utf-8") as f:
                problem = json.load(f).get("problem", "")
        except json.JSONDecodeError as e:
            raise OverheadError(f"{descriptor}: malformed JSON: {e}") from e
        if isinstance(problem, str) and problem:
            lab = os.path.basename(problem).replace(".problem.json", "")
        elif isinstance(problem, dict):  # a resolved descriptor (btit run): the world's name
            world = problem.get("world")
            if isinstance(world, dict) and isinstance(world.get("name"), str) and world["name"]:
                lab = world["name"]
    try:
        records = [record for _, record in trial_records.read_trials(path, required=())]
    except trial_records.TrialsError as error:
        raise OverheadError(str(error)) from None
    return lab, records


def number(value):
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def overhead_rows(results):
    """Rows per (lab, policy) from [(lab, records)]; and the number of trials skipped."""
    groups = {}
    skipped = 0
    for lab, records in results:
        for r in records:
            progress = r.get("progress") or {}
            seconds = number(progress.get(SECONDS))
            checks = number(progress.get(CHECKS))
            expansions = number(progress.get(EXPANSIONS))
            planning = number(r.get("planning_time"))
            if r.get("planner") != "btitstar" or seconds is None or not planning:
                skipped += 1
                continue
            policy = (r.get("parameters") or {}).get("termination", "?")
            g = groups.setdefault((lab, policy), {"share": [], "per_expansion": [], "first": [],
                                                  "trials": 0})
            g["trials"] += 1
            g["share"].append(seconds / planning)
            if checks is not None and expansions:
                g["per_expansion"].append(checks / expansions)
            first = number(progress.get(FIRST))
            if first is not None and r.get("first_solution"):
                g["first"].append(first)
    rows = []
    for (lab, policy), g in sorted(groups.items()):
        rows.append({
            "lab": lab, "policy": policy, "trials": g["trials"],
            "share_median": statistics.median(g["share"]),
            "share_max": max(g["share"]),
            "checks_per_expansion": statistics.median(g["per_expansion"])
            if g["per_expansion"] else None,
            "first_solution_expansions": statistics.median(g["first"]) if g["first"] else None,
        })
    return rows, skipped


def markdown(rows, skipped):
    lines = ["| lab | policy | trials | share of planning time in termination checks "
             "(median, max) | checks per expansion | expansions to first solution |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        per = f"{r['checks_per_expansion']:.2f}" if r["checks_per_expansion"] is not None else "-"
        first = (f"{r['first_solution_expansions']:.0f}"
                 if r["first_solution_expansions"] is not None else "-")
        lines.append(f"| {r['lab']} | `{r['policy']}` | {r['trials']} | "
                     f"{100 * r['share_median']:.3f}%, {100 * r['share_max']:.3f}% | {per} | "
                     f"{first} |")
    if skipped:
        lines.append("")
        lines.append(f"{skipped} trial(s) skipped: not BTIT*, or no `{SECONDS}` property, or "
                     "no planning time.")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="results directories or trials.jsonl files")
    parser.add_argument("--json", action="store_true", help="print JSON rows instead")
    args = parser.parse_args(argv)
    try:
        rows, skipped = overhead_rows([read_results(p) for p in args.results])
    except OverheadError as e:
        print(f"termination_overhead: error: {e}", file=sys.stderr)
        return trial_records.EXIT_BAD_INPUT
    if args.json:
        print(json.dumps({"rows": rows, "skipped": skipped}, indent=1))
    else:
        sys.stdout.write(markdown(rows, skipped))
    return 0


if __name__ == "__main__":
    sys.exit(main())
