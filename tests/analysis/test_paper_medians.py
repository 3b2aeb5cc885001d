"""Every median in paper/README.md's configuration tables, recomputed here from the raw trial
records under paper/results/ with code of its own (not summarize.py's), matches the report.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import gzip
import json
import math
import os
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RESULTS = os.path.join(ROOT, "paper", "results")
README = os.path.join(ROOT, "paper", "README.md")


def raw_records(name_to_dir, name):
    with gzip.open(os.path.join(name_to_dir[name], "trials.jsonl.gz"), "rt") as stream:
        return [json.loads(line) for line in stream if line.strip()]


def middle(values):
    """The upper of the two middle values for an even count, the middle one otherwise."""
    return sorted(values)[len(values) // 2]


def shown(value, digits):
    return "inf" if math.isinf(value) else f"{value:.{digits}f}"


def expected_cells(records, label):
    mine = [r for r in records if r["label"] == label]
    times, costs, finals = [], [], []
    for r in mine:
        first = r.get("first_solution")
        solved = r.get("status") == "solved" and first is not None and first.get("time") is not None
        times.append(first["time"] * 1000 if solved else math.inf)
        costs.append(first["cost"] if solved and first.get("cost") is not None else math.inf)
        finals.append(r["final_cost"] if solved and r.get("final_cost") is not None else math.inf)
    return (len(mine), shown(middle(times), 1), shown(middle(costs), 2),
            shown(middle(finals), 2))


def configuration_rows(text):
    """[(experiment, cells)] of every configuration table row of the report."""
    rows, experiment, inside = [], None, False
    for line in text.splitlines():
        if line.startswith("## Claims: `") or line.startswith("### `"):
            experiment = line.split("`")[1]
            inside = False
        elif line.startswith("## "):
            experiment = None
        if line.startswith("| configuration | trials | success"):
            inside = experiment is not None
            continue
        if inside and line.startswith("|---"):
            continue
        if inside and line.startswith("| "):
            rows.append((experiment, [c.strip() for c in line.strip().strip("|").split("|")]))
        else:
            inside = False
    return rows


class CommittedMedians(unittest.TestCase):
    def test_medians_recomputed_from_the_raw_records_match_the_report(self):
        name_to_dir = {}
        for entry in os.listdir(RESULTS):
            path = os.path.join(RESULTS, entry, "descriptor.json")
            if os.path.exists(path):
                with open(path) as stream:
                    descriptor = json.load(stream)
                # A world-family sweep has median tables per value instead
                # (test_paper_family_medians.py checks them).
                if isinstance(descriptor.get("problem"), dict) and "family" in descriptor["problem"]:
                    continue
                name_to_dir[descriptor["name"]] = os.path.join(RESULTS, entry)
        with open(README, encoding="utf-8") as stream:
            rows = configuration_rows(stream.read())
        cache = {}
        checked = set()
        for experiment, cells in rows:
            if experiment not in cache:
                cache[experiment] = raw_records(name_to_dir, experiment)
            label = cells[0]
            n, time, cost, final = expected_cells(cache[experiment], label)
            reported = (int(cells[1]), cells[3].split()[0], cells[4].split()[0],
                        cells[5].split()[0])
            self.assertEqual(reported, (n, time, cost, final), f"{experiment}: {label}")
            checked.add(experiment)
        # Every committed experiment has its table, and all of them were read.
        self.assertEqual(checked, set(name_to_dir))
        self.assertGreater(len(rows), 100)


if __name__ == "__main__":
    unittest.main()
