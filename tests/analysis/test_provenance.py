"""Tests of analysis/provenance.py: stale marks decided from git history, on a scratch
repository with known commits (planning code changed or not, a -dirty build, a commit the
clone does not have, an experiment holding trials of two builds).

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "analysis", "provenance.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import provenance as pv  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def git(repo, *args):
    return subprocess.run(["git", "-C", repo, *args], check=True, capture_output=True,
                          text=True).stdout.strip()


def commit_file(repo, path, text, message):
    full = os.path.join(repo, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as stream:
        stream.write(text)
    git(repo, "add", path)
    git(repo, "commit", "-qm", message)
    return git(repo, "rev-parse", "--short=7", "HEAD")


def experiment(root, name, builds):
    directory = os.path.join(root, name)
    results_fixture.write_results(
        directory, [{"label": "A", "trial": k, "btit_version": f"0.2.0 (git {build})"}
                    for k, build in enumerate(builds)], {"name": name}, packed=True)
    with open(os.path.join(directory, "version.json"), "w") as stream:
        json.dump({"git_describe_build": builds[0]}, stream)


class Describe(unittest.TestCase):
    def test_describe_strings(self):
        self.assertEqual(pv.parse_describe("bf64d9b"), ("bf64d9b", False))
        self.assertEqual(pv.parse_describe("bd41e4d-dirty"), ("bd41e4d", True))
        self.assertEqual(pv.parse_describe("v0.3.0"), ("v0.3.0", False))
        self.assertEqual(pv.parse_describe("v0.3.0-2-g1a2b3c4-dirty"), ("1a2b3c4", True))
        self.assertEqual(pv.record_build("0.2.0 (git v0.3.0-2-g1a2b3c4)"), "v0.3.0-2-g1a2b3c4")
        self.assertIsNone(pv.record_build(None))


class StaleMarks(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.repo = os.path.join(self.tmp.name, "repo")
        os.makedirs(self.repo)
        git(self.repo, "init", "-q")
        git(self.repo, "config", "user.email", "t@example.com")
        git(self.repo, "config", "user.name", "t")
        self.c1 = commit_file(self.repo, "algorithms/a.cpp", "one\n", "planner one")
        self.c2 = commit_file(self.repo, "docs/x.md", "text\n", "documentation only")
        git(self.repo, "tag", "v1")
        self.c3 = commit_file(self.repo, "dynamics/b.cpp", "two\n", "dynamics changed")
        self.results = os.path.join(self.tmp.name, "results")
        os.makedirs(self.results)
        experiment(self.results, "e1", [self.c1])
        experiment(self.results, "e2", ["v1"])
        experiment(self.results, "e3", [self.c3])
        experiment(self.results, "dirty", [self.c2 + "-dirty"])
        experiment(self.results, "missing", ["deadbee"])
        experiment(self.results, "mixed", [self.c2, self.c3])

    def tearDown(self):
        self.tmp.cleanup()

    def status(self, against):
        document = pv.provenance(self.results, against, repo=self.repo)
        return {name: e["status"] for name, e in document["experiments"].items()}, document

    def test_against_a_commit_that_changed_only_documentation_since(self):
        statuses, document = self.status(self.c2)
        self.assertEqual(statuses, {"e1": "current", "e2": "current", "e3": "stale",
                                    "dirty": "stale", "missing": "unknown", "mixed": "stale"})
        e3 = document["experiments"]["e3"]
        self.assertEqual(e3["builds"][self.c3]["changed"], ["dynamics/b.cpp"])
        self.assertIn("1 file of planning code", e3["reason"])
        self.assertIn("modified tree", document["experiments"]["dirty"]["reason"])
        self.assertIn("not in this clone", document["experiments"]["missing"]["reason"])
        mixed = document["experiments"]["mixed"]
        self.assertEqual(mixed["builds"][self.c2]["trials"], 1)
        self.assertIn("trials of 2 builds", mixed["reason"])

    def test_against_the_newest_commit(self):
        statuses, _ = self.status(self.c3)
        self.assertEqual(statuses["e1"], "stale")
        self.assertEqual(statuses["e2"], "stale")
        self.assertEqual(statuses["e3"], "current")

    def test_study_json_names_the_reference_and_check_compares(self):
        with open(os.path.join(self.results, "study.json"), "w") as stream:
            json.dump({"commit": self.c3}, stream)
        document = pv.provenance(self.results, None, repo=self.repo)
        self.assertEqual(document["reference"]["from"],
                         os.path.join(self.results, "study.json") + ": commit")
        with open(os.path.join(self.results, "study.json"), "w") as stream:
            json.dump({"commit": None}, stream)
        with self.assertRaises(pv.InputError) as caught:
            pv.provenance(self.results, None, repo=self.repo)
        self.assertIn("--against", str(caught.exception))


class CommittedProvenance(unittest.TestCase):
    def test_the_committed_marks_agree_with_git_history(self):
        result = subprocess.run([sys.executable, TOOL, os.path.join("paper", "results"),
                                 "--check"], cwd=ROOT, capture_output=True, text=True)
        if "cannot be checked in this clone" in result.stderr:
            self.skipTest(result.stderr.strip())
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(ROOT, "paper", "results", "provenance.json")) as stream:
            committed = json.load(stream)
        statuses = [e["status"] for e in committed["experiments"].values()]
        self.assertEqual(len(statuses), len([d for d in os.listdir(os.path.join(
            ROOT, "paper", "results")) if os.path.isdir(os.path.join(ROOT, "paper", "results", d))]))
        # Not vacuous: the committed study is one build, every experiment current against it;
        # against a build whose planning code differs (ecb12df, which produced the old
        # ablations) the same experiments must come out stale, every one.
        with tempfile.TemporaryDirectory() as scratch:
            out = os.path.join(scratch, "provenance.json")
            result = subprocess.run([sys.executable, TOOL, os.path.join("paper", "results"),
                                     "--against", "ecb12df", "-o", out], cwd=ROOT,
                                    capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(out) as stream:
                against_old = json.load(stream)
        old_statuses = [e["status"] for e in against_old["experiments"].values()]
        if "unknown" in old_statuses:
            self.skipTest("ecb12df is not in this clone (shallow): nothing to compare against")
        self.assertEqual(len(old_statuses), len(statuses))
        self.assertEqual(set(old_statuses), {"stale"}, against_old["experiments"])
        self.assertEqual(set(statuses) - {"current"}, set(), committed["experiments"])


if __name__ == "__main__":
    unittest.main()
