"""The committed report paper/README.md is exactly what analysis/report.py makes of the
committed results under paper/results/ (so every number in it can be recomputed).

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import os
import re
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
README = os.path.join(ROOT, "paper", "README.md")


def generating_command(text):
    """The report.py arguments recorded in the report's header comment."""
    match = re.search(r"/usr/bin/python3 analysis/report\.py (.*) -->", text)
    return match.group(1).split() if match else None


class CommittedReport(unittest.TestCase):
    def test_regenerates_from_the_committed_results(self):
        with open(README, encoding="utf-8") as stream:
            committed = stream.read()
        args = generating_command(committed)
        self.assertIsNotNone(args, "paper/README.md has no generating command: written by hand?")
        self.assertEqual(args[0], "paper/results")
        with tempfile.TemporaryDirectory() as scratch:
            out = os.path.join(scratch, "paper", "README.md")
            os.makedirs(os.path.dirname(out))
            # The report and its figures go to a scratch copy of paper/; the header, which
            # records the command as given, then names the scratch paths instead of the
            # committed ones, and only those.
            scratch_paths = {"-o": out, "--figures": os.path.join(scratch, "paper", "figures")}
            rewritten, back = [], []
            k = 0
            while k < len(args):
                if args[k] in scratch_paths:
                    rewritten += [args[k], scratch_paths[args[k]]]
                    back.append((f"{args[k]} {scratch_paths[args[k]]}", f"{args[k]} {args[k + 1]}"))
                    k += 2
                    continue
                rewritten.append(args[k])
                k += 1
            run = subprocess.run([sys.executable, "analysis/report.py"] + rewritten, cwd=ROOT,
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            with open(out, encoding="utf-8") as stream:
                regenerated = stream.read()
            for scratch_text, committed_text in back:
                self.assertEqual(regenerated.count(scratch_text), 1, scratch_text)
                regenerated = regenerated.replace(scratch_text, committed_text)
        self.assertEqual(regenerated, committed,
                         "paper/README.md differs from what report.py makes of paper/results: "
                         "run ./scripts/reproduce.sh --report-only --commit-results")

    def test_every_committed_experiment_is_in_the_report(self):
        with open(README, encoding="utf-8") as stream:
            committed = stream.read()
        results = os.path.join(ROOT, "paper", "results")
        experiments = [e for e in os.listdir(results)
                       if os.path.isdir(os.path.join(results, e))]
        self.assertGreater(len(experiments), 0)
        for experiment in experiments:
            self.assertIn(f"`paper/results/{experiment}`", committed, experiment)


if __name__ == "__main__":
    unittest.main()
