"""Tests of analysis/concurrency.py: the per-seed effect of two trials at once against one, on
synthetic studies with a known answer, and its quotation by report.py --concurrency.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import os
import re
import shlex
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import concurrency  # noqa: E402
from test_replicate import study  # noqa: E402


class Concurrency(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.one = os.path.join(self.tmp.name, "one")
        self.two = os.path.join(self.tmp.name, "two")

    def tearDown(self):
        self.tmp.cleanup()

    def test_per_seed_ratio_and_same_decisions(self):
        study(self.one, "aaaaaaa", 1, n=40)
        # Two at a time: BTIT* and ABIT* 5% slower on the same seeds (test_replicate's study
        # scales both), the others as fast.
        study(self.two, "aaaaaaa", 1, btit_scale=1.05, n=40)
        text = concurrency.section(self.one, self.two, 0.95, "jobs 1", "Slurm, 2 tasks")
        self.assertTrue(text.startswith("## Two trials at once against one\n"))
        self.assertIn("(jobs 1, \"old\" below)", text)
        rows = [l for l in text.splitlines() if l.startswith("| `paper-dir` |")]
        self.assertEqual(len(rows), 5)
        btit = [l for l in rows if "| BTIT* |" in l][0]
        self.assertIn("| 1.05x [1.05x, 1.05x] (40) |", btit)
        abit = [l for l in rows if "| ABIT* |" in l][0]
        self.assertIn("| 1.05x [1.05x, 1.05x] (40) |", abit)
        bit = [l for l in rows if "| BIT* |" in l][0]
        self.assertIn("| 1.00x [1.00x, 1.00x] (40) |", bit)
        # Every solved pair has the same first cost in these studies.
        self.assertIn("paper-dir BTIT*: 40 of 40", text)

    def test_experiments_of_other_builds_are_left_out(self):
        study(self.one, "aaaaaaa", 1, n=10)
        study(self.two, "bbbbbbb", 1, n=10)
        with self.assertRaises(concurrency.report.InputError) as caught:
            concurrency.section(self.one, self.two, 0.95)
        self.assertIn("paper-dir differ", str(caught.exception))

    def test_report_quotes_the_section_and_refuses_another(self):
        study(self.one, "aaaaaaa", 1, n=4)
        study(self.two, "aaaaaaa", 1, n=4)
        section = os.path.join(self.tmp.name, "concurrency.md")
        tool = os.path.join(ROOT, "analysis", "concurrency.py")
        result = subprocess.run(["/usr/bin/python3", tool, self.one, "--against", self.two,
                                 "-o", section], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        out = os.path.join(self.tmp.name, "README.md")
        command = ["/usr/bin/python3", os.path.join(ROOT, "analysis", "report.py"), self.two,
                   "-o", out, "--concurrency", section]
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out) as stream:
            self.assertIn("## Two trials at once against one", stream.read())
        with open(section, "w") as stream:
            stream.write("## Something else\n")
        result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
        self.assertEqual(result.returncode, 2)
        self.assertIn("analysis/concurrency.py", result.stderr)

    def test_committed_section_is_what_the_committed_results_give(self):
        committed = os.path.join(ROOT, "paper", "concurrency.md")
        if not os.path.exists(committed):
            self.skipTest("no paper/concurrency.md committed")
        with open(committed) as stream:
            text = stream.read()
        match = re.search(r"Made by `/usr/bin/python3 analysis/concurrency.py (.*)`\.", text)
        self.assertIsNotNone(match, "paper/concurrency.md names no command")
        args = shlex.split(match.group(1))
        out = os.path.join(self.tmp.name, "section.md")
        result = subprocess.run(["/usr/bin/python3", "analysis/concurrency.py"] + args
                                + ["-o", out], capture_output=True, text=True, cwd=ROOT)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out) as stream:
            regenerated = stream.read()
        # The command recorded is the one given, without the output file.
        self.assertEqual(regenerated, text)
        self.assertIn("| `paper-dir` | BTIT* |", text)

    def test_no_common_experiment_is_bad_input(self):
        study(self.one, "aaaaaaa", 1, n=4)
        os.makedirs(self.two)
        tool = os.path.join(ROOT, "analysis", "concurrency.py")
        result = subprocess.run(["/usr/bin/python3", tool, self.one, "--against", self.two],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("concurrency.py", result.stderr)


if __name__ == "__main__":
    unittest.main()
