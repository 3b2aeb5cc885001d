#!/usr/bin/env -S /usr/bin/python3
"""Plan every configuration of the components experiments once and re-check each solution.

Usage:
    /usr/bin/python3 experiments/components/recheck.py [DESCRIPTOR.json ...] [--btit PATH]
        [--seed S] [--time T] [--out DIR]

For each descriptor (default: every experiments/components/*.json) and each of its planner
configurations, `btit plan` runs on the descriptor's problem with the configuration's
parameters (planner_defaults merged under them, as `btit run` does), its budget (or --time)
and --seed, and writes a solution file; analysis/worldcheck.py, an independent Python
re-implementation of the geometry, then checks every state of the solution's dense trajectory
against the world. Prints one Markdown row per plan. Exit status: 0 when every solution passes,
1 when one fails the re-check or a planner errs, 2 on bad input.
"""

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PYTHON = "/usr/bin/python3"


def configurations(path):
    with open(path, encoding="utf-8") as stream:
        descriptor = json.load(stream)
    problem = os.path.normpath(os.path.join(os.path.dirname(path), descriptor["problem"]))
    defaults = descriptor.get("planner_defaults", {})
    for config in descriptor["planners"]:
        planner = config["planner"]
        parameters = dict(defaults.get(planner, {}).get("parameters", {}))
        parameters.update(config.get("parameters", {}))
        yield (descriptor["name"], problem, config.get("label", planner), planner, parameters,
               float(descriptor.get("time", 2.0)))


def text(value):
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("descriptors", nargs="*")
    parser.add_argument("--btit", default=os.path.join(ROOT, "build", "bin", "btit"))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--time", type=float, help="budget per plan (default: the descriptor's)")
    parser.add_argument("--out", help="keep the solution files here")
    args = parser.parse_args(argv)
    descriptors = args.descriptors or sorted(
        glob.glob(os.path.join(ROOT, "experiments", "components", "*.json")))
    out = args.out or tempfile.mkdtemp(prefix="btit-recheck-")
    os.makedirs(out, exist_ok=True)
    print("| experiment | configuration | exit | cost | independent re-check |")
    print("|---|---|---|---|---|")
    failed = 0
    checked = 0
    for path in descriptors:
        try:
            rows = list(configurations(path))
        except (OSError, ValueError, KeyError) as error:
            print(f"recheck.py: error: {path}: {error}", file=sys.stderr)
            return 2
        for k, (name, problem, label, planner, parameters, budget) in enumerate(rows):
            solution = os.path.join(out, f"{name}.{k}.json")
            command = [args.btit, "plan", problem, "--planner", planner, "--time",
                       str(args.time or budget), "--seed", str(args.seed), "--out", solution]
            for key, value in sorted(parameters.items()):
                command += ["--set", f"{key}={text(value)}"]
            try:
                plan = subprocess.run(command, capture_output=True, text=True)
            except OSError as error:
                print(f"recheck.py: error: --btit {args.btit}: {error}", file=sys.stderr)
                return 2
            if plan.returncode == 1:
                print(f"| {name} | {label} | 1 (no solution) | - | - |")
                continue
            if plan.returncode != 0:
                failed += 1
                print(f"| {name} | {label} | {plan.returncode} | - | planner error: "
                      f"{plan.stderr.strip().splitlines()[-1] if plan.stderr.strip() else ''} |")
                continue
            with open(solution, encoding="utf-8") as stream:
                cost = json.load(stream)["cost"]
            check = subprocess.run([PYTHON, os.path.join(ROOT, "analysis", "worldcheck.py"),
                                    problem, "--solution", solution, "--quiet"],
                                   capture_output=True, text=True)
            checked += 1
            verdict = "passes" if check.returncode == 0 else "FAILS"
            if check.returncode != 0:
                failed += 1
                verdict += ": " + (check.stdout + check.stderr).strip().replace("\n", " ")[:200]
            print(f"| {name} | {label} | 0 | {cost:.2f} | {verdict} |", flush=True)
    print(f"\n{checked} solutions re-checked, {failed} failures; solution files in {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
