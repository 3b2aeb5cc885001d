#!/usr/bin/env -S /usr/bin/python3
"""Which committed experiments were produced by the code of the study's commit, from git history.

Usage:
    /usr/bin/python3 analysis/provenance.py RESULTS_ROOT [--against REV] [-o FILE] [--check]

Each trial record names the build that produced it (`btit_version`, "0.2.0 (git bf64d9b)":
`git describe --always --dirty --tags` when the btit binary was built, e.g. `bf64d9b`,
`v0.3.0`, `v0.3.0-2-g1a2b3c4-dirty`; a resumed experiment can hold trials of several builds;
records without it fall back to version.json's `git_describe_build`). The study has a
reference commit: RESULTS_ROOT/study.json's `commit` (written by scripts/reproduce.sh), its
`reference` when the results are assembled from several studies (analysis/commit_study.py), or
--against REV. An experiment is

- *current* when its build is the reference's, or its commit differs from the reference's only
  outside the code a planning run executes (PLANNING_PATHS: the planners, the dynamics, the
  worlds and collision checking, the runner and the defaults it resolves descriptors with, the
  shared headers);
- *stale* when `git diff` between the two commits changes a file under PLANNING_PATHS, or when
  its build was made from a modified tree (`-dirty`: the code that ran is in no commit) and is
  not the reference's own build;
- *unknown* when its commit (or the reference's) is not in this clone (a shallow clone, a
  commit that was never pushed): nothing can be decided.

An experiment is stale when one of its builds is, unknown when one is unknown and none is
stale. The result is written as JSON (default RESULTS_ROOT/provenance.json) for analysis/report.py,
which marks stale experiments without needing git itself (so the report regenerates the same
in any clone). --check recomputes it and exits 1 when the file differs (or 0 with a note on
stderr when a commit is missing from this clone, where it cannot be checked). Exit status 2
on bad input, naming the file and the field.
"""

import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import trial_records  # noqa: E402

PROG = "provenance.py"
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
# The code a planning run executes: what `btit run`'s trial children run and read.
PLANNING_PATHS = ("algorithms", "dynamics", "environments", "common", "experiments/runner",
                  "experiments/defaults.json")
EXIT_STALE_FILE = 1
EXIT_BAD_INPUT = 2
# Bad input raises report.InputError, whose message names the file and the field.
InputError = report.InputError
read_json = report.read_json


def parse_describe(text):
    """(commit-ish, dirty) of a `git describe --always --dirty --tags` string."""
    dirty = text.endswith("-dirty")
    base = text[:-len("-dirty")] if dirty else text
    match = re.fullmatch(r".+-\d+-g([0-9a-f]{4,40})", base)
    return (match.group(1) if match else base), dirty


def git(*args, repo=ROOT):
    result = subprocess.run(["git", "-C", repo, *args], capture_output=True, text=True)
    return result.returncode, result.stdout.strip()


def resolve(ref, repo=ROOT):
    """The full commit hash of ref, or None when this clone does not have it."""
    if not ref or not re.fullmatch(r"[0-9A-Za-z._/-]+", ref) or ref.startswith("-"):
        return None
    status, out = git("rev-parse", "--verify", "--quiet", ref + "^{commit}", repo=repo)
    return out if status == 0 and out else None


def planning_changes(a, b, repo=ROOT):
    """Files under PLANNING_PATHS that differ between commits a and b (sorted)."""
    status, out = git("diff", "--name-only", a, b, "--", *PLANNING_PATHS, repo=repo)
    if status != 0:
        raise InputError(f"git diff {a} {b} failed")
    return sorted(line for line in out.splitlines() if line)


def record_build(version):
    """The build of a trial record's `btit_version` ("0.2.0 (git bf64d9b)" -> "bf64d9b")."""
    match = re.fullmatch(r".*\(git ([^)]+)\)", version or "")
    return match.group(1) if match else None


def experiment_builds(root):
    """{experiment name: {build: trials}} of every experiment directory under root: the builds
    its trial records name (a resumed experiment can hold trials of several builds), else
    version.json's git_describe_build (the build that created the directory)."""
    builds = {}
    for directory in report.experiment_directories(root):
        descriptor = read_json(os.path.join(directory, "descriptor.json"))
        name = descriptor.get("name") if isinstance(descriptor, dict) else None
        if not isinstance(name, str):
            raise InputError(f"{directory}/descriptor.json: field 'name': expected a string")
        counts = {}
        try:
            for source, record in trial_records.read_trials(directory):
                build = record_build(record.get("btit_version"))
                if build is None:
                    counts = None  # records from before btit_version: fall back below
                    break
                counts[build] = counts.get(build, 0) + 1
        except trial_records.TrialsError as error:
            raise InputError(str(error)) from None
        if not counts:
            version = read_json(os.path.join(directory, "version.json"))
            build = version.get("git_describe_build") if isinstance(version, dict) else None
            if not isinstance(build, str) or not build:
                raise InputError(f"{directory}/version.json: field 'git_describe_build': "
                                 f"expected a string, got {build!r}")
            counts = {build: None}
        builds[name] = counts
    return builds


def reference_of(root, against):
    """The reference build string: --against, else study.json's commit."""
    if against:
        return against, "--against"
    study = os.path.join(root, "study.json")
    if os.path.exists(study):
        data = read_json(study)
        commit = data.get("commit") if isinstance(data, dict) else None
        if isinstance(commit, str) and commit:
            return commit, f"{study}: commit"
        # An assembled study (analysis/commit_study.py) has no single commit but names the
        # build of the study it adopted last, against which the kept experiments are marked.
        reference = data.get("reference") if isinstance(data, dict) else None
        if isinstance(reference, str) and reference:
            return reference, f"{study}: reference"
        raise InputError(f"{study}: field 'commit': no single commit (got {commit!r}) and no "
                         "'reference'; name the reference with --against REV")
    raise InputError(f"{root}: no study.json; name the reference with --against REV")


def provenance(root, against=None, repo=ROOT):
    """The provenance document of the experiments under root (see the module docstring)."""
    reference, source = reference_of(root, against)
    ref, ref_dirty = parse_describe(reference)
    ref_commit = resolve(ref, repo)
    document = {
        "reference": {"build": reference, "from": source, "commit": ref_commit,
                      "dirty": ref_dirty},
        "planning_paths": list(PLANNING_PATHS),
        "experiments": {},
    }
    for name, counts in experiment_builds(root).items():
        entry = {"builds": {}}
        for build, trials in counts.items():
            one = judge(build, reference, ref_commit, ref_dirty, repo)
            one["trials"] = trials
            entry["builds"][build] = one
        statuses = [b["status"] for b in entry["builds"].values()]
        status = ("stale" if "stale" in statuses else "unknown" if "unknown" in statuses
                  else "current")
        if len(counts) == 1:
            reason = next(iter(entry["builds"].values()))["reason"]
        else:
            reason = (f"trials of {len(counts)} builds: " + "; ".join(
                f"{b} ({e['trials']}): {e['status']}" for b, e in entry["builds"].items()))
        entry.update(status=status, reason=reason)
        document["experiments"][name] = entry
    return document


def judge(build, reference, ref_commit, ref_dirty, repo):
    """{commit, status, reason, changed} of one build against the reference."""
    base, dirty = parse_describe(build)
    commit = resolve(base, repo)
    entry = {"commit": commit, "changed": []}
    if build == reference:
        entry.update(status="current", reason="built from the study's commit"
                     + (" (the same modified tree)" if dirty else ""))
    elif commit is None or ref_commit is None:
        missing = build if commit is None else reference
        entry.update(status="unknown", reason=f"commit {missing} is not in this clone")
    elif dirty or ref_dirty:
        entry.update(status="stale", reason="built from a modified tree (-dirty): the code "
                     "that ran is in no commit" if dirty else "the study's build is from a "
                     "modified tree (-dirty)")
    else:
        changed = planning_changes(commit, ref_commit, repo)
        entry["changed"] = changed
        if changed:
            entry.update(status="stale", reason=f"{len(changed)} file"
                         f"{'s' if len(changed) != 1 else ''} of planning code differ from the "
                         "study's commit")
        else:
            entry.update(status="current", reason="planning code identical to the study's "
                         "commit" if commit != ref_commit else "built from the study's commit")
    return entry


def dumps(document):
    return json.dumps(document, indent=1, sort_keys=True) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", help="directory of experiment results directories")
    parser.add_argument("--against", help="the reference build (commit, tag or describe "
                        "string); default: RESULTS_ROOT/study.json's commit")
    parser.add_argument("-o", "--out", help="output (default RESULTS_ROOT/provenance.json)")
    parser.add_argument("--check", action="store_true",
                        help="recompute and compare with the file instead of writing it")
    args = parser.parse_args(argv)
    out = args.out or os.path.join(args.results, "provenance.json")
    try:
        if args.check:
            committed = read_json(out)
            against = args.against
            if against is None:
                # As the file was written: from study.json when it names the reference, else
                # from the build the committed file names.
                try:
                    reference_of(args.results, None)
                except InputError:
                    against = committed.get("reference", {}).get("build")
            document = provenance(args.results, against)
        else:
            document = provenance(args.results, args.against)
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.check:
        unknown = [n for n, e in document["experiments"].items() if e["status"] == "unknown"]
        if document["reference"]["commit"] is None or unknown:
            print(f"{PROG}: {out} cannot be checked in this clone: commits missing for "
                  + (", ".join(unknown) if unknown else "the reference"), file=sys.stderr)
            return 0
        if dumps(document) != dumps(committed):
            print(f"{PROG}: {out} differs from what git history says; regenerate it with "
                  f"/usr/bin/python3 analysis/provenance.py {args.results} --against "
                  f"{document['reference']['build']}", file=sys.stderr)
            return EXIT_STALE_FILE
        print(f"{out}: agrees with git history")
        return 0
    try:
        report.write_output(out, dumps(document), [args.results])
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
