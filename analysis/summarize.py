#!/usr/bin/env -S /usr/bin/python3
"""Summarise btit trial results: success, initial-solution time and cost, final cost.

Reads one or more results directories (or trials.jsonl files) written by `btit run` and prints,
per configuration label, a Markdown table (or JSON with --json):

- success: solved trials / trials, with a Clopper-Pearson interval (scipy.stats.beta);
- initial-solution time and cost, and final cost: medians with the confidence interval of
  PDT's convention (docs/ARCHITECTURE.md, Statistics): the median of n sorted values is at
  0-based index ceil(0.5 (n - 1)); its interval [x_l, x_u] is the narrowest symmetric widening [i - o, i + o]
  whose binomial coverage F(u) - F(l), F the Binomial(n, 1/2) CDF, reaches the confidence; below the
  smallest n that gives one (7 at 95%) the table says so ("n too small for a 95% interval;
  n >= 7 gives one") instead of printing bounds.
  Unsolved trials count as infinite time and cost, so a median is infinite when half of the
  trials or more did not solve, exactly as in the cost-over-time plots.

Example:
    /usr/bin/python3 analysis/summarize.py results/dir --confidence 0.95
"""

import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import trial_records  # noqa: E402

INF = float("inf")


def binomial_cdf(k, n, p=0.5):
    """P(B <= k) for B ~ Binomial(n, p) (scipy.stats.binom)."""
    from scipy.stats import binom  # Debian's python3-scipy

    return float(binom.cdf(k, n, p))


def median_interval(values, confidence):
    """(median, lower, upper) of values (inf allowed); bounds None when n is too small."""
    from scipy.stats import binom

    n = len(values)
    if n == 0:
        return None, None, None
    ordered = sorted(values)
    i = math.ceil(0.5 * (n - 1))
    cdf = binom.cdf(range(n), n, 0.5)
    for o in range(n):
        low, high = i - o, i + o
        if low < 0 or high > n - 1:
            break
        if cdf[high] - cdf[low] >= confidence:
            return ordered[i], ordered[low], ordered[high]
    return ordered[i], None, None


def smallest_n(confidence):
    """The smallest number of values whose median has an interval at this level (7 at 95%):
    below it median_interval's bounds are None."""
    n = 1
    while median_interval(list(range(n)), confidence)[1] is None:
        n += 1
    return n


def too_small(confidence):
    """What a table or a figure says instead of an interval n is too small to give."""
    return (f"n too small for a {100 * confidence:g}% interval; "
            f"n >= {smallest_n(confidence)} gives one")


def beta_quantile(q, a, b):
    """Quantile of Beta(a, b) (scipy.stats.beta.ppf)."""
    from scipy.stats import beta

    return float(beta.ppf(q, a, b))


def clopper_pearson(successes, n, confidence):
    """Exact binomial interval of a success rate: the Beta quantiles of Clopper and Pearson
    (1934), which scipy.stats.binomtest(...).proportion_ci(method="exact") also gives."""
    alpha = 1.0 - confidence
    lower = 0.0 if successes == 0 else beta_quantile(alpha / 2, successes, n - successes + 1)
    upper = 1.0 if successes == n else beta_quantile(1 - alpha / 2, successes + 1, n - successes)
    return lower, upper


def read_trials(paths):
    """Trial records from results directories or trials.jsonl files, in file order (read by
    trial_records; bad input raises trial_records.TrialsError naming the file and line)."""
    return trial_records.records(paths)


def summarise(trials, confidence):
    """Per label, in order of first appearance: the statistics described above."""
    labels = []
    for t in trials:
        if t["label"] not in labels:
            labels.append(t["label"])
    rows = []
    for label in labels:
        mine = [t for t in trials if t["label"] == label]
        first_times, first_costs, final_costs = [], [], []
        solved = 0
        for t in mine:
            first = t.get("first_solution") or {}
            ok = t.get("status") == "solved" and first.get("time") is not None
            solved += ok
            first_times.append(first["time"] if ok else INF)
            first_costs.append(first["cost"] if ok and first.get("cost") is not None else INF)
            final = t.get("final_cost")
            final_costs.append(final if ok and final is not None else INF)
        low, high = clopper_pearson(solved, len(mine), confidence)
        rows.append(
            {
                "label": label,
                "planner": mine[0].get("planner"),
                "trials": len(mine),
                "solved": solved,
                "success": solved / len(mine),
                "success_interval": [low, high],
                "initial_time": median_interval(first_times, confidence),
                "initial_cost": median_interval(first_costs, confidence),
                "final_cost": median_interval(final_costs, confidence),
            }
        )
    return rows


def fmt(value, scale=1.0, digits=2):
    if value is None:
        return "?"
    if math.isinf(value):
        return "inf"
    return f"{value * scale:.{digits}f}"


def fmt_median(triple, confidence, scale=1.0, digits=2):
    """"median [lower, upper]", or the median and why it has no interval."""
    median, low, high = triple
    if median is not None and low is None and high is None:
        return f"{fmt(median, scale, digits)} ({too_small(confidence)})"
    return f"{fmt(median, scale, digits)} [{fmt(low, scale, digits)}, {fmt(high, scale, digits)}]"


def markdown(rows, confidence):
    pct = f"{100 * confidence:g}%"
    lines = [
        f"| label | trials | success ({pct} CI) | initial time ms, median ({pct} CI) "
        f"| initial cost, median | final cost, median |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        low, high = r["success_interval"]
        lines.append(
            f"| {r['label']} | {r['trials']} | {100 * r['success']:.0f}% "
            f"[{100 * low:.0f}, {100 * high:.0f}] | {fmt_median(r['initial_time'], confidence, 1e3, 1)} "
            f"| {fmt_median(r['initial_cost'], confidence)} "
            f"| {fmt_median(r['final_cost'], confidence)} |"
        )
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="results directories or trials.jsonl files")
    parser.add_argument("--confidence", type=float, default=0.95, help="interval level (0.95)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    args = parser.parse_args(argv)
    if not 0.0 < args.confidence < 1.0:
        parser.error(f"--confidence: must be in (0, 1), got {args.confidence}")
    try:
        rows = summarise(read_trials(args.results), args.confidence)
    except trial_records.TrialsError as error:
        print(f"summarize: {error}", file=sys.stderr)
        return trial_records.EXIT_BAD_INPUT
    if not rows:
        print("summarize: no trials in " + ", ".join(args.results), file=sys.stderr)
        return trial_records.EXIT_BAD_INPUT
    if args.json:
        json.dump(rows, sys.stdout, indent=1, default=lambda v: None)
        print()
    else:
        print(markdown(rows, args.confidence))
    return 0


if __name__ == "__main__":
    sys.exit(main())
