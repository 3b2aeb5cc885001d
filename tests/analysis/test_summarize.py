"""Tests of analysis/summarize.py: PDT's median interval, Clopper-Pearson, unsolved trials.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SUMMARIZE = os.path.join(ROOT, "analysis", "summarize.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import summarize as sm  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def trial(label, time=None, cost=None, final=None):
    record = {"label": label, "planner": "x", "status": "solved" if time is not None else "unsolved"}
    record["first_solution"] = {"time": time, "cost": cost} if time is not None else None
    record["final_cost"] = final
    return record


class MedianInterval(unittest.TestCase):
    def test_design_md_indices_for_100_values(self):
        # docs/ARCHITECTURE.md (Statistics): n = 100, 95% -> indices 40..60, 99% -> 37..63.
        self.assertEqual(sm.median_interval(list(range(100)), 0.95), (50, 40, 60))
        self.assertEqual(sm.median_interval(list(range(100)), 0.99), (50, 37, 63))

    def test_median_index_of_an_even_count_is_the_upper_middle(self):
        self.assertEqual(sm.median_interval([4.0, 1.0, 3.0, 2.0], 0.5)[0], 3.0)

    def test_too_few_values_leave_the_interval_open(self):
        median, low, high = sm.median_interval([1.0, 2.0, 3.0], 0.95)
        self.assertEqual(median, 2.0)
        self.assertIsNone(low)
        self.assertIsNone(high)

    def test_clopper_pearson_matches_known_values(self):
        # 89 of 100 (the paper's EIT* success on DI): exact interval 0.8117..0.9438.
        low, high = sm.clopper_pearson(89, 100, 0.95)
        self.assertAlmostEqual(low, 0.8117, places=3)
        self.assertAlmostEqual(high, 0.9438, places=3)
        self.assertEqual(sm.clopper_pearson(0, 10, 0.95)[0], 0.0)
        self.assertEqual(sm.clopper_pearson(10, 10, 0.95)[1], 1.0)


class ScipyStatistics(unittest.TestCase):
    """The intervals come from scipy; these pin them to independent computations."""

    def test_binomial_cdf_equals_the_exact_sum(self):
        for n in (1, 7, 30, 100):
            for k in range(-1, n + 2):
                exact = sum(math.comb(n, j) for j in range(0, min(k, n) + 1)) / 2**n
                self.assertAlmostEqual(sm.binomial_cdf(k, n), exact, places=12, msg=(n, k))

    def test_clopper_pearson_equals_scipys_exact_binomial_interval(self):
        from scipy.stats import binomtest

        checked = 0
        for n in (5, 20, 100):
            for k in range(0, n + 1, max(1, n // 10)):
                ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
                low, high = sm.clopper_pearson(k, n, 0.95)
                self.assertAlmostEqual(low, ci.low, places=9, msg=(k, n))
                self.assertAlmostEqual(high, ci.high, places=9, msg=(k, n))
                checked += 1
        self.assertGreater(checked, 20)


class CompressedResults(unittest.TestCase):
    def test_a_directory_with_trials_jsonl_gz_reads_like_the_plain_file(self):
        import gzip

        records = [trial("A", 0.1, 10, 5), trial("A"), trial("B", 0.2, 9, 8)]
        with tempfile.TemporaryDirectory() as plain, tempfile.TemporaryDirectory() as packed:
            results_fixture.write_results(plain, records)
            results_fixture.write_results(packed, records, packed=True)
            self.assertTrue(os.path.exists(os.path.join(packed, "trials.jsonl.gz")))
            self.assertEqual(sm.read_trials([packed]), sm.read_trials([plain]))
            self.assertEqual(len(sm.read_trials([packed])), 3)


class Summary(unittest.TestCase):
    def test_unsolved_trials_are_infinite_and_can_make_the_median_infinite(self):
        trials = [trial("A", 0.1 * i, 10 + i, 5 + i) for i in range(1, 5)] + [trial("A")]
        trials += [trial("B", 0.5, 7, 6)] + [trial("B") for _ in range(2)]
        rows = sm.summarise(trials, 0.95)
        self.assertEqual([r["label"] for r in rows], ["A", "B"])
        a, b = rows
        self.assertEqual((a["trials"], a["solved"]), (5, 4))
        self.assertAlmostEqual(a["initial_time"][0], 0.3)
        self.assertEqual(a["final_cost"][0], 8)
        self.assertEqual((b["trials"], b["solved"]), (3, 1))
        self.assertTrue(math.isinf(b["initial_time"][0]))

    def test_the_smallest_n_with_an_interval_and_what_the_table_says_below_it(self):
        self.assertEqual(sm.smallest_n(0.95), 7)
        self.assertEqual(sm.smallest_n(0.99), 9)
        for n in range(7, 200):  # every larger n has one too
            self.assertIsNotNone(sm.median_interval(list(range(n)), 0.95)[1], n)
        rows = sm.summarise([trial("A", 0.01 * i, 30, 20) for i in range(1, 4)], 0.95)
        table = sm.markdown(rows, 0.95)
        self.assertNotIn("?", table)
        self.assertIn("20.0 (n too small for a 95% interval; n >= 7 gives one)", table)
        rows = sm.summarise([trial("A", 0.01 * i, 30, 20) for i in range(1, 8)], 0.95)
        self.assertNotIn("too small", sm.markdown(rows, 0.95))

    def test_command_line_prints_a_table_and_rejects_a_missing_file(self):
        with tempfile.TemporaryDirectory() as folder:
            results_fixture.write_results(
                folder, [trial("BTIT*", 0.01 * i, 30 + i, 20 + i) for i in range(1, 11)])
            done = subprocess.run([sys.executable, SUMMARIZE, folder], capture_output=True,
                                  text=True, check=False)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn("| BTIT* | 10 | 100%", done.stdout)
            missing = subprocess.run([sys.executable, SUMMARIZE, os.path.join(folder, "nope")],
                                     capture_output=True, text=True, check=False)
            self.assertNotEqual(missing.returncode, 0)
            self.assertIn("nope", missing.stderr)

    def test_a_record_without_label_names_the_file_line_and_field(self):
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "trials.jsonl")
            results_fixture.write_results(folder, [trial("A", 1, 1, 1)],
                                          raw_lines=['{"status": "solved"}\n'])
            with self.assertRaises(sm.trial_records.TrialsError) as raised:
                sm.read_trials([folder])
            self.assertIn(path + ":2", str(raised.exception))
            self.assertIn("label", str(raised.exception))

    def test_a_line_that_is_not_an_object_names_the_file_and_line(self):
        for line in ("5", '"label"', "[1, 2]"):
            with tempfile.TemporaryDirectory() as folder:
                path = os.path.join(folder, "trials.jsonl")
                results_fixture.write_results(folder, [trial("A", 1, 1, 1)],
                                              raw_lines=[line + "\n"])
                with self.assertRaises(sm.trial_records.TrialsError) as raised:
                    sm.read_trials([folder])
                self.assertIn(path + ":2: a trial record must be a JSON object",
                              str(raised.exception))


if __name__ == "__main__":
    unittest.main()
