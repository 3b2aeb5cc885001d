#!/usr/bin/env -S /usr/bin/python3
"""Is each experiment under a results root what its committed descriptor describes?

Usage:
    /usr/bin/python3 analysis/conformance.py RESULTS_ROOT [--descriptors experiments]
        [--btit build/bin/btit] [-o FILE] [--check]

For every experiment directory under RESULTS_ROOT, the descriptor of the same `name` among the
study's folders of --descriptors (report.STUDY) is resolved by `btit validate` (over
experiments/defaults.json, the problem and its world inlined) and compared with the results:

- the resolved descriptor recorded in the directory (descriptor.json) must equal it in every
  field but `problem_source` (a path): the budget (`time`), `trials`, the planner
  configurations with all their parameters and adapter options, the problem and its world, the
  cost resolution and the seed;
- the trial records must hold exactly `trials` records of every configuration, no other
  label, and each record's `time_limit` must be the budget.

A run with --trials or --time overrides resolves to another descriptor, so it is a different
experiment and is reported as one. The differences found are written as JSON (default
RESULTS_ROOT/conformance.json: {"experiments": {name: {"descriptor": path, "differences":
[...]}}}, an empty list for an experiment that conforms), which analysis/report.py shows as
"not as described". --check recomputes them and exits 1 when the file differs: then an
experiment was re-run, a descriptor changed, or a world changed under committed results, and
the file (and the report) must say so. Exit status 2 on bad input.
"""

import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import trial_records  # noqa: E402

PROG = "conformance.py"
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
STUDY = report.STUDY
# Where descriptors of committed results are: the study's folders and the world-family studies
# (experiments/families/, run beside the study: analysis/families.py declares them).
FOLDERS = STUDY + ("families",)
EXIT_DIFFERS = 1
EXIT_BAD_INPUT = 2
# Fields of a resolved descriptor that do not change the experiment.
IGNORED = ("problem_source",)


# Bad input raises report.InputError, whose message names the file and the field.
InputError = report.InputError
read_json = report.read_json


def study_descriptors(folder):
    """{experiment name: descriptor path relative to the working directory}."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: no such descriptors directory")
    found = {}
    for group in FOLDERS:
        directory = os.path.join(folder, group)
        if not os.path.isdir(directory):
            continue
        for entry in sorted(os.listdir(directory)):
            if not entry.endswith(".json"):
                continue
            path = os.path.join(directory, entry)
            data = read_json(path)
            if not isinstance(data, dict) or "planners" not in data:
                continue
            name = data.get("name") or os.path.splitext(entry)[0]
            if name in found:
                raise InputError(f"{path}: field 'name': {name!r} is also {found[name]}")
            found[name] = path
    return found


def resolve(btit, path):
    """The resolved descriptor `btit validate` prints."""
    try:
        result = subprocess.run([btit, "validate", path], capture_output=True, text=True)
    except OSError as error:
        raise InputError(f"{btit}: cannot run ({error})") from None
    if result.returncode != 0:
        raise InputError(f"{path}: btit validate failed: {result.stderr.strip()}")
    try:
        return json.loads(result.stdout)
    except json.JSONDecodeError as error:
        raise InputError(f"{path}: btit validate printed no JSON ({error})") from None


def short(value, limit=60):
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def differences(described, recorded, path=""):
    """Human-readable differences between two resolved descriptors, by JSON path."""
    if isinstance(described, dict) and isinstance(recorded, dict):
        out = []
        for key in sorted(set(described) | set(recorded)):
            if not path and key in IGNORED:
                continue
            where = f"{path}.{key}" if path else key
            if key not in recorded:
                out.append(f"{where}: described {short(described[key])}, not recorded")
            elif key not in described:
                out.append(f"{where}: recorded {short(recorded[key])}, not described")
            else:
                out += differences(described[key], recorded[key], where)
        return out
    if isinstance(described, list) and isinstance(recorded, list):
        if len(described) != len(recorded):
            return [f"{path}: described {len(described)} entries, recorded {len(recorded)}"]
        out = []
        for k, (a, b) in enumerate(zip(described, recorded)):
            out += differences(a, b, f"{path}[{k}]")
        return out
    if described != recorded:
        return [f"{path}: described {short(described)}, recorded {short(recorded)}"]
    return []


def record_differences(described, directory):
    """What the trial records say against the described trials, labels and budget."""
    records = [r for _, r in trial_records.read_trials(directory)]
    labels = [p.get("label", p.get("planner")) for p in described.get("planners", [])]
    counts = {}
    for r in records:
        counts[r["label"]] = counts.get(r["label"], 0) + 1
    out = []
    trials = described.get("trials")
    problem = described.get("problem")
    worlds = problem.get("generated") if isinstance(problem, dict) else None
    if isinstance(worlds, list) and worlds and isinstance(trials, int):
        # A world-family sweep: `trials` per configuration and world.
        trials = trials * len(worlds)
    short_of = sorted({counts.get(label, 0) for label in labels if counts.get(label, 0) != trials})
    if short_of:
        out.append(f"trial records: described {trials} per configuration, recorded "
                   + ", ".join(str(c) for c in short_of) + " for "
                   + ", ".join(repr(l) for l in labels if counts.get(l, 0) != trials))
    others = sorted(set(counts) - set(labels))
    if others:
        out.append("trial records: configurations not described: "
                   + ", ".join(repr(l) for l in others))
    limits = sorted({r.get("time_limit") for r in records if r.get("time_limit") != described.get("time")},
                    key=str)
    if limits:
        out.append(f"trial records: time_limit {', '.join(map(str, limits))} where "
                   f"{described.get('time')} is described")
    return out


def conformance(root, descriptors, btit):
    named = study_descriptors(descriptors)
    experiments = {}
    for directory in report.experiment_directories(root):
        recorded = read_json(os.path.join(directory, "descriptor.json"))
        name = recorded.get("name") if isinstance(recorded, dict) else None
        if not isinstance(name, str):
            raise InputError(f"{directory}/descriptor.json: field 'name': expected a string")
        if name not in named:
            experiments[name] = {"descriptor": None, "differences": [
                f"no descriptor named {name!r} under {descriptors}/{{{','.join(FOLDERS)}}}"]}
            continue
        described = resolve(btit, named[name])
        try:
            found = differences(described, recorded) + record_differences(described, directory)
        except trial_records.TrialsError as error:
            raise InputError(str(error)) from None
        experiments[name] = {"descriptor": os.path.relpath(named[name], ROOT)
                             if os.path.isabs(named[name]) else named[name],
                             "differences": found}
    return {"experiments": experiments}


def dumps(document):
    return json.dumps(document, indent=1, sort_keys=True) + "\n"


def default_btit():
    return os.path.join(os.environ.get("BTIT_BUILD_DIR", os.path.join(ROOT, "build")), "bin",
                        "btit")


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", help="directory of experiment results directories")
    parser.add_argument("--descriptors", default="experiments",
                        help="folder of the study's descriptors (experiments)")
    parser.add_argument("--btit", default=None, help="the btit binary (build/bin/btit)")
    parser.add_argument("-o", "--out", help="output (default RESULTS_ROOT/conformance.json)")
    parser.add_argument("--check", action="store_true",
                        help="recompute and compare with the file instead of writing it")
    args = parser.parse_args(argv)
    out = args.out or os.path.join(args.results, "conformance.json")
    try:
        document = conformance(args.results, args.descriptors, args.btit or default_btit())
        committed = read_json(out) if args.check else None
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.check:
        if dumps(document) != dumps(committed):
            was, now = committed.get("experiments", {}), document["experiments"]
            for name in sorted(set(was) | set(now)):
                if was.get(name) != now.get(name):
                    print(f"{PROG}: {name}: {out} says {short(was.get(name), 200)}, the results "
                          f"and descriptors now give {short(now.get(name), 200)}",
                          file=sys.stderr)
            print(f"{PROG}: {out} is out of date; regenerate it with /usr/bin/python3 "
                  f"analysis/conformance.py {args.results} (and the report with "
                  "./scripts/reproduce.sh --report-only --commit-results)", file=sys.stderr)
            return EXIT_DIFFERS
        bad = sum(1 for e in document["experiments"].values() if e["differences"])
        print(f"{out}: agrees ({len(document['experiments']) - bad} experiments as described, "
              f"{bad} not)")
        return 0
    try:
        report.write_output(out, dumps(document), [args.results])
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
