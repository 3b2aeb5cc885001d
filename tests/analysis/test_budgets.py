"""Tests of analysis/budgets.py: overshoots, memory per sample, the exit status.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUDGETS = os.path.join(ROOT, "analysis", "budgets.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import budgets  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def trial(label, planning, wall=None, kib=None, samples=None, setup=0.05, report=0.008):
    record = {"label": label, "planner": "x", "time_limit": 1.0, "status": "solved",
              "planning_time": planning, "wall_time": wall if wall is not None else planning + 0.06,
              "overhead": {"setup": setup, "report_and_exit": report}}
    if kib is not None:
        record["peak_memory_kib"] = kib
    if samples is not None:
        record["progress"] = {"samples": samples}
    return record


def write_results(directory, name, records):
    results_fixture.write_results(directory, records, {"name": name})


class Rows(unittest.TestCase):
    def test_overshoots_memory_and_bytes_per_sample(self):
        rows = [budgets.summarise("lab", "A", [
            trial("A", 1.004, wall=1.070, kib=2048, samples=1024),
            trial("A", 1.010, wall=1.050, kib=4096, samples=1024),
            trial("A", 0.999, wall=1.100, kib=1024, samples=512, report=0.02)])][0]
        self.assertAlmostEqual(rows["planning_overshoot_max_ms"], 10.0, places=6)
        self.assertAlmostEqual(rows["planning_overshoot_median_ms"], 4.0, places=6)
        self.assertAlmostEqual(rows["wall_overshoot_max_ms"], 100.0, places=6)
        self.assertAlmostEqual(rows["wall_overshoot_median_ms"], 70.0, places=6)
        self.assertAlmostEqual(rows["report_and_exit_max_ms"], 20.0, places=6)
        self.assertAlmostEqual(rows["setup_max_ms"], 50.0, places=6)
        self.assertEqual(rows["peak_rss_max_mib"], 4.0)
        self.assertEqual(rows["samples_max"], 1024)
        # 2048, 4096 and 2048 bytes per sample: the median is 2048.
        self.assertEqual(rows["bytes_per_sample_median"], 2048.0)

    def test_a_planner_without_samples_has_no_bytes_per_sample(self):
        row = budgets.summarise("lab", "B", [trial("B", 1.0, kib=100)])
        self.assertIsNone(row["samples_max"])
        self.assertIsNone(row["bytes_per_sample_median"])


class Command(unittest.TestCase):
    def run_tool(self, *args):
        return subprocess.run([sys.executable, BUDGETS, *args], capture_output=True, text=True)

    def test_within_the_limit_exits_zero_and_names_each_lab_and_label(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_results(os.path.join(tmp, "dir"), "budgets-dir",
                          [trial("BTIT*", 1.003), trial("BIT*", 1.049)])
            write_results(os.path.join(tmp, "lq"), "budgets-lq", [trial("BTIT*", 1.02)])
            run = self.run_tool(os.path.join(tmp, "dir"), os.path.join(tmp, "lq"))
            self.assertEqual(run.returncode, 0, run.stderr)
            lines = [line for line in run.stdout.splitlines() if line.startswith("| budgets")]
            self.assertEqual(len(lines), 3, run.stdout)
            self.assertIn("| budgets-dir | BIT* | 1 | 49.0 / 49.0 |", run.stdout)
            self.assertIn("| budgets-lq | BTIT* | 1 | 20.0 / 20.0 |", run.stdout)

    def test_an_overshoot_beyond_the_limit_exits_one_and_names_the_planner(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_results(tmp, "budgets-dir",
                          [trial("BTIT*", 1.0), trial("BTIT*", 1.058), trial("EIT*", 1.001)])
            run = self.run_tool(tmp)
            self.assertEqual(run.returncode, 1)
            self.assertIn("budgets-dir / BTIT*", run.stderr)
            self.assertIn("58.0 ms", run.stderr)
            self.assertNotIn("EIT*", run.stderr)
            self.assertEqual(self.run_tool(tmp, "--limit-ms", "60").returncode, 0)

    def test_an_unfinished_trial_fails_the_check(self):
        with tempfile.TemporaryDirectory() as tmp:
            crashed = trial("AIT*", 1.0)
            crashed["planning_time"] = None
            crashed["status"] = "crashed"
            write_results(tmp, "budgets-lq", [trial("AIT*", 1.0), crashed])
            run = self.run_tool(tmp, "--json")
            self.assertEqual(run.returncode, 1)
            self.assertIn("1 of 2 trials did not finish", run.stderr)
            self.assertEqual(json.loads(run.stdout)[0]["unfinished"], 1)

    def test_bad_input_exits_two_naming_the_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            run = self.run_tool(os.path.join(tmp, "missing"))
            self.assertEqual(run.returncode, 2)
            self.assertIn("missing", run.stderr)
            results_fixture.write_results(tmp, [trial("A", 1.0)], raw_lines=['{"label": "A"}\n'])
            run = self.run_tool(tmp)
            self.assertEqual(run.returncode, 2)
            self.assertIn("trials.jsonl:2: planner: required field is missing", run.stderr)


if __name__ == "__main__":
    unittest.main()
