"""Tests of analysis/sizing.py: the model from results, what --plan asks a cluster for, and
that the committed model and the table of experiments/README.md are the committed results'.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SIZING = os.path.join(ROOT, "analysis", "sizing.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import sizing  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def write_experiment(root, name, system, budget, walls_and_peaks):
    directory = os.path.join(root, name)
    records = [{"label": "BTIT*", "planner": "btitstar", "trial": k, "time_limit": budget,
                "wall_time": wall, "peak_memory_kib": peak}
               for k, (wall, peak) in enumerate(walls_and_peaks)]
    results_fixture.write_results(
        directory, records, {"name": name, "time": budget, "problem": {"system": system},
                             "planners": [{"label": "BTIT*", "planner": "btitstar"}]},
        packed=True)


class Model(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp()
        write_experiment(self.root, "a-dir", "double_integrator_2d", 2.0,
                         [(2.05, 100 * 1024), (2.5, 120 * 1024)])
        write_experiment(self.root, "b-dir", "double_integrator_2d", 1.0, [(1.1, 150 * 1024)])
        write_experiment(self.root, "c-lq", "linearized_quadrotor", 10.0, [(10.3, 400 * 1024)])
        self.model = sizing.model_of(sizing.measured(self.root))

    def test_takes_each_systems_largest_peak_and_the_largest_overhead(self):
        self.assertEqual(self.model["systems"]["double_integrator_2d"],
                         {"peak_mib": 150, "budget_s": 1.0, "experiment": "b-dir"})
        self.assertEqual(self.model["systems"]["linearized_quadrotor"]["peak_mib"], 400)
        self.assertEqual(self.model["overhead_s"], 0.5)

    def test_plans_memory_time_and_shards(self):
        # 1.5 x 400 + 64 = 664 -> 704 MiB; 100 trials of 10.5 s in tasks of about 30 minutes.
        self.assertEqual(sizing.plan(self.model, "linearized_quadrotor", 10.0, 100),
                         (1, 704, 27))
        self.assertEqual(sizing.plan(self.model, "linearized_quadrotor", 10.0, 500)[0], 3)
        # A budget 4 times the measured one: the peak scaled by 2 (1.5 x 800 + 64 -> 1280).
        self.assertEqual(sizing.plan(self.model, "linearized_quadrotor", 40.0, 1)[1], 1280)
        # A shorter budget keeps the measured peak; never more shards than trials.
        self.assertEqual(sizing.plan(self.model, "double_integrator_2d", 0.5, 3, shards=8),
                         (3, 320, 6))
        self.assertEqual(sizing.plan(self.model, "my_system", 1.0, 1)[1],
                         sizing.UNKNOWN_SYSTEM_MIB)

    def test_plan_on_the_command_line_and_bad_input(self):
        run = subprocess.run([sys.executable, SIZING, "--plan", "linearized_quadrotor", "10",
                              "500", "--shards", "4"], capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertRegex(run.stdout, r"^shards=4 mem=\d+ minutes=\d+$")
        bad = subprocess.run([sys.executable, SIZING, "--plan", "linearized_quadrotor", "ten",
                              "500"], capture_output=True, text=True)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("--plan", bad.stderr)


class Spent(unittest.TestCase):
    def test_core_hours_and_wall_of_a_study_that_ran(self):
        root = tempfile.mkdtemp()
        write_experiment(root, "a-dir", "double_integrator_2d", 2.0, [(1800.0, 1024)] * 3)
        write_experiment(root, "b-dir", "double_integrator_2d", 2.0, [(900.0, 1024)] * 2)
        for name, start, end in (("a-dir", "2026-12-24T10:00:00Z", "2026-12-24T11:00:00Z"),
                                 ("b-dir", "2026-12-24T10:30:00Z", "2026-12-24T12:30:00Z")):
            with open(os.path.join(root, name, "machine.json"), "w") as f:
                json.dump({"runs": [{"started": start, "finished": end}]}, f)
        os.makedirs(os.path.join(root, "figures"))  # not an experiment
        self.assertEqual(sizing.spent(root),
                         "5 trials, 2.00 core-hours (the sum of their wall times); ran from "
                         "2026-12-24T10:00:00Z to 2026-12-24T12:30:00Z: 2.50 h wall, "
                         "2.50 h of it with a run going")

    def test_wall_with_a_run_going_leaves_out_the_gaps_and_counts_cut_off_runs(self):
        root = tempfile.mkdtemp()
        write_experiment(root, "a-dir", "double_integrator_2d", 2.0, [(3600.0, 1024)])
        write_experiment(root, "b-dir", "double_integrator_2d", 2.0, [(3600.0, 1024)])
        # a: 10:00-11:00 and, overlapping b, 10:30-11:30; a gap to 13:00 (a stop); b: 13:00-14:00
        # and one run cut off by a stop (no end: not in the windows, but counted).
        runs = {"a-dir": [{"started": "2026-12-24T10:00:00Z", "finished": "2026-12-24T11:00:00Z"},
                          {"started": "2026-12-24T13:00:00Z", "finished": "2026-12-24T14:00:00Z"}],
                "b-dir": [{"started": "2026-12-24T10:30:00Z", "finished": "2026-12-24T11:30:00Z"},
                          {"started": "2026-12-24T13:30:00Z", "finished": None}]}
        for name, entries in runs.items():
            with open(os.path.join(root, name, "machine.json"), "w") as f:
                json.dump({"runs": entries}, f)
        self.assertEqual(sizing.spent(root),
                         "2 trials, 2.00 core-hours (the sum of their wall times); ran from "
                         "2026-12-24T10:00:00Z to 2026-12-24T14:00:00Z: 4.00 h wall, "
                         "2.50 h of it with a run going (1 run cut off by a stop has no end "
                         "and is not in that figure)")


    def test_a_run_time_that_is_not_utc_is_refused_naming_the_file(self):
        root = tempfile.mkdtemp()
        write_experiment(root, "a-dir", "double_integrator_2d", 2.0, [(60.0, 1024)])
        path = os.path.join(root, "a-dir", "machine.json")
        with open(path, "w") as f:
            json.dump({"runs": [{"started": "yesterday", "finished": "2026-12-24T11:00:00Z"}]}, f)
        with self.assertRaises(sizing.InputError) as raised:
            sizing.spent(root)
        self.assertIn(path, str(raised.exception))
        self.assertIn("runs[].started/finished", str(raised.exception))
        self.assertIn("'yesterday'", str(raised.exception))

class Committed(unittest.TestCase):
    def test_the_model_and_the_readme_table_are_the_committed_results(self):
        run = subprocess.run([sys.executable, SIZING, "--check"], capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)


if __name__ == "__main__":
    unittest.main()
