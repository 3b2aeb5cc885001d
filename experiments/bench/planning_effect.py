#!/usr/bin/env -S /usr/bin/python3
"""What a change of btit does to planning: first-solution times of two btit binaries, paired on
the same seeds (issue 31 item 3).

Usage:
    /usr/bin/python3 experiments/bench/planning_effect.py --before OLD/btit --after NEW/btit
        [--seeds 20] [--planners btitstar,abitstar,bitstar,eitstar,aitstar]
        [--problem NAME=PROBLEM.json:SECONDS ...] [--json FILE]

For each problem, planner and seed 1..N it runs `btit plan PROBLEM --planner P --seed S --time T
--out FILE` with each binary, one run at a time (the order of the two binaries alternates from
seed to seed, so a drift of the machine's speed falls on both alike), and reads the first
solution (time and cost) from the solution files. A planner run with a fixed seed makes the same
decisions whatever its speed until its time limit (experiments/README.md: its first solution is
identical between runs when found long before the limit), so where both binaries find a first
solution of the same cost, the ratio of their times (after / before) is the speed-up of the
change on that run. A pair whose first costs differ made different decisions (the change
altered one): it is counted and left out, not paired. Prints a Markdown table per problem:
pairs, median first-solution times, the median of the per-seed ratios with a 95% percentile
bootstrap interval (10,000 resamples of the seeds), and the pairs left out. --json writes every
run.

Time: seeds x planners x budget x 2 per problem (defaults: lab_dir at 1 s and lab_lq at 3 s,
20 seeds, 5 planners: about 14 minutes). The runs are the measurement: give them a machine with
nothing else running (one run at a time leaves the other cores idle).
Exit status 0, 1 when a run failed (its output is printed), 2 on bad arguments.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT_PROBLEMS = ["lab_dir=environments/worlds/lab_dir.problem.json:1",
                    "lab_lq=environments/worlds/lab_lq.problem.json:3"]
NAMES = {"btitstar": "BTIT*", "abitstar": "ABIT*", "bitstar": "BIT*", "eitstar": "EIT*",
         "aitstar": "AIT*"}


def parse_problem(text):
    name, sep, rest = text.partition("=")
    path, sep2, seconds = rest.rpartition(":")
    try:
        budget = float(seconds)
    except ValueError:
        budget = -1.0
    if not (sep and sep2 and name and path and budget > 0):
        raise argparse.ArgumentTypeError(f"--problem {text!r}: expected NAME=PROBLEM.json:SECONDS")
    return name, path, budget


def first_solution(path):
    """(time, cost) of a solution file's first improvement, or None (no solution)."""
    try:
        with open(path) as stream:
            solution = json.load(stream)
    except (OSError, ValueError):
        return None
    improvements = solution.get("improvements") or []
    if not improvements:
        return None
    return improvements[0]["t"], improvements[0]["cost"]


def run(binary, problem, planner, seed, budget, out):
    command = [binary, "plan", problem, "--planner", planner, "--seed", str(seed),
               "--time", str(budget), "--out", out]
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if result.returncode not in (0, 1):  # 1: no solution within the time limit
        sys.stderr.write(f"planning_effect.py: {' '.join(command)} exited {result.returncode}:\n"
                         f"{result.stderr}")
        sys.exit(1)
    return first_solution(out) if result.returncode == 0 else None


def bootstrap_median(values, samples=10000, seed=31):
    rng = np.random.default_rng(seed)
    values = np.asarray(values)
    picks = rng.integers(0, len(values), size=(samples, len(values)))
    medians = np.median(values[picks], axis=1)
    return float(np.percentile(medians, 2.5)), float(np.percentile(medians, 97.5))


def summarize(runs):
    pairs, differ, unsolved = [], 0, 0
    for entry in runs:
        before, after = entry["before"], entry["after"]
        if before is None or after is None:
            unsolved += 1
            continue
        if abs(before[1] - after[1]) > 1e-9 * max(1.0, abs(before[1])):
            differ += 1
            continue
        pairs.append((before[0], after[0]))
    row = {"pairs": len(pairs), "decisions_differ": differ, "unsolved": unsolved}
    if pairs:
        ratios = [a / b for b, a in pairs]
        row.update({"before_ms": 1e3 * float(np.median([b for b, _ in pairs])),
                    "after_ms": 1e3 * float(np.median([a for _, a in pairs])),
                    "ratio": float(np.median(ratios)),
                    "interval": bootstrap_median(ratios) if len(ratios) > 1 else None})
    return row


def main(argv=None):
    parser = argparse.ArgumentParser(prog="planning_effect.py", description=__doc__.split("\n")[0])
    parser.add_argument("--before", required=True)
    parser.add_argument("--after", required=True)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--planners", default="btitstar,abitstar,bitstar,eitstar,aitstar")
    parser.add_argument("--problem", action="append", type=parse_problem)
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    if args.seeds < 2:
        parser.error(f"--seeds {args.seeds}: at least 2")
    for binary in (args.before, args.after):
        if not os.access(binary, os.X_OK):
            parser.error(f"{binary}: not an executable")
    problems = args.problem or [parse_problem(p) for p in DEFAULT_PROBLEMS]
    planners = [p for p in args.planners.split(",") if p]
    document = {"before": args.before, "after": args.after, "problems": {}}
    with tempfile.TemporaryDirectory() as scratch:
        for name, problem, budget in problems:
            document["problems"][name] = {"problem": problem, "time": budget, "planners": {}}
            for planner in planners:
                runs = []
                for seed in range(1, args.seeds + 1):
                    entry = {"seed": seed}
                    sides = ("before", "after") if seed % 2 else ("after", "before")
                    for side in sides:
                        binary = args.before if side == "before" else args.after
                        entry[side] = run(binary, problem, planner, seed, budget,
                                          os.path.join(scratch, f"{side}.json"))
                    runs.append(entry)
                document["problems"][name]["planners"][planner] = {"runs": runs,
                                                                   "summary": summarize(runs)}
    if args.json:
        with open(args.json, "w") as stream:
            json.dump(document, stream, indent=1)
            stream.write("\n")
    for name, entry in document["problems"].items():
        print(f"\n`{name}` ({entry['problem']}, {entry['time']:g} s, seeds 1-{args.seeds}):\n")
        print("| planner | pairs | first solution before, ms | after, ms | after / before per "
              "seed (median, 95% bootstrap) | decisions differ | unsolved in either |")
        print("|---|---|---|---|---|---|---|")
        for planner, result in entry["planners"].items():
            s = result["summary"]
            if s["pairs"]:
                interval = s["interval"]
                ratio = f"{s['ratio']:.2f}" + (f" [{interval[0]:.2f}, {interval[1]:.2f}]"
                                               if interval else "")
                times = f"{s['before_ms']:.1f} | {s['after_ms']:.1f}"
            else:
                ratio, times = "-", "- | -"
            print(f"| {NAMES.get(planner, planner)} | {s['pairs']} | {times} | {ratio} | "
                  f"{s['decisions_differ']} | {s['unsolved']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
