#!/usr/bin/env -S /usr/bin/python3
"""Budgets and memory of `btit run` trials: how far each planner overshoots its time budget.

Reads results directories (or trials.jsonl files) of `btit run` and prints, per experiment
(the lab) and configuration label: the trials, the largest and the median overshoot of the
planning time over the budget (`planning_time - time_limit`), the same for the trial's wall
time (`wall_time - time_limit`: fork, setup, planning, report and exit), the largest setup
time (`overhead.setup`: loading the problem, building the planner; before the budget starts)
and the largest time from the report to the reaped child (`overhead.report_and_exit`:
reporting, exit, no teardown), the largest peak RSS
(`peak_memory_kib`), the largest number of samples (progress property `samples`) and the
median bytes of peak RSS per sample.

Exit status: 0 when every configuration's largest planning-time overshoot is at most
--limit-ms (50 ms by default) and every trial finished; 1 otherwise (the offending rows are
named on stderr); 2 for bad input. experiments/README.md, "Budgets and memory", has the
descriptors and the command.
"""

import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import trial_records  # noqa: E402


def fail_input(message):
    print(f"budgets: {message}", file=sys.stderr)
    raise SystemExit(trial_records.EXIT_BAD_INPUT)


def read_results(path):
    """(experiment name, trial records) of one results directory or trials.jsonl file."""
    directory = path if os.path.isdir(path) else os.path.dirname(path) or "."
    try:
        file = trial_records.results_file(path)
    except trial_records.TrialsError as error:
        fail_input(str(error))
    name = os.path.basename(os.path.normpath(directory))
    descriptor = os.path.join(directory, "descriptor.json")
    if os.path.exists(descriptor):
        try:
            with open(descriptor, encoding="utf-8") as stream:
                name = json.load(stream).get("name", name)
        except (json.JSONDecodeError, AttributeError) as error:
            fail_input(f"{descriptor}: not a JSON object ({error})")
    try:
        records = [record for _, record in
                   trial_records.read_trials(file, required=("label", "time_limit"))]
    except trial_records.TrialsError as error:
        fail_input(str(error))
    return name, records


def number(value):
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def summarise(experiment, label, records):
    """One row: overshoots in ms, memory in MiB and bytes per sample."""
    planning, wall, setup, teardown, peaks, samples, per_sample = [], [], [], [], [], [], []
    unfinished = 0
    for record in records:
        limit = record["time_limit"]
        planned = number(record.get("planning_time"))
        if planned is None:
            unfinished += 1  # crashed or killed: the budget was not kept or cannot be known
        else:
            planning.append(1000.0 * (planned - limit))
        if number(record.get("wall_time")) is not None:
            wall.append(1000.0 * (record["wall_time"] - limit))
        overhead = record.get("overhead") or {}
        if number(overhead.get("setup")) is not None:
            setup.append(1000.0 * overhead["setup"])
        report = number(overhead.get("report_and_exit"))
        if report is not None:
            teardown.append(1000.0 * report)
        kib = number(record.get("peak_memory_kib"))
        if kib is not None:
            peaks.append(kib / 1024.0)
        count = number((record.get("progress") or {}).get("samples"))
        if count is not None:
            samples.append(count)
            if kib is not None and count > 0:
                per_sample.append(kib * 1024.0 / count)

    def largest(values):
        return max(values) if values else None

    def median(values):
        return statistics.median(values) if values else None

    return {
        "experiment": experiment,
        "label": label,
        "trials": len(records),
        "unfinished": unfinished,
        "planning_overshoot_max_ms": largest(planning),
        "planning_overshoot_median_ms": median(planning),
        "wall_overshoot_max_ms": largest(wall),
        "wall_overshoot_median_ms": median(wall),
        "setup_max_ms": largest(setup),
        "report_and_exit_max_ms": largest(teardown),
        "peak_rss_max_mib": largest(peaks),
        "samples_max": largest(samples),
        "bytes_per_sample_median": median(per_sample),
    }


def rows_of(paths):
    rows = []
    for path in paths:
        experiment, records = read_results(path)
        by_label = {}
        for record in records:
            by_label.setdefault(record["label"], []).append(record)
        rows.extend(summarise(experiment, label, group) for label, group in by_label.items())
    return rows


def fmt(value, digits=1):
    if value is None:
        return "-"
    return f"{value:.{digits}f}" if isinstance(value, float) else str(value)


def markdown(rows):
    header = ("| experiment | label | trials | planning overshoot max / median (ms) | wall "
              "overshoot max / median (ms) | setup max (ms) | report and exit max (ms) | peak RSS "
              "max (MiB) | samples max | bytes per sample |")
    lines = [header, "|" + "---|" * 10]
    for r in rows:
        lines.append(
            f"| {r['experiment']} | {r['label']} | {r['trials']} | "
            f"{fmt(r['planning_overshoot_max_ms'])} / {fmt(r['planning_overshoot_median_ms'])} | "
            f"{fmt(r['wall_overshoot_max_ms'])} / {fmt(r['wall_overshoot_median_ms'])} | "
            f"{fmt(r['setup_max_ms'])} | {fmt(r['report_and_exit_max_ms'])} | {fmt(r['peak_rss_max_mib'])} | "
            f"{fmt(r['samples_max'])} | {fmt(r['bytes_per_sample_median'], 0)} |")
    return "\n".join(lines)


def violations(rows, limit_ms):
    found = []
    for r in rows:
        where = f"{r['experiment']} / {r['label']}"
        if r["unfinished"]:
            found.append(f"{where}: {r['unfinished']} of {r['trials']} trials did not finish")
        worst = r["planning_overshoot_max_ms"]
        if worst is not None and worst > limit_ms:
            found.append(f"{where}: planning time overshoots the budget by {worst:.1f} ms "
                         f"(limit {limit_ms:g} ms)")
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="results directories or trials.jsonl files")
    parser.add_argument("--limit-ms", type=float, default=50.0,
                        help="largest planning-time overshoot allowed (ms, default 50)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    args = parser.parse_args(argv)
    if not args.limit_ms >= 0.0:
        fail_input(f"--limit-ms: must be >= 0, got {args.limit_ms}")
    rows = rows_of(args.results)
    print(json.dumps(rows, indent=1) if args.json else markdown(rows))
    problems = violations(rows, args.limit_ms)
    for problem in problems:
        print(f"budgets: {problem}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
