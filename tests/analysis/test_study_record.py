"""Tests of analysis/study_record.py: study.json says which builds made a study's trials and how
they were run, and an adopted study says what its results hold now.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "analysis", "study_record.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import study_record as sr  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402

MACHINE = {"host": "vm", "cpu": "AMD EPYC", "cores": 2, "memory": "23.5 GiB"}


def experiment(root, name, build, trials, runs):
    """An experiment of `trials` records of one build whose machine.json records `runs`."""
    directory = os.path.join(root, name)
    results_fixture.write_results(
        directory, [{"label": "A", "trial": k, "btit_version": f"0.3.0 (git {build})"}
                    for k in range(trials)], {"name": name})
    with open(os.path.join(directory, "machine.json"), "w") as stream:
        json.dump(dict(MACHINE, runs=runs), stream)
    with open(os.path.join(directory, "version.json"), "w") as stream:
        json.dump({"git_describe_build": build}, stream)
    return directory


def slurm_run(task):
    return {"jobs": 1, "slurm": {"array_job": "7", "array_task": str(task)}}


def tags(commit):
    return {"v0.3.0": "v0.3.0"}.get(commit)


class Adopted(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def read(self):
        with open(os.path.join(self.out, "study.json")) as stream:
            return json.load(stream)

    def test_refresh_says_what_the_results_hold_now(self):
        experiment(self.out, "a", "v0.3.0", 3, [slurm_run(1)])
        sr.update(self.out, "refresh", jobs=2, tag_of=tags)
        first = self.read()
        self.assertEqual(first["builds"], {"v0.3.0": 3})
        self.assertEqual((first["commit"], first["tag"]), ("v0.3.0", "v0.3.0"))
        self.assertIn("1 runs of btit run (--jobs 1), 1 of them Slurm array tasks", first["how"])
        self.assertEqual(first["machine"], MACHINE)
        # A second experiment, two runs of which one outside Slurm: the same refresh counts it
        # (study.json written when only "a" was adopted must not stay).
        experiment(self.out, "b", "v0.3.0", 5, [slurm_run(2), {"jobs": 2}])
        sr.update(self.out, "refresh", jobs=2, tag_of=tags)
        second = self.read()
        self.assertEqual(second["builds"], {"v0.3.0": 8})
        self.assertIn("3 runs of btit run (--jobs 1, --jobs 2), 2 of them Slurm array tasks",
                      second["how"])
        self.assertEqual(second["runs"], [])

    def test_two_builds_have_no_commit(self):
        experiment(self.out, "a", "v0.3.0", 2, [{"jobs": 1}])
        experiment(self.out, "b", "bf64d9b", 4, [{"jobs": 1}])
        sr.update(self.out, "adopt", tag_of=tags)
        study = self.read()
        self.assertEqual(study["builds"], {"v0.3.0": 2, "bf64d9b": 4})
        self.assertIsNone(study["commit"])
        self.assertIsNone(study["tag"])
        self.assertNotIn("Slurm", study["how"])

    def test_refresh_leaves_a_study_of_its_own_runs_and_an_assembled_one(self):
        experiment(self.out, "a", "v0.3.0", 2, [{"jobs": 2}])
        sr.update(self.out, "start", command="./scripts/reproduce.sh", jobs=2,
                  now="2026-12-24T01:00:00Z", tag_of=tags)
        sr.update(self.out, "finish", now="2026-12-24T02:00:00Z", tag_of=tags)
        ran = self.read()
        self.assertEqual(ran["how"], "./scripts/reproduce.sh (--jobs 2, 2026-12-24T01:00:00Z to "
                                     "2026-12-24T02:00:00Z)")
        experiment(self.out, "b", "v0.3.0", 9, [{"jobs": 1}])
        sr.update(self.out, "refresh", tag_of=tags)
        self.assertEqual(self.read(), ran)
        assembled = {"commit": None, "reference": "v0.3.0", "how": "assembled: ...",
                     "assembled": {"adopted": ["a"], "kept": ["b"]}, "runs": []}
        with open(os.path.join(self.out, "study.json"), "w") as stream:
            json.dump(assembled, stream)
        sr.update(self.out, "refresh", tag_of=tags)
        self.assertEqual(self.read(), assembled)

    def test_bad_input_names_the_file_and_the_field(self):
        directory = experiment(self.out, "a", "v0.3.0", 2, [])
        with open(os.path.join(directory, "machine.json"), "w") as stream:
            json.dump(dict(MACHINE, runs="yesterday"), stream)
        result = subprocess.run(["/usr/bin/python3", TOOL, self.out, "--phase", "adopt"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2, result.stdout)
        self.assertIn(f"{directory}/machine.json: field 'runs': expected a list, got 'yesterday'",
                      result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.out, "study.json")))
        result = subprocess.run(["/usr/bin/python3", TOOL, self.out, "--phase", "begin"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--phase: expected start, finish, adopt or refresh, got 'begin'",
                      result.stderr)

    def test_each_malformed_field_is_refused_and_nothing_is_written(self):
        directory = experiment(self.out, "a", "v0.3.0", 2, [])
        machine = os.path.join(directory, "machine.json")
        study = os.path.join(self.out, "study.json")
        cases = [
            (machine, ["vm"], "adopt", f"{machine}: expected an object"),
            (machine, dict(MACHINE, runs=[3]), "adopt",
             f"{machine}: field 'runs': expected objects, got 3"),
            (study, {"runs": "none"}, "refresh", f"{study}: field 'runs': expected a list"),
            (study, {"runs": []}, "finish", f"{study}: field 'runs': no run to finish"),
        ]
        for path, document, phase, message in cases:
            with open(path, "w") as stream:
                json.dump(document, stream)
            before = open(study).read() if os.path.exists(study) else None
            with self.assertRaises(sr.InputError) as caught:
                sr.update(self.out, phase, tag_of=tags)
            self.assertIn(message, str(caught.exception))
            self.assertEqual(open(study).read() if os.path.exists(study) else None, before)
            with open(machine, "w") as stream:
                json.dump(dict(MACHINE, runs=[]), stream)


if __name__ == "__main__":
    unittest.main()
