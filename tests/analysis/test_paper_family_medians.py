"""Every cell of paper/README.md's world-family median tables ("Median first-solution time per
configuration and value"), recomputed here from the raw trial records under paper/results/ with
code of its own (not families.py's): per configuration and family parameter, the median over
all trials of all worlds at that value (index ceil((n - 1) / 2) of the sorted times, unsolved =
infinite) and the share solved.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import gzip
import json
import math
import os
import re
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RESULTS = os.path.join(ROOT, "paper", "results")
README = os.path.join(ROOT, "paper", "README.md")
TABLE_INTRO = "Median first-solution time per configuration and value, ms"


def family_directories():
    found = {}
    for entry in sorted(os.listdir(RESULTS)):
        path = os.path.join(RESULTS, entry, "descriptor.json")
        if os.path.exists(path):
            with open(path) as stream:
                descriptor = json.load(stream)
            if isinstance(descriptor.get("problem"), dict) and "family" in descriptor["problem"]:
                found[descriptor["name"]] = os.path.join(RESULTS, entry)
    return found


def records(directory):
    with gzip.open(os.path.join(directory, "trials.jsonl.gz"), "rt") as stream:
        return [json.loads(line) for line in stream if line.strip()]


def expected(trials, label, parameter):
    times = []
    for t in trials:
        if t["label"] != label or t["world"]["parameter"] != parameter:
            continue
        first = t.get("first_solution")
        solved = t["status"] == "solved" and first is not None and first.get("time") is not None
        times.append(first["time"] if solved else math.inf)
    if not times:
        return "-"
    times.sort()
    median = times[math.ceil((len(times) - 1) / 2)]
    share = sum(1 for v in times if v != math.inf) / len(times)
    shown = "inf" if median == math.inf else f"{1e3 * median:.1f}"
    return f"{shown} ({100 * share:.0f}% of {len(times)})"


def report_table(text, name):
    """(parameter header cells, {label: cells}) of the median table in name's section."""
    start = text.index(f"### `{name}`")
    end = text.find("\n### ", start + 1)
    section = text[start:end if end > 0 else len(text)]
    lines = section[section.index(TABLE_INTRO):].splitlines()[1:]
    first = next(k for k, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[first:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    header, body = rows[0], rows[2:]
    return header[1:], {r[0]: r[1:] for r in body if not r[0].startswith("draws discarded")}


class FamilyMedians(unittest.TestCase):
    def test_every_family_median_matches_the_raw_records(self):
        families = family_directories()
        if not families:
            self.skipTest("no world-family results under paper/results yet")
        with open(README, encoding="utf-8") as stream:
            text = stream.read()
        checked = 0
        for name, directory in families.items():
            trials = records(directory)
            parameters = sorted({t["world"]["parameter"] for t in trials})
            labels = list(dict.fromkeys(t["label"] for t in trials))
            header, table = report_table(text, name)
            self.assertEqual(len(header), len(parameters), name)
            for p, cell in zip(parameters, header):
                self.assertTrue(re.match(f"{p:g}( |$)", cell), f"{name}: {cell} for {p}")
            self.assertEqual(list(table), labels, name)
            for label in labels:
                for k, p in enumerate(parameters):
                    self.assertEqual(table[label][k], expected(trials, label, p),
                                     f"{name}, {label}, parameter {p:g}")
                    checked += 1
            # Not vacuous: every configuration at every value of the sweep.
            self.assertGreaterEqual(checked, len(labels) * len(parameters))
        self.assertGreater(checked, 0)


if __name__ == "__main__":
    unittest.main()
