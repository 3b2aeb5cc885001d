"""Tests of experiments/bench/planning_effect.py's pairing: only runs of the same decisions (the
same first cost) are paired; the others are counted, not hidden.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import os
import subprocess
import sys
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "experiments", "bench"))
import planning_effect as pe  # noqa: E402


class Pairing(unittest.TestCase):
    def test_pairs_of_equal_first_costs_give_the_per_seed_ratio(self):
        runs = [{"seed": s, "before": (0.010 * s, 20.0 + s), "after": (0.006 * s, 20.0 + s)}
                for s in range(1, 11)]
        runs.append({"seed": 11, "before": (0.01, 30.0), "after": (0.001, 31.0)})  # differ
        runs.append({"seed": 12, "before": None, "after": (0.01, 30.0)})  # unsolved before
        summary = pe.summarize(runs)
        self.assertEqual(summary["pairs"], 10)
        self.assertEqual(summary["decisions_differ"], 1)
        self.assertEqual(summary["unsolved"], 1)
        # Every paired run is 0.6x: the median and both ends of the interval.
        self.assertAlmostEqual(summary["ratio"], 0.6)
        self.assertAlmostEqual(summary["interval"][0], 0.6)
        self.assertAlmostEqual(summary["interval"][1], 0.6)
        self.assertAlmostEqual(summary["before_ms"], 55.0)
        self.assertAlmostEqual(summary["after_ms"], 33.0)

    def test_a_cost_equal_to_rounding_is_the_same_decision(self):
        runs = [{"seed": 1, "before": (0.02, 25.0), "after": (0.01, 25.0 * (1 + 1e-12))},
                {"seed": 2, "before": (0.02, 25.0), "after": (0.01, 25.0 * (1 + 1e-6))}]
        summary = pe.summarize(runs)
        self.assertEqual((summary["pairs"], summary["decisions_differ"]), (1, 1))
        self.assertIsNone(summary["interval"])  # one pair: no interval

    def test_no_pairs(self):
        summary = pe.summarize([{"seed": 1, "before": None, "after": None}])
        self.assertEqual((summary["pairs"], summary["unsolved"]), (0, 1))
        self.assertNotIn("ratio", summary)

    def test_bad_arguments_exit_2(self):
        tool = os.path.join(ROOT, "experiments", "bench", "planning_effect.py")
        for args in (["--before", "/nonexistent", "--after", "/nonexistent"],
                     ["--before", sys.executable, "--after", sys.executable, "--seeds", "1"],
                     ["--before", sys.executable, "--after", sys.executable,
                      "--problem", "lab_dir=x.json"]):
            result = subprocess.run(["/usr/bin/python3", tool] + args, capture_output=True,
                                    text=True)
            self.assertEqual(result.returncode, 2, args)
            self.assertIn("planning_effect.py", result.stderr)


if __name__ == "__main__":
    unittest.main()
