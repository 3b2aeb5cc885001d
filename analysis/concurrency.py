#!/usr/bin/env -S /usr/bin/python3
"""The paired effect of running two trials at once against one (issue 25 item 3).

Usage:
    /usr/bin/python3 analysis/concurrency.py ONE --against TWO [-o FILE.md]
        [--one-name TEXT] [--two-name TEXT] [--confidence 0.95]

ONE holds experiments run one trial at a time with nothing else on the machine; TWO the same
experiments (the same descriptors but for the trial count: trial k has the same seed in both)
run two at a time, one per core (the study's Slurm tasks). For each experiment and
configuration in both: the median first-solution time of each, the median of the per-seed
ratios TWO / ONE with PDT's order-statistic interval (analysis/replicate.py's configuration
table), and how many pairs found the same first solution (the same cost: a run with a fixed
seed makes the same decisions until its time limit, so the pair differs only in speed).
Experiments whose trials come from other builds on the two sides are left out (named). The
output is one Markdown section that analysis/report.py --concurrency quotes; it ends with the
command that made it (without -o).
Exit status 2 on bad input, naming the file and the field.
"""

import argparse
import os
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import replicate  # noqa: E402
import report  # noqa: E402

PROG = "concurrency.py"


def same_first_solutions(one, two, label):
    """(pairs with the same (trial, seed) solved in both, of them with the same first cost)."""
    by_trial = {(t["trial"], t["seed"]): t for t in one if t["label"] == label}
    both, same = 0, 0
    for t in two:
        match = by_trial.get((t["trial"], t["seed"])) if t["label"] == label else None
        if match is None:
            continue
        a, b = t.get("first_solution"), match.get("first_solution")
        if t.get("status") != "solved" or match.get("status") != "solved" or not a or not b:
            continue
        both += 1
        same += abs(a["cost"] - b["cost"]) <= 1e-9 * max(1.0, abs(b["cost"]))
    return both, same


def section(one_root, two_root, confidence, one_name=None, two_name=None, argv=None):
    one, two = report.read_results(one_root), report.read_results(two_root)
    # Only the same build on both sides: anything else would mix code changes into the effect.
    common, other_builds = [], []
    for name in sorted(set(one) & set(two)):
        builds = (set(report.record_builds(one[name][2])), set(report.record_builds(two[name][2])))
        (common if builds[0] == builds[1] else other_builds).append(name)
    if not common:
        raise report.InputError(f"{one_root}, {two_root}: no experiment in both with the same "
                                "build" + (f" ({', '.join(other_builds)} differ)"
                                           if other_builds else ""))
    one = {name: one[name] for name in common}
    two = {name: two[name] for name in common}
    one_name, two_name = one_name or f"`{one_root}`", two_name or f"`{two_root}`"
    out = ["## Two trials at once against one", "",
           f"The same trials (same experiment, trial index and seed) run one at a time "
           f"({one_name}, \"old\" below) and two at a time, one per core ({two_name}, \"new\"): "
           "the per-seed ratio new / old is the cost of sharing the machine with a second trial "
           "(its memory system and caches; each trial has a core of its own in both).", ""]
    out += replicate.configuration_lines(one, two, confidence)
    checks = []
    for name in common:
        for label in report.rows_by_label(one[name][2], confidence):
            both, same = same_first_solutions(one[name][2], two[name][2], label)
            if both:
                checks.append(f"{name} {label}: {same} of {both}")
    out += ["", "Pairs solved in both whose first solutions have the same cost (the same "
            "decisions): " + "; ".join(checks) + "."]
    if other_builds:
        out += ["", "Left out (their trials come from other builds on the two sides, so the "
                "ratio would mix code changes into it): "
                + ", ".join(f"`{n}`" for n in other_builds) + "."]
    if argv is not None:
        out += ["", "Made by `/usr/bin/python3 analysis/concurrency.py "
                + " ".join(shlex.quote(a) for a in argv) + "`."]
    return "\n".join(out) + "\n"


def recorded(argv):
    """The arguments as the section records them: without the output file."""
    kept, skip = [], False
    for arg in argv:
        if skip:
            skip = False
        elif arg in ("-o", "--output"):
            skip = True
        elif not arg.startswith("--output="):
            kept.append(arg)
    return kept


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("one", help="results root: one trial at a time")
    parser.add_argument("--against", required=True, help="results root: two at a time")
    parser.add_argument("-o", "--output")
    parser.add_argument("--one-name")
    parser.add_argument("--two-name")
    parser.add_argument("--confidence", type=float, default=0.95)
    args = parser.parse_args(argv)
    try:
        text = section(args.one, args.against, args.confidence, args.one_name, args.two_name,
                       recorded(argv if argv is not None else sys.argv[1:]))
    except report.InputError as error:
        print(f"{PROG}: {error}", file=sys.stderr)
        return 2
    if args.output:
        with open(args.output + ".tmp", "w") as stream:
            stream.write(text)
        os.replace(args.output + ".tmp", args.output)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
