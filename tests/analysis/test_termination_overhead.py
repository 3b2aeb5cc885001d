"""Tests of analysis/termination_overhead.py on a small hand-made set of trial records.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "analysis", "termination_overhead.py")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def record(policy, seconds, planning, checks, expansions, planner="btitstar", first=None,
           solved=True):
    progress = {"best cost": 10.0, "vertex expansions": expansions,
                "termination checks": checks}
    if seconds is not None:
        progress["termination seconds"] = seconds
    if first is not None:
        progress["first solution expansions"] = first
    return {"label": policy, "planner": planner, "status": "solved",
            "parameters": {"termination": policy}, "planning_time": planning,
            "first_solution": {"time": 0.1, "cost": 12.0} if solved else None,
            "progress": progress}


def write_results(folder, problem, records):
    results_fixture.write_results(folder, records, {"problem": problem})


class Overhead(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = os.path.join(self.tmp.name, "dir")
        self.lq = os.path.join(self.tmp.name, "lq")
        write_results(self.dir, "../../environments/worlds/lab_dir.problem.json", [
            record("meet-safe", 0.001, 1.0, 200, 100, first=40),
            record("meet-safe", 0.003, 1.0, 300, 100, first=60),
            record("meet-safe", 0.002, 2.0, 250, 100, first=50),
            record("mm", 0.05, 1.0, 100, 50),
            record("mm", None, 1.0, 100, 50),               # no termination seconds: skipped
            record("x", 0.5, 1.0, 1, 1, planner="bitstar"),  # not BTIT*: skipped
        ])
        write_results(self.lq, "lab_lq.problem.json", [record("meet-safe", 0.01, 10.0, 20, 10)])

    def tearDown(self):
        self.tmp.cleanup()

    def rows(self):
        result = subprocess.run([sys.executable, SCRIPT, self.dir, self.lq, "--json"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_share_checks_per_expansion_and_first_solution_expansions(self):
        data = self.rows()
        self.assertEqual(data["skipped"], 2)
        rows = {(r["lab"], r["policy"]): r for r in data["rows"]}
        self.assertEqual(sorted(rows), [("lab_dir", "meet-safe"), ("lab_dir", "mm"),
                                        ("lab_lq", "meet-safe")])
        safe = rows[("lab_dir", "meet-safe")]
        self.assertEqual(safe["trials"], 3)
        # shares 0.001, 0.003, 0.001 -> median 0.001, max 0.003
        self.assertAlmostEqual(safe["share_median"], 0.001)
        self.assertAlmostEqual(safe["share_max"], 0.003)
        self.assertAlmostEqual(safe["checks_per_expansion"], 2.5)
        self.assertEqual(safe["first_solution_expansions"], 50)
        mm = rows[("lab_dir", "mm")]
        self.assertAlmostEqual(mm["share_median"], 0.05)
        self.assertIsNone(mm["first_solution_expansions"])  # the property is not reported
        self.assertAlmostEqual(rows[("lab_lq", "meet-safe")]["share_median"], 0.001)

    def test_a_resolved_descriptor_names_the_lab_after_its_world(self):
        resolved = os.path.join(self.tmp.name, "resolved")
        write_results(resolved, {"world": {"name": "office_di"}, "system": "double_integrator_2d"},
                      [record("meet-safe", 0.001, 1.0, 200, 100, first=40)])
        result = subprocess.run([sys.executable, SCRIPT, resolved, "--json"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual([r["lab"] for r in json.loads(result.stdout)["rows"]], ["office_di"])

    def test_markdown_table(self):
        result = subprocess.run([sys.executable, SCRIPT, self.dir], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("| lab_dir | `meet-safe` | 3 | 0.100%, 0.300% | 2.50 | 50 |", result.stdout)
        self.assertIn("| lab_dir | `mm` | 1 | 5.000%, 5.000% | 2.00 | - |", result.stdout)
        self.assertIn("2 trial(s) skipped", result.stdout)

    def test_a_malformed_record_is_an_error_naming_the_file_and_line(self):
        with open(os.path.join(self.dir, "trials.jsonl"), "a", encoding="utf-8") as f:
            f.write("{not json\n")
        result = subprocess.run([sys.executable, SCRIPT, self.dir], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("trials.jsonl:7", result.stderr)


if __name__ == "__main__":
    unittest.main()
