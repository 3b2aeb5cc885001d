"""Tests of analysis/conformance.py: results against the descriptors that describe them (a
budget override, too few trials, an undescribed configuration, a changed parameter, no
descriptor), with a stand-in for `btit validate`. The committed results themselves are checked
by the CTest test paper.conformance, which runs the tool with the real btit.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import stat
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "analysis", "conformance.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import conformance as cf  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402

# `btit validate PATH` as the tool calls it: prints PATH's "resolved" member.
FAKE_BTIT = """#!/usr/bin/python3
import json, sys
print(json.dumps(json.load(open(sys.argv[2]))["resolved"]))
"""


def resolved(name, trials=4, time=2.0, samples=200):
    return {"name": name, "trials": trials, "time": time, "seed": 1, "problem_source": "p.json",
            "problem": {"world": "w"},
            "planners": [{"label": "A", "planner": "btitstar",
                          "parameters": {"samples_per_batch": samples}},
                         {"label": "B", "planner": "abitstar", "parameters": {}}]}


class Conformance(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.btit = os.path.join(self.tmp.name, "btit")
        with open(self.btit, "w") as stream:
            stream.write(FAKE_BTIT)
        os.chmod(self.btit, os.stat(self.btit).st_mode | stat.S_IEXEC)
        self.descriptors = os.path.join(self.tmp.name, "experiments")
        self.results = os.path.join(self.tmp.name, "results")
        os.makedirs(os.path.join(self.descriptors, "paper"))
        os.makedirs(os.path.join(self.descriptors, "budgets"))
        os.makedirs(self.results)

    def tearDown(self):
        self.tmp.cleanup()

    def describe(self, name, folder="paper", **resolved_fields):
        path = os.path.join(self.descriptors, folder, name + ".json")
        with open(path, "w") as stream:
            json.dump({"name": name, "planners": [], "resolved": resolved(name, **resolved_fields)},
                      stream)

    def run_experiment(self, name, descriptor, labels=("A", "B"), per_label=4, limit=2.0):
        directory = os.path.join(self.results, name)
        descriptor = dict(descriptor, problem_source="elsewhere/p.json")  # a path: ignored
        results_fixture.write_results(
            directory, [{"label": label, "trial": k, "time_limit": limit}
                        for k in range(per_label) for label in labels], descriptor, packed=True)

    def differences(self):
        document = cf.conformance(self.results, self.descriptors, self.btit)
        return {name: e["differences"] for name, e in document["experiments"].items()}

    def test_what_differs_is_named_by_field(self):
        for name in ("ok", "budget", "short", "extra", "parameter"):
            self.describe(name)
        self.describe("benchmark", folder="budgets")  # not a folder of the study
        self.run_experiment("ok", resolved("ok"))
        self.run_experiment("budget", resolved("budget", time=1.0), limit=1.0)
        self.run_experiment("short", resolved("short", trials=2), per_label=2)
        # Its records are trials of its own descriptor (a third configuration), not of the
        # committed one.
        extra = resolved("extra")
        extra["planners"] = extra["planners"] + [{"label": "C", "planner": "bitstar",
                                                  "parameters": {}}]
        self.run_experiment("extra", extra, labels=("A", "B", "C"))
        self.run_experiment("parameter", resolved("parameter", samples=100))
        self.run_experiment("benchmark", resolved("benchmark"))
        found = self.differences()
        self.assertEqual(found["ok"], [])
        self.assertEqual(found["budget"], ["time: described 2.0, recorded 1.0",
                                           "trial records: time_limit 1.0 where 2.0 is described"])
        self.assertEqual(found["short"], [
            "trials: described 4, recorded 2",
            "trial records: described 4 per configuration, recorded 2 for 'A', 'B'"])
        self.assertEqual(found["extra"], ["planners: described 2 entries, recorded 3",
                                          "trial records: configurations not described: 'C'"])
        self.assertEqual(found["parameter"], [
            "planners[0].parameters.samples_per_batch: described 200, recorded 100"])
        self.assertEqual(len(found["benchmark"]), 1)
        self.assertIn("no descriptor named 'benchmark'", found["benchmark"][0])

    def test_a_family_sweep_counts_its_trials_per_world(self):
        os.makedirs(os.path.join(self.descriptors, "families"))
        sweep = resolved("sweep", trials=2)
        sweep["problem"] = {"family": "doors", "parameters": [0.8], "worlds": 3,
                            "generated": [{"parameter": 0.8, "seed": k, "discarded": 0,
                                           "digest": "%016x" % k} for k in (1, 2, 3)]}
        with open(os.path.join(self.descriptors, "families", "sweep.json"), "w") as stream:
            json.dump({"name": "sweep", "planners": [], "resolved": sweep}, stream)
        def run(per_label):  # trial t is on world t mod 3 (experiments/README.md)
            results_fixture.write_results(
                os.path.join(self.results, "sweep"),
                [{"label": label, "trial": k, "time_limit": 2.0,
                  "world": {"family": "doors", "parameter": 0.8, "seed": k % 3 + 1}}
                 for k in range(per_label) for label in ("A", "B")],
                dict(sweep, problem_source="elsewhere/p.json"), packed=True)
        run(6)  # 2 trials x 3 worlds
        self.assertEqual(self.differences()["sweep"], [])
        run(3)  # the second round over the 3 worlds missing
        self.assertEqual(self.differences()["sweep"], [
            "trial records: described 6 per configuration, recorded 3 for 'A', 'B'"])

    def test_check_fails_when_an_experiment_changes_either_way(self):
        self.describe("ok")
        self.describe("budget")
        self.run_experiment("ok", resolved("ok"))
        self.run_experiment("budget", resolved("budget", time=1.0), limit=1.0)
        command = [sys.executable, TOOL, self.results, "--descriptors", self.descriptors,
                   "--btit", self.btit]
        self.assertEqual(subprocess.run(command, capture_output=True).returncode, 0)
        check = subprocess.run(command + ["--check"], capture_output=True, text=True)
        self.assertEqual(check.returncode, 0, check.stderr)
        self.assertIn("1 experiments as described, 1 not", check.stdout)
        # The listed one now conforms (re-run at the described budget): the file must say so.
        self.describe("budget", time=1.0)
        check = subprocess.run(command + ["--check"], capture_output=True, text=True)
        self.assertEqual(check.returncode, 1)
        self.assertIn("budget:", check.stderr)
        self.assertIn("out of date", check.stderr)
        # An unlisted one no longer conforms (its descriptor changed under it).
        subprocess.run(command, check=True, capture_output=True)
        self.describe("ok", trials=8)
        check = subprocess.run(command + ["--check"], capture_output=True, text=True)
        self.assertEqual(check.returncode, 1)
        self.assertIn("ok:", check.stderr)

    def test_bad_input_exits_2_naming_the_file(self):
        self.describe("ok")
        os.makedirs(os.path.join(self.results, "ok"))
        with open(os.path.join(self.results, "ok", "descriptor.json"), "w") as stream:
            stream.write("{broken")
        result = subprocess.run([sys.executable, TOOL, self.results, "--descriptors",
                                 self.descriptors, "--btit", self.btit], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("ok/descriptor.json: not JSON", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.results, "conformance.json")))


if __name__ == "__main__":
    unittest.main()
