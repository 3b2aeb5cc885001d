"""Tests of analysis/replicate.py: one study against another, claim by claim, with the paired
per-seed ratio where the trials share their seeds (synthetic studies with a known answer).

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "analysis", "replicate.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import replicate  # noqa: E402
from test_report import record, write_experiment  # noqa: E402

LABELS = (("BTIT*", "btitstar", 0.010, 27), ("ABIT*", "abitstar", 0.036, 35),
          ("BIT*", "bitstar", 0.020, 35), ("EIT*", "eitstar", 0.025, 26),
          ("AIT*", "aitstar", 0.5, 30))


def study(root, build, jobs, abit_factor=3.6, btit_scale=1.0, n=40, quick=None):
    """paper-dir of n trials per planner; each (label, trial) has the same seed and the same
    noise in every study, so that the paired ratio of two studies is exact."""
    trials = []
    for k in range(n):
        for label, planner, base, final in LABELS:
            rng = random.Random(f"{label}/{k}")
            time = base * math.exp(rng.gauss(0, 0.1))
            if label == "BTIT*":
                time *= btit_scale
            if label == "ABIT*":
                time *= abit_factor / 3.6 * btit_scale
            t = record(label, planner, k, time, final + rng.random())
            # The seed and ordinal btit gives the trial (the fixture's): the same in every study.
            t.update(btit_version=f"0.2.0 (git {build})", jobs=jobs)
            trials.append(t)
    write_experiment(root, "paper-dir", trials)
    if quick is not None:
        with open(os.path.join(root, "study.json"), "w") as stream:
            json.dump({"commit": build, "quick": quick, "how": "a test"}, stream)


class Replication(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.old = os.path.join(self.tmp.name, "old")
        self.new = os.path.join(self.tmp.name, "new")

    def tearDown(self):
        self.tmp.cleanup()

    def rows(self, text, start):
        return {l.split("|")[1].strip(): l for l in text.splitlines()
                if l.startswith("| ") and l.split("|")[1].strip().startswith(start)}

    def test_a_changed_verdict_the_paired_ratio_and_what_differs(self):
        study(self.old, "aaaaaaa", 1)
        # The new study: BTIT* 10% slower on the same seeds, ABIT* as fast as it.
        study(self.new, "bbbbbbb", 2, abit_factor=1.0, btit_scale=1.1)
        text = replicate.replication(self.new, self.old, 0.95)
        self.assertTrue(text.startswith(f"## Replication: `{self.new}` against `{self.old}`\n"))
        self.assertNotIn("exploratory", text.split("\n")[0])
        claims = self.rows(text[:text.index("### Verdicts that changed")], "DI:")
        speedup = claims["DI: BTIT* reaches a first solution 3.6x sooner than ABIT*"]
        self.assertIn("| reproduced |", speedup)
        self.assertTrue(speedup.rstrip().endswith("| **no** |"), speedup)
        self.assertTrue(claims["DI: BTIT* converges to lower costs than BIT* and ABIT*"]
                        .rstrip().endswith("| yes |"))
        self.assertTrue(claims["DI: EIT* succeeds in 89%"].rstrip().endswith("| - |"))
        self.assertIn("held, 1 changed", text)
        changed = text[text.index("### Verdicts that changed"):text.index("### Configurations")]
        row = [l for l in changed.splitlines() if l.startswith("| DI: BTIT* reaches a first "
                                                               "solution 3.6x")][0]
        self.assertIn("builds aaaaaaa -> bbbbbbb; --jobs 1 -> 2", row)
        configurations = text[text.index("### Configurations"):]
        btit = [l for l in configurations.splitlines() if l.startswith("| `paper-dir` | BTIT* |")]
        self.assertEqual(len(btit), 1)
        # Every trial 1.1x as long as its twin: the paired median and its interval are 1.10x.
        self.assertIn("| 1.10x [1.10x, 1.10x] (40) |", btit[0])
        self.assertIn("| 40 / 40 |", btit[0])

    def test_different_seeds_are_not_paired_and_a_quick_study_is_exploratory(self):
        study(self.old, "aaaaaaa", 1)
        study(self.new, "bbbbbbb", 2, n=2, quick=True)
        # Reseed the new study (another base seed, so every trial's seed is another): no pair
        # shares its seed any more.
        path = os.path.join(self.new, "paper-dir", "trials.jsonl.gz")
        descriptor_path = os.path.join(self.new, "paper-dir", "descriptor.json")
        import gzip
        import trial_records
        with open(descriptor_path) as stream:
            descriptor = json.load(stream)
        descriptor["seed"] += 1
        with open(descriptor_path, "w") as stream:
            json.dump(descriptor, stream)
        with gzip.open(path, "rt") as stream:
            trials = [json.loads(l) for l in stream]
        for t in trials:
            old_seed = t["seed"]
            t["seed"] = trial_records.derive_seed(descriptor["seed"], t["label"], t["trial"])
            self.assertNotEqual(t["seed"], old_seed)
        with gzip.open(path, "wt") as stream:
            stream.write("".join(json.dumps(t) + "\n" for t in trials))
        text = replicate.replication(self.new, self.old, 0.95)
        self.assertIn("(exploratory)", text.split("\n")[0])
        self.assertIn("Exploratory: the new study is a quick one", text)
        self.assertIn("0 have a verdict in both studies", text)
        self.assertIn("too few trials (n = 2 < 30)", text)
        self.assertIn("| no trials with the same seeds |", text)

    def test_command_line_writes_the_file_and_refuses_bad_input(self):
        study(self.old, "aaaaaaa", 1)
        study(self.new, "aaaaaaa", 1)
        out = os.path.join(self.tmp.name, "REPLICATION.md")
        result = subprocess.run([sys.executable, TOOL, self.new, "--against", self.old, "-o", out,
                                 "--against-name", "the old one", "--name", "the new one"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out) as stream:
            text = stream.read()
        self.assertIn("## Replication: `the new one` against `the old one`", text)
        # Named, neither study's path appears (a committed section cites no outside path).
        self.assertNotIn(self.new, text)
        self.assertNotIn(self.old, text)
        self.assertIn("| 1.00x [1.00x, 1.00x] (40) |", text)  # the same trials: ratio 1
        self.assertIn("3 have a verdict in both studies: 3 held, 0 changed", text)
        missing = subprocess.run([sys.executable, TOOL, self.new, "--against",
                                  os.path.join(self.tmp.name, "nowhere")], capture_output=True,
                                 text=True)
        self.assertEqual(missing.returncode, 2)
        self.assertIn("nowhere: no such results directory", missing.stderr)


if __name__ == "__main__":
    unittest.main()
