#!/usr/bin/env -S /usr/bin/python3
"""Paper-style figures of btit results: median cost over time and success rate over time.

Usage:
    /usr/bin/python3 analysis/plot_results.py RESULTS_DIR [RESULTS_DIR ...] -o OUT.png [-o OUT.svg]
        [--confidence 0.95] [--resolution S] [--log-time [--per-decade N] [--t-min S]]
        [--title T] [--labels A,B,...] [--csv FILE]

Statistics follow docs/ARCHITECTURE.md (Statistics, PDT's convention) and reuse
analysis/summarize.py:

- top panel, per configuration label: on the grid r, 2r, ..., time limit (r the descriptor's
  `cost_resolution`, or --resolution) or, with --log-time, on a log-spaced grid (N points per
  decade from --t-min to the time limit, so first solutions of 5 and 20 ms fall on different
  steps, which a 0.01 s grid cannot show), each trial's best cost so far (infinite before its
  first improvement; trials whose status is not "solved" are infinite throughout, as in
  summarize.py), and the median over the trials with its order-statistic interval
  (summarize.median_interval). The median is infinite until more than half of the trials have
  a solution. The band is drawn where both bounds are finite; each bound's line where it is
  finite. A marker sits at the median initial-solution time and cost (summarize.summarise),
  with error bars for both intervals when both bounds of an interval are finite;
- bottom panel: the fraction of trials with a solution by t, with its Clopper-Pearson band
  (summarize.clopper_pearson).

Colours: when every plotted label is a different planner, each planner has its own colour in
every figure (PLANNER_COLOURS: BTIT* blue, BIT* red, ABIT* green, ...); an ablation figure,
whose labels share a planner, colours its labels in order.

Several results directories (e.g. shards) are merged; a label with two different time limits
is an error. The output format follows each -o file's extension (.png, .svg, .pdf); --csv
writes the plotted numbers (infinite values as "inf", undefined bounds empty). Exit status 2
on bad input, naming the file and the field; no output file is left behind then.
"""

import argparse
import csv
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import summarize  # noqa: E402
import trial_records  # noqa: E402

PROG = "plot_results.py"
INF = float("inf")
FORMATS = (".png", ".svg", ".pdf")
CSV_FIELDS = ["label", "t", "median", "lower", "upper", "success", "success_lower",
              "success_upper"]


class InputError(Exception):
    """Bad input; the message names the file and the field."""


def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def load(directories):
    """Trials of the results directories, each with the keys '_source' ("file:line") and the
    directories' descriptors: returns (trials, {directory: descriptor or None})."""
    trials, descriptors = [], {}
    for directory in directories:
        if not os.path.isdir(directory):
            raise InputError(f"{directory}: no such results directory")
        try:
            numbered = trial_records.read_trials(directory)
        except trial_records.TrialsError as error:  # its messages name the file and the line
            raise InputError(str(error)) from None
        records = []
        for source, record in numbered:
            record["_source"] = source
            validate(record)
            records.append(record)
        trials.extend(records)
        path = os.path.join(directory, "descriptor.json")
        descriptors[directory] = None
        if os.path.lexists(path):
            try:
                descriptors[directory] = trial_records.read_json(path)
            except trial_records.TrialsError as error:
                raise InputError(str(error)) from None
    if not trials:
        raise InputError("no trials in " + ", ".join(directories))
    return trials, descriptors


def check_unique(trials):
    """A (label, trial) twice: the same directory given twice, or a merged one with its shards."""
    seen = {}
    for t in trials:
        if isinstance(t.get("trial"), int):
            key = (t["label"], t["trial"])
            if key in seen:
                raise InputError(f"label {t['label']!r} trial {t['trial']} recorded twice: "
                                 f"{seen[key]} and {t['_source']}")
            seen[key] = t["_source"]


def validate(record):
    where = record["_source"]
    if not isinstance(record["label"], str):
        raise InputError(f"{where}: field 'label': expected a string, got {record['label']!r}")
    limit = record.get("time_limit")
    if not _number(limit) or limit <= 0:
        raise InputError(f"{where}: field 'time_limit': expected a positive number, got {limit!r}")
    if record.get("status") != "solved":
        return
    improvements = record.get("improvements")
    if not isinstance(improvements, list) or not improvements:
        raise InputError(f"{where}: field 'improvements': a solved trial needs a non-empty list, "
                         f"got {improvements!r}")
    for k, item in enumerate(improvements):
        for key in ("time", "cost"):
            value = item.get(key) if isinstance(item, dict) else None
            if not _number(value):
                raise InputError(f"{where}: field 'improvements[{k}].{key}': expected a number, "
                                 f"got {value!r}")
    first = record.get("first_solution")
    if not isinstance(first, dict) or not _number(first.get("time")):
        raise InputError(f"{where}: field 'first_solution': a solved trial needs "
                         f"{{time, cost}}, got {first!r}")


def time_limits(trials):
    """{label: time limit}; a label with two limits is an error naming both records."""
    limits = {}
    for t in trials:
        seen = limits.setdefault(t["label"], (t["time_limit"], t["_source"]))
        if seen[0] != t["time_limit"]:
            raise InputError(f"label {t['label']!r}: time limit {seen[0]} s in {seen[1]} but "
                             f"{t['time_limit']} s in {t['_source']}")
    return {label: value for label, (value, _) in limits.items()}


def resolution_of(descriptors, override):
    if override is not None:
        return override
    values = {}
    for directory, descriptor in descriptors.items():
        path = os.path.join(directory, "descriptor.json")
        if descriptor is None:
            raise InputError(f"{path}: missing (it gives cost_resolution; or pass --resolution)")
        value = descriptor.get("cost_resolution") if isinstance(descriptor, dict) else None
        if not _number(value) or value <= 0:
            raise InputError(f"{path}: field 'cost_resolution': expected a positive number, "
                             f"got {value!r}")
        values.setdefault(value, path)
    if len(values) > 1:
        (a, pa), (b, pb) = list(values.items())[:2]
        raise InputError(f"cost_resolution {a} in {pa} but {b} in {pb} (pass --resolution)")
    return next(iter(values))


def grid(resolution, limit):
    """resolution, 2 resolution, ..., limit (the limit itself appended when not a multiple).
    As `btit export-ompl`'s progress grid, the times are rounded to a nanosecond."""
    import numpy as np

    count = int(math.floor(limit / resolution + 1e-9))
    points = [round(k * resolution * 1e9) / 1e9 for k in range(1, count + 1)]
    if not points or points[-1] < limit * (1 - 1e-9):
        points.append(limit)
    return np.array(points)


def log_grid(t_min, limit, per_decade):
    """per_decade points per decade from t_min to limit (both included), log-spaced, rounded
    to a nanosecond like grid()."""
    import numpy as np

    if not (0 < t_min < limit):
        raise InputError(f"--t-min: must be in (0, time limit = {limit}), got {t_min}")
    count = max(2, int(math.ceil(per_decade * math.log10(limit / t_min))) + 1)
    points = np.round(np.geomspace(t_min, limit, count) * 1e9) / 1e9
    return np.unique(points)


def cost_matrix(trials, times):
    """Best cost so far of each trial (rows) at each grid time (columns); inf before the first
    improvement and for trials that did not solve."""
    import numpy as np

    costs = np.full((len(trials), len(times)), INF)
    for row, t in enumerate(trials):
        if t.get("status") != "solved":
            continue
        events = sorted((i["time"], i["cost"]) for i in t["improvements"])
        event_times = np.array([e[0] for e in events])
        best = np.minimum.accumulate(np.array([e[1] for e in events]))
        index = np.searchsorted(event_times, times, side="right") - 1  # last event <= t
        costs[row, index >= 0] = best[index[index >= 0]]
    return costs


def curves(trials, times, confidence):
    """Per grid time: (median, lower, upper) of the cost, the success rate and its interval."""
    import numpy as np

    n = len(trials)
    # The order-statistic indices depend only on n and the level: summarize.median_interval on
    # 0..n-1 returns them (None when n is too small for the level).
    i, low, high = summarize.median_interval(list(range(n)), confidence)
    ordered = np.sort(cost_matrix(trials, times), axis=0)
    column = lambda k: list(ordered[k]) if k is not None else [None] * len(times)  # noqa: E731
    solved = np.sum(np.isfinite(ordered), axis=0)
    intervals = {}
    for s in set(solved.tolist()):
        intervals[s] = summarize.clopper_pearson(s, n, confidence)
    return {
        "t": list(times),
        "median": column(i),
        "lower": column(low),
        "upper": column(high),
        "success": [s / n for s in solved.tolist()],
        "success_lower": [intervals[s][0] for s in solved.tolist()],
        "success_upper": [intervals[s][1] for s in solved.tolist()],
    }


def analyse(trials, confidence, resolution, labels=None, log_grid_of=None):
    """[(label, curves, summarize row)] in the order of `labels` (default: first appearance).
    log_grid_of(limit), when given, makes each label's grid instead of grid(resolution, limit)."""
    limits = time_limits(trials)
    check_unique(trials)
    rows = {r["label"]: r for r in summarize.summarise(trials, confidence)}
    if labels is None:
        labels = list(rows)
    result = []
    for label in labels:
        mine = [t for t in trials if t["label"] == label]
        times = log_grid_of(limits[label]) if log_grid_of else grid(resolution, limits[label])
        result.append((label, curves(mine, times, confidence), rows[label]))
    return result


def _finite(value):
    return value is not None and math.isfinite(value)


def _drawable(values):
    return [v if _finite(v) else math.nan for v in values]


def plot(series, colours, outputs, confidence, log_time, title, name=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 7.5),
                                      gridspec_kw={"height_ratios": [2.2, 1]})
    pct = f"{100 * confidence:g}%"
    # A label with fewer trials than the smallest n that gives the median an interval has no band:
    # its legend entry says so, and the axis claims a band only when some label has one.
    smallest = summarize.smallest_n(confidence)
    banded = [row["trials"] >= smallest for _, _, row in series]
    for (label, c, row), band in zip(series, banded):
        colour = colours[label]
        t = np.array(c["t"])
        median, lower, upper = (np.array(_drawable(c[k])) for k in ("median", "lower", "upper"))
        entry = label if band else f"{label}: {summarize.too_small(confidence)}"
        top.plot(t, median, color=colour, lw=1.8, label=entry, drawstyle="steps-post")
        both = np.isfinite(lower) & np.isfinite(upper)
        top.fill_between(t, lower, upper, where=both, color=colour, alpha=0.18, lw=0,
                         step="post")
        top.plot(t, lower, color=colour, lw=0.6, alpha=0.6, drawstyle="steps-post")
        top.plot(t, upper, color=colour, lw=0.6, alpha=0.6, drawstyle="steps-post")
        (mt, tl, tu), (mc, cl, cu) = row["initial_time"], row["initial_cost"]
        if _finite(mt) and _finite(mc):
            xerr = [[mt - tl], [tu - mt]] if _finite(tl) and _finite(tu) else None
            yerr = [[mc - cl], [cu - mc]] if _finite(cl) and _finite(cu) else None
            top.errorbar([mt], [mc], xerr=xerr, yerr=yerr, fmt="o", color=colour, ms=5,
                         capsize=3, lw=1, mec="black", mew=0.6, zorder=5)
        bottom.plot(t, np.array(c["success"]) * 100, color=colour, lw=1.8, label=label,
                    drawstyle="steps-post")
        bottom.fill_between(t, np.array(c["success_lower"]) * 100,
                            np.array(c["success_upper"]) * 100, color=colour, alpha=0.12, lw=0,
                            step="post")
    if log_time:
        bottom.set_xscale("log")
    top.set_ylabel(f"median solution cost ({pct} CI)" if any(banded) else
                   "median solution cost (no interval)")
    top.grid(True, which="both", alpha=0.3)
    top.legend(loc="lower left", fontsize=9)
    bottom.set_ylabel(f"success rate % ({pct} CI)")
    bottom.set_xlabel("computation time (s)")
    bottom.set_ylim(-3, 103)
    bottom.grid(True, which="both", alpha=0.3)
    counts = sorted({row["trials"] for _, _, row in series})
    default = (f"{name + ': ' if name else ''}median cost over time (markers: median initial "
               f"solution), {'/'.join(map(str, counts))} trials per planner")
    top.set_title(title or default, fontsize=10)
    fig.tight_layout()
    for out, temporary in outputs:
        kind = os.path.splitext(out)[1][1:].lower()
        # No creation date in SVG and PDF: the same results give the same bytes.
        metadata = {"Date": None} if kind == "svg" else {"CreationDate": None} if kind == "pdf" else None
        fig.savefig(temporary, dpi=150, format=kind, metadata=metadata)
    plt.close(fig)


PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf"]
# One colour per planner across all of btit's figures.
PLANNER_COLOURS = {"btitstar": "#1f77b4", "bitstar": "#d62728", "abitstar": "#2ca02c",
                   "aitstar": "#ff7f0e", "eitstar": "#9467bd", "rrtstar": "#8c564b",
                   "informedrrtstar": "#e377c2", "rrtconnect": "#7f7f7f"}


def colours_of(series, known=None):
    """{label: colour}: the planner's colour when every label is another planner, else the
    palette in the order of `known` (all labels of the results, by first appearance, so that
    --labels does not recolour them; default: the series' order), as for an ablation, whose
    labels are configurations of one planner."""
    planners = [row.get("planner") for _, _, row in series]
    if len(set(planners)) == len(planners) and all(p in PLANNER_COLOURS for p in planners):
        return {label: PLANNER_COLOURS[row["planner"]] for label, _, row in series}
    order = known if known is not None else [label for label, _, _ in series]
    return {label: PALETTE[order.index(label) % len(PALETTE)] for label, _, _ in series}


def write_csv(series, stream):
    def cell(value):
        if value is None:
            return ""
        return "inf" if math.isinf(value) else repr(float(value))

    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow(CSV_FIELDS)
    for label, c, _ in series:
        for k in range(len(c["t"])):
            writer.writerow([label] + [cell(c[field][k]) for field in CSV_FIELDS[1:]])


def _temporary(path):
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=".plot_results.", suffix=os.path.splitext(path)[1],
                                    dir=directory)
    os.close(handle)
    # mkstemp creates the file 0600; outputs get the usual permissions (0666 less the umask).
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(name, 0o666 & ~umask)
    return name


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="results directories (merged)")
    parser.add_argument("-o", "--out", action="append", required=True,
                        help="output figure (.png, .svg, .pdf); repeat for several formats")
    parser.add_argument("--confidence", type=float, default=0.95, help="interval level (0.95)")
    parser.add_argument("--resolution", type=float,
                        help="grid step in s (default: the descriptors' cost_resolution)")
    parser.add_argument("--log-time", action="store_true",
                        help="logarithmic time axis on a log-spaced grid")
    parser.add_argument("--per-decade", type=int, default=40,
                        help="with --log-time: grid points per decade (40)")
    parser.add_argument("--t-min", type=float, default=1e-3,
                        help="with --log-time: first grid time in s (0.001)")
    parser.add_argument("--title", help="figure title")
    parser.add_argument("--labels", help="comma-separated labels to plot, in this order")
    parser.add_argument("--csv", help="also write the plotted numbers to this CSV file")
    args = parser.parse_args(argv)

    def fail(message):
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2

    outs = [x for o in args.out for x in o.split(",") if x]
    for out in outs:
        if os.path.splitext(out)[1].lower() not in FORMATS:
            return fail(f"output {out}: unsupported extension {os.path.splitext(out)[1]!r} "
                        f"(use {', '.join(FORMATS)})")
    if not 0.0 < args.confidence < 1.0:
        return fail(f"--confidence: must be in (0, 1), got {args.confidence}")
    if args.resolution is not None and not (_number(args.resolution) and args.resolution > 0):
        return fail(f"--resolution: must be a positive number of seconds, got {args.resolution}")
    if not 1 <= args.per_decade <= 10000:
        return fail(f"--per-decade: must be an integer in 1..10000, got {args.per_decade}")
    if not (_number(args.t_min) and args.t_min > 0):
        return fail(f"--t-min: must be a positive number of seconds, got {args.t_min}")
    try:
        trials, descriptors = load(args.results)
        known = list(dict.fromkeys(t["label"] for t in trials))
        labels = known
        if args.labels is not None:
            labels = [x.strip() for x in args.labels.split(",") if x.strip()]
            for label in labels:
                if label not in known:
                    raise InputError(f"--labels: unknown label {label!r} (the results have "
                                     f"{', '.join(known)})")
            if not labels:
                raise InputError("--labels: no label given")
        if args.log_time:
            resolution = None
            series = analyse(trials, args.confidence, resolution, labels,
                             lambda limit: log_grid(args.t_min, limit, args.per_decade))
        else:
            resolution = resolution_of(descriptors, args.resolution)
            series = analyse(trials, args.confidence, resolution, labels)
        # No output may replace an input (--csv R/trials.jsonl would have).
        for out, option in [(out, "-o") for out in outs] + ([(args.csv, "--csv")]
                                                            if args.csv else []):
            trial_records.check_output(out, args.results, option, folders=True)
    except InputError as error:
        return fail(error)
    except trial_records.TrialsError as error:
        return fail(error)

    colours = colours_of(series, known)
    pending = []
    try:
        for out in outs + ([args.csv] if args.csv else []):
            pending.append((out, _temporary(out)))
    except OSError as error:
        for _, temporary in pending:
            os.remove(temporary)
        return fail(f"{out}: cannot write: {error.strerror or error}")
    try:
        names = dict.fromkeys(d.get("name") for d in descriptors.values() if isinstance(d, dict))
        name = ", ".join(str(n) for n in names if n)
        plot(series, colours, pending[: len(outs)], args.confidence, args.log_time, args.title,
             name)
        if args.csv:
            with open(pending[-1][1], "w", encoding="utf-8") as stream:
                write_csv(series, stream)
        for final, temporary in pending:
            os.replace(temporary, final)
    except OSError as error:
        return fail(f"cannot write the outputs: {error.strerror or error}")
    finally:
        for _, temporary in pending:
            if os.path.exists(temporary):
                os.remove(temporary)
    for final, _ in pending:
        print(final)
    return 0


if __name__ == "__main__":
    sys.exit(main())
