#!/usr/bin/env -S /usr/bin/python3
"""scripts/reproduce.sh makes a new study and writes nothing tracked (issue 25, item 1).

Usage: /usr/bin/python3 tests/repository/check_reproduce.py SOURCE_DIR BUILD_DIR

In a clean export of the repository's tracked files (a fresh git repository holding them as one
commit), with BUILD_DIR's btit: `scripts/reproduce.sh --quick --only experiments/paper/dir`
must leave `git status --porcelain` empty and put a study (its report, study.json, and its
replication of the committed study, headed exploratory) into
results/reproduce/COMMIT-quick/; the same command again must refuse the non-empty target,
--resume must continue it without running a trial, and a target under paper/ or --quick with
--commit-results must be refused. Exit status 0 when all hold, 1 otherwise.
"""

import json
import os
import subprocess
import sys
import tempfile


def run(command, cwd, env=None):
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)


def main(argv):
    source, build = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)

    with tempfile.TemporaryDirectory() as scratch:
        export = os.path.join(scratch, "btit")
        os.makedirs(export)
        # The tracked files as they are in the working tree (edits not yet committed included).
        files = [f for f in run(["git", "ls-files", "-z"], source).stdout.split("\0")
                 if f and os.path.exists(os.path.join(source, f))]
        tar = subprocess.run(["tar", "-cf", "-", "--null", "-T", "-"], cwd=source,
                             input="\0".join(files).encode(), capture_output=True, check=True)
        subprocess.run(["tar", "-xf", "-"], cwd=export, input=tar.stdout, check=True)
        for command in (["git", "init", "-q"], ["git", "add", "-A"],
                        ["git", "-c", "user.email=t@example.com", "-c", "user.name=t", "commit",
                         "-qm", "export"]):
            subprocess.run(command, cwd=export, check=True, capture_output=True)
        describe = run(["git", "describe", "--always", "--dirty", "--tags"], export).stdout.strip()
        env = dict(os.environ, BTIT_BUILD_DIR=build)
        quick = ["./scripts/reproduce.sh", "--quick", "--only", "experiments/paper/dir", "--jobs",
                 "2"]
        first = run(quick, export, env)
        check(first.returncode == 0, f"the quick study failed:\n{first.stdout}\n{first.stderr}")
        status = run(["git", "status", "--porcelain", "--untracked-files=all"], export).stdout
        check(status == "", f"reproduce.sh --quick left git status not empty:\n{status}")
        target = os.path.join(export, "results", "reproduce", describe + "-quick")
        for name in ("README.md", "REPLICATION.md", "study.json", "conformance.json",
                     "provenance.json", os.path.join("paper-dir", "trials.jsonl.gz")):
            check(os.path.exists(os.path.join(target, name)), f"{target}: no {name}")
        if os.path.exists(os.path.join(target, "REPLICATION.md")):
            with open(os.path.join(target, "REPLICATION.md")) as stream:
                heading = stream.readline()
            check("against `paper/results` (exploratory)" in heading,
                  f"REPLICATION.md heading: {heading!r}")
        if os.path.exists(os.path.join(target, "README.md")):
            with open(os.path.join(target, "README.md")) as stream:
                text = stream.read()
            check("too few trials (n = 2 < 30)" in text, "the quick report gives verdicts")
            check("## Replication: " in text, "the quick report lacks its replication")
        machine = os.path.join(target, "paper-dir", "machine.json")
        if os.path.exists(machine):
            with open(machine) as stream:
                check("runs" in json.load(stream), f"{machine} is not the runner's")
        if os.path.exists(os.path.join(target, "study.json")):
            with open(os.path.join(target, "study.json")) as stream:
                study = json.load(stream)
            check(study.get("quick") is True and study.get("commit") and study.get("finished")
                  and isinstance(study.get("machine"), dict), f"study.json: {study}")
        again = run(quick, export, env)
        check(again.returncode == 2 and "is not empty" in again.stderr,
              f"a second run into the non-empty target was not refused: {again.returncode} "
              f"{again.stderr}")
        resumed = run(quick + ["--resume"], export, env)
        check(resumed.returncode == 0 and "ran 0 trials" in resumed.stdout + resumed.stderr,
              f"--resume did not continue the study:\n{resumed.stdout}\n{resumed.stderr}")
        into_paper = run(quick + ["--out", "paper/new"], export, env)
        check(into_paper.returncode == 2 and "never goes into paper/" in into_paper.stderr,
              f"--out paper/new was not refused: {into_paper.stderr}")
        commit_quick = run(quick + ["--commit-results"], export, env)
        check(commit_quick.returncode == 2, "--quick --commit-results was not refused")
        status = run(["git", "status", "--porcelain", "--untracked-files=all"], export).stdout
        check(status == "", f"git status not empty at the end:\n{status}")
    for failure in failures:
        print(f"check_reproduce: {failure}", file=sys.stderr)
    if not failures:
        print("check_reproduce: a new study, nothing tracked written, refusals as documented")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
