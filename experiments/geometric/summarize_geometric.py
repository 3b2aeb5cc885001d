#!/usr/bin/python3
"""Median first-solution time, final cost and success per planner from an OMPL benchmark
database (ompl_benchmark_statistics LOG -d DB), as a Markdown table.

    summarize_geometric.py DB [DB ...]

First-solution time: the first progress sample with a finite best cost (sampled every 2 ms by
btit_geometric_bench), or the run's time when it returned solved before the first sample; an
unsolved run counts as infinite time. Final cost: the run's best cost,
over the solved runs only. Success: exact solutions / runs.
"""
import math
import sqlite3
import statistics
import sys


def summarize(path):
    db = sqlite3.connect(path)
    experiment = db.execute("SELECT name, timelimit, runcount FROM experiments").fetchone()
    rows = []
    for planner_id, name in db.execute("SELECT id, name FROM plannerConfigs ORDER BY id"):
        runs = db.execute(
            "SELECT id, solved, approximate_solution, best_cost, time FROM runs"
            " WHERE plannerid = ?", (planner_id,)).fetchall()
        firsts, finals, solved = [], [], 0
        for run_id, ok, approximate, best, total in runs:
            exact = bool(ok) and not approximate and best is not None and math.isfinite(best)
            first = db.execute(
                "SELECT MIN(time) FROM progress WHERE runid = ? AND best_cost < 1e300",
                (run_id,)).fetchone()[0]
            if exact:
                solved += 1
                finals.append(best)
            if exact and first is None:
                first = total  # solved and returned before the first progress sample
            firsts.append(first if exact else math.inf)
        median_first = statistics.median(firsts) if firsts else math.inf
        rows.append((name.replace("geometric_", ""), len(runs), solved, median_first,
                     statistics.median(finals) if finals else math.nan))
    lines = [f"{experiment[0]}, {experiment[1]:g} s, {experiment[2]} runs per planner", "",
             "| planner | success | median first-solution time (s) | median final cost |",
             "|---|---|---|---|"]
    for name, count, solved, first, final in rows:
        first_text = "-" if math.isinf(first) else f"{first:.3f}"
        final_text = "-" if math.isnan(final) else f"{final:.4f}"
        lines.append(f"| {name} | {solved}/{count} | {first_text} | {final_text} |")
    return "\n".join(lines)


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    print("\n\n".join(summarize(path) for path in argv[1:]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
