"""Tests of analysis/commit_study.py: a study's experiments adopted into the committed results,
problem_source made relative to the data directory, and study.json saying whether the results
are one study or assembled from several.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import gzip
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "analysis", "commit_study.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import commit_study as cs  # noqa: E402
import provenance as pv  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def experiment(root, name, build, source, trials=2, packed=False):
    directory = os.path.join(root, name)
    results_fixture.write_results(
        directory, [{"label": "A", "trial": k, "btit_version": f"0.3.0 (git {build})"}
                    for k in range(trials)],
        {"name": name, "problem_source": source}, packed=packed)
    with open(os.path.join(directory, "version.json"), "w") as stream:
        json.dump({"git_describe_build": build}, stream)
    return directory


def study_json(root, commit, how="ran"):
    with open(os.path.join(root, "study.json"), "w") as stream:
        json.dump({"commit": commit, "tag": commit, "how": how, "quick": False, "runs": [],
                   "machine": {"cores": 2}}, stream)


def read(path):
    with open(path) as stream:
        return json.load(stream)


def trial_lines(directory):
    with gzip.open(os.path.join(directory, "trials.jsonl.gz"), "rt") as stream:
        return [json.loads(line) for line in stream if line.strip()]


class RelativeSource(unittest.TestCase):
    def test_install_and_checkout_paths_become_relative(self):
        cases = {
            "/opt/btit/share/btit/environments/worlds/lab_lq.problem.json":
                "environments/worlds/lab_lq.problem.json",
            "/home/u/btit/environments/worlds/lab_dir.problem.json":
                "environments/worlds/lab_dir.problem.json",
            "/work/btit-0.3.0/share/btit/experiments/families/doors_di.json (family doors)":
                "experiments/families/doors_di.json (family doors)",
            # Already relative: a label as btit run wrote it from a checkout.
            "environments/worlds/lab_dir.problem.json": "environments/worlds/lab_dir.problem.json",
            "inline": "inline",
        }
        for source, expected in cases.items():
            self.assertEqual(cs.relative_source(source, "d.json"), expected, source)

    def test_innermost_data_directory_wins(self):
        # A checkout under a folder named experiments/: the path inside btit is kept.
        self.assertEqual(
            cs.relative_source("/experiments/btit/environments/worlds/w.problem.json", "d"),
            "environments/worlds/w.problem.json")

    def test_absolute_path_outside_a_data_directory_is_refused(self):
        with self.assertRaises(cs.InputError) as caught:
            cs.relative_source("/tmp/mine/p.json", "X/descriptor.json")
        self.assertIn("X/descriptor.json", str(caught.exception))
        self.assertIn("problem_source", str(caught.exception))
        self.assertIn("/tmp/mine/p.json", str(caught.exception))


class Adoption(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.study = os.path.join(self.tmp.name, "study")
        self.into = os.path.join(self.tmp.name, "results")
        os.makedirs(self.study)
        self.install = "/opt/btit/share/btit/environments/worlds/lab_lq.problem.json"

    def tearDown(self):
        self.tmp.cleanup()

    def run_tool(self):
        return subprocess.run(["/usr/bin/python3", TOOL, self.study, "--into", self.into],
                              capture_output=True, text=True)

    def test_whole_replacement_takes_the_study_json(self):
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        experiment(self.study, "a", "v0.3.0", self.install, trials=3)
        study_json(self.study, "v0.3.0", how="from the tag")
        result = self.run_tool()
        self.assertEqual(result.returncode, 0, result.stderr)
        study = read(os.path.join(self.into, "study.json"))
        self.assertEqual(study["commit"], "v0.3.0")
        self.assertEqual(study["how"], "from the tag")
        self.assertNotIn("assembled", study)
        descriptor = read(os.path.join(self.into, "a", "descriptor.json"))
        self.assertEqual(descriptor["problem_source"], "environments/worlds/lab_lq.problem.json")
        # The plain trials of the study, packed: three records of the new build.
        records = trial_lines(os.path.join(self.into, "a"))
        self.assertEqual(len(records), 3)
        self.assertEqual({r["btit_version"] for r in records}, {"0.3.0 (git v0.3.0)"})
        self.assertFalse(os.path.exists(os.path.join(self.into, "a", "trials.jsonl")))

    def test_theorem1_command_paths_become_relative(self):
        experiment(self.study, "a", "v0.3.0", self.install)
        study_json(self.study, "v0.3.0")
        with open(os.path.join(self.study, "theorem1.json"), "w") as stream:
            json.dump({"command": "btit_theorem1 --worlds /opt/x/share/btit/environments/worlds"
                                  " --instances 1000", "systems": [1]}, stream)
        result = self.run_tool()
        self.assertEqual(result.returncode, 0, result.stderr)
        theorem1 = read(os.path.join(self.into, "theorem1.json"))
        self.assertEqual(theorem1["command"],
                         "btit_theorem1 --worlds environments/worlds --instances 1000")
        self.assertEqual(theorem1["systems"], [1])

    def test_theorem1_command_that_is_not_a_string_is_refused(self):
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        before = trial_lines(os.path.join(self.into, "a"))
        experiment(self.study, "a", "v0.3.0", self.install)
        study_json(self.study, "v0.3.0")
        with open(os.path.join(self.study, "theorem1.json"), "w") as stream:
            json.dump({"command": ["btit_theorem1", "--worlds", "x"]}, stream)
        result = self.run_tool()
        self.assertEqual(result.returncode, 2, result.stdout)
        self.assertIn("theorem1.json: field 'command': expected a string", result.stderr)
        self.assertEqual(trial_lines(os.path.join(self.into, "a")), before)
        self.assertFalse(os.path.exists(os.path.join(self.into, "theorem1.json")))

    def test_partial_study_makes_an_assembled_study_json(self):
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        experiment(self.into, "b", "old2", "environments/worlds/x.problem.json", packed=True)
        experiment(self.into, "c", "old2", "environments/worlds/x.problem.json", packed=True)
        kept_before = trial_lines(os.path.join(self.into, "b"))
        experiment(self.study, "a", "v0.3.0", self.install)
        study_json(self.study, "v0.3.0", how="from the tag on Slurm")
        result = self.run_tool()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("2 kept", result.stdout)
        study = read(os.path.join(self.into, "study.json"))
        self.assertIsNone(study["commit"])
        self.assertEqual(study["reference"], "v0.3.0")
        self.assertEqual(study["assembled"]["adopted"], ["a"])
        self.assertEqual(study["assembled"]["kept"], ["b", "c"])
        self.assertIn("from the tag on Slurm", study["how"])
        self.assertIn("assembled", study["how"])
        # The kept experiments are untouched; provenance.py finds its reference in study.json.
        self.assertEqual(trial_lines(os.path.join(self.into, "b")), kept_before)
        self.assertEqual(pv.reference_of(self.into, None), ("v0.3.0", os.path.join(
            self.into, "study.json") + ": reference"))

    def test_refused_input_changes_nothing(self):
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        experiment(self.into, "b", "old1", "environments/worlds/x.problem.json", packed=True)
        before = {name: trial_lines(os.path.join(self.into, name)) for name in ("a", "b")}
        experiment(self.study, "a", "v0.3.0", self.install)
        experiment(self.study, "b", "v0.3.0", "/tmp/elsewhere/p.json")  # refused
        study_json(self.study, "v0.3.0")
        result = self.run_tool()
        self.assertEqual(result.returncode, 2)
        self.assertIn("/tmp/elsewhere/p.json", result.stderr)
        for name in ("a", "b"):
            self.assertEqual(trial_lines(os.path.join(self.into, name)), before[name], name)
        self.assertFalse(os.path.exists(os.path.join(self.into, "study.json")))
        self.assertEqual(sorted(os.listdir(self.into)), ["a", "b"])

    def test_unfinished_experiment_is_refused_and_nothing_changes(self):
        # A merge of one shard of three (headline-enclosure-110 was committed so once, 5 of its
        # 300 trials): the descriptor describes 4 trials of A and B, the records hold 4 of A
        # and 1 of B.
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        before = trial_lines(os.path.join(self.into, "a"))
        directory = os.path.join(self.study, "a")
        results_fixture.write_results(
            directory, [{"label": label, "trial": k} for label, n in (("A", 4), ("B", 1))
                        for k in range(n)],
            {"name": "a", "problem_source": self.install, "trials": 4})
        experiment(self.study, "b", "v0.3.0", self.install, trials=3)  # finished
        study_json(self.study, "v0.3.0")
        result = self.run_tool()
        self.assertEqual(result.returncode, 2, result.stdout)
        self.assertIn(f"{directory}: experiment 'a' is not finished", result.stderr)
        self.assertIn("described 4 per configuration, recorded 1 for 'B'", result.stderr)
        self.assertEqual(trial_lines(os.path.join(self.into, "a")), before)
        self.assertEqual(sorted(os.listdir(self.into)), ["a"])
        # Finished, the same study is adopted.
        results_fixture.write_results(
            directory, [{"label": label, "trial": k} for label in ("A", "B") for k in range(4)],
            {"name": "a", "problem_source": self.install, "trials": 4})
        result = self.run_tool()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(len(trial_lines(os.path.join(self.into, "a"))), 8)
        self.assertEqual(len(trial_lines(os.path.join(self.into, "b"))), 3)

    def test_descriptor_without_trials_is_refused(self):
        directory = experiment(self.study, "a", "v0.3.0", self.install)
        descriptor = read(os.path.join(directory, "descriptor.json"))
        del descriptor["trials"]
        with open(os.path.join(directory, "descriptor.json"), "w") as stream:
            json.dump(descriptor, stream)
        study_json(self.study, "v0.3.0")
        result = self.run_tool()
        self.assertEqual(result.returncode, 2, result.stdout)
        self.assertIn("descriptor.json: field 'trials': expected an integer, got None",
                      result.stderr)
        self.assertFalse(os.path.exists(self.into) and os.listdir(self.into))

    def test_partial_study_without_one_build_is_refused(self):
        experiment(self.into, "a", "old1", "environments/worlds/x.problem.json", packed=True)
        experiment(self.into, "b", "old1", "environments/worlds/x.problem.json", packed=True)
        experiment(self.study, "a", "v0.3.0", self.install)
        study_json(self.study, None)
        result = self.run_tool()
        self.assertEqual(result.returncode, 2)
        self.assertIn("commit", result.stderr)


if __name__ == "__main__":
    unittest.main()
