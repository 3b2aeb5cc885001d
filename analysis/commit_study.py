#!/usr/bin/env -S /usr/bin/python3
"""Adopt a study's finished experiments into the committed results (scripts/reproduce.sh
--commit-results calls this; it is the only writer of paper/results besides a person).

Usage:
    /usr/bin/python3 analysis/commit_study.py STUDY --into paper/results [--repo-root DIR]

For every experiment directory of STUDY (one holding descriptor.json): INTO/NAME is replaced by
its descriptor.json, version.json, machine.json and trials packed as trials.jsonl.gz
(`gzip -9n`: the same trials give the same bytes). Experiments of INTO that STUDY does not hold
stay as they are.

An experiment that is not finished is refused: one whose trial records are not what its own
descriptor.json describes (fewer records of a configuration than its `trials`, a label it does not
name, a `time_limit` other than its `time`), as a merge of some of its shards leaves it, or a run
stopped before its end (conformance.record_differences, applied to the experiment's own
descriptor; conformance.py compares it with the committed descriptor instead). A run with
--trials 30 records `trials` 30 and is finished at 30; the report then says it is not as its
committed descriptor describes.

Two things are made right on the way in:

- descriptor.json's `problem_source` is a label of where the problem came from. A run of an
  installed btit, or one given absolute paths (a Slurm job), records an absolute path such as
  /opt/btit/share/btit/environments/worlds/lab_lq.problem.json; committed, it would name a
  directory of one machine. A path under a btit data directory (a checkout or PREFIX/share/btit:
  the directory holding `environments/` and `experiments/`) is recorded relative to it
  (`environments/worlds/lab_lq.problem.json`); any other absolute path is refused, naming it.
- theorem1.json (btit_theorem1's table), when STUDY has one, replaces INTO's, the paths in its
  `command` made relative the same way.
- INTO/study.json says how INTO came to be. When STUDY replaces every experiment of INTO, it is
  STUDY's study.json. When INTO keeps experiments STUDY does not hold, INTO is assembled: its
  study.json has `commit` null (no single build), `reference` the build of STUDY (what
  analysis/provenance.py marks stale against), `assembled` naming the adopted and the kept
  experiments, and a `how` saying so, followed by STUDY's own account.

Exit status 0 on success, 2 on bad input (naming the file and the field); nothing under INTO
is changed when the input is refused.
"""

import argparse
import gzip
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import conformance  # noqa: E402
import provenance  # noqa: E402
import report  # noqa: E402
import trial_records  # noqa: E402

PROG = "commit_study.py"
InputError = report.InputError
read_json = report.read_json
COPIED = ("descriptor.json", "version.json", "machine.json")
# A btit data directory holds these two folders (a checkout, or PREFIX/share/btit).
DATA_FOLDERS = ("environments", "experiments")


def relative_source(source, where):
    """problem_source relative to the btit data directory it lies under (unchanged when it is
    not absolute). A family sweep's label "PATH (family NAME)" keeps its suffix."""
    if not isinstance(source, str):
        raise InputError(f"{where}: field 'problem_source': expected a string, got {source!r}")
    path, suffix = source, ""
    if " (" in source and source.endswith(")"):
        path, suffix = source[:source.index(" (")], source[source.index(" ("):]
    if not os.path.isabs(path):
        return source
    parts = path.split(os.sep)
    # The innermost data directory: the last ".../environments/..." or ".../experiments/...".
    for k in range(len(parts) - 2, 0, -1):
        if parts[k] in DATA_FOLDERS:
            return "/".join(parts[k:]) + suffix
    raise InputError(f"{where}: field 'problem_source': {source!r} is an absolute path outside "
                     "any btit data directory (no environments/ or experiments/ in it); "
                     "committed results name problems relative to the repository")


def relative_command(command, where):
    """A command line with each absolute path under a btit data directory made relative to it
    ("btit_theorem1 --worlds /opt/btit/share/btit/environments/worlds" -> "... --worlds
    environments/worlds"); other words unchanged."""
    if not isinstance(command, str):
        raise InputError(f"{where}: field 'command': expected a string, got {command!r}")
    words = []
    for word in command.split(" "):
        if os.path.isabs(word) and any(part in DATA_FOLDERS for part in word.split(os.sep)[1:]):
            word = relative_source(word, where)
        words.append(word)
    return " ".join(words)


def experiment_names(root):
    names = {}
    for directory in report.experiment_directories(root):
        descriptor = read_json(os.path.join(directory, "descriptor.json"))
        name = descriptor.get("name") if isinstance(descriptor, dict) else None
        if not isinstance(name, str) or not name:
            raise InputError(f"{directory}/descriptor.json: field 'name': expected a string")
        names[name] = directory
    return names


def unfinished(directory):
    """What makes the experiment in directory unfinished: the differences between its trial
    records and its own descriptor.json (an empty list when it is finished)."""
    path = os.path.join(directory, "descriptor.json")
    descriptor = read_json(path)  # an object: experiment_names read its name
    for field, kind, what in (("trials", int, "an integer"), ("planners", list, "a list")):
        value = descriptor.get(field)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise InputError(f"{path}: field '{field}': expected {what}, got {value!r}")
    try:
        return conformance.record_differences(descriptor, directory)
    except trial_records.TrialsError as error:
        raise InputError(str(error)) from None


def assembled_study(study, adopted, kept, where):
    """INTO/study.json for INTO holding `adopted` from a study described by `study` and `kept`
    from before (both sorted lists of names)."""
    if not isinstance(study, dict):
        raise InputError(f"{where}: expected an object")
    commit = study.get("commit")
    if not kept:
        return dict(study)
    if not isinstance(commit, str) or not commit:
        raise InputError(f"{where}: field 'commit': the study adopted in part must name one "
                         f"build (got {commit!r}): the kept experiments are marked stale "
                         "against it")
    tag = study.get("tag")
    own = study.get("how") or ""
    how = (f"assembled: {len(adopted)} experiments ({', '.join(adopted)}) from the study of "
           f"{tag or commit}, the other {len(kept)} ({', '.join(kept)}) kept from the committed "
           f"results before it (provenance marks them against {commit}; each machine.json "
           f"notes how it was run). The adopted study: {own}")
    document = {key: study[key] for key in ("machine", "machines", "quick") if key in study}
    document.update({"commit": None, "tag": None, "reference": commit, "how": how,
                     "assembled": {"from": {"commit": commit, "tag": tag,
                                            "runs": study.get("runs", [])},
                                   "adopted": adopted, "kept": kept}})
    return document


def write_json(path, document):
    with open(path + ".tmp", "w") as stream:
        json.dump(document, stream, indent=1, sort_keys=True)
        stream.write("\n")
    os.replace(path + ".tmp", path)


def staged_experiment(directory, name, staging):
    """The committed form of one experiment, written under staging/NAME."""
    target = os.path.join(staging, name)
    os.makedirs(target)
    descriptor_path = os.path.join(directory, "descriptor.json")
    descriptor = read_json(descriptor_path)
    if "problem_source" in descriptor:
        descriptor["problem_source"] = relative_source(descriptor["problem_source"],
                                                       descriptor_path)
    with open(os.path.join(target, "descriptor.json"), "w") as stream:
        json.dump(descriptor, stream, indent=2, sort_keys=True)
        stream.write("\n")
    for file in COPIED[1:]:
        if os.path.exists(os.path.join(directory, file)):
            shutil.copy2(os.path.join(directory, file), target)
    plain = os.path.join(directory, "trials.jsonl")
    packed = os.path.join(directory, "trials.jsonl.gz")
    out = os.path.join(target, "trials.jsonl.gz")
    if os.path.exists(plain):  # the newest form of the trials (a resumed run writes it)
        with open(plain, "rb") as source, open(out, "wb") as raw:
            with gzip.GzipFile(filename="", mode="wb", compresslevel=9, fileobj=raw,
                               mtime=0) as sink:
                shutil.copyfileobj(source, sink)
    elif os.path.exists(packed):
        shutil.copy2(packed, out)
    else:
        raise InputError(f"{directory}: no trials.jsonl or trials.jsonl.gz")


def commit_study(study_root, into):
    adopted = experiment_names(study_root)
    if not adopted:
        raise InputError(f"{study_root}: no experiment directories")
    for name, directory in sorted(adopted.items()):
        found = unfinished(directory)
        if found:
            raise InputError(f"{directory}: experiment {name!r} is not finished ("
                             + "; ".join(found) + "): run it to its end (resume it, or "
                             "scripts/slurm.sh submit again and let its merge run), or move it "
                             "out of the study; nothing was committed")
    existing = experiment_names(into) if os.path.isdir(into) else {}
    kept = sorted(set(existing) - set(adopted))
    study_path = os.path.join(study_root, "study.json")
    if not os.path.exists(study_path):
        raise InputError(f"{study_path}: missing (scripts/reproduce.sh writes it)")
    study = assembled_study(read_json(study_path), sorted(adopted), kept, study_path)
    theorem1 = None
    theorem1_path = os.path.join(study_root, "theorem1.json")
    if os.path.exists(theorem1_path):
        theorem1 = read_json(theorem1_path)
        if isinstance(theorem1, dict) and "command" in theorem1:
            theorem1["command"] = relative_command(theorem1["command"], theorem1_path)
    # Everything is staged first: a refused input leaves INTO as it was.
    os.makedirs(into, exist_ok=True)
    staging = tempfile.mkdtemp(prefix=".commit-", dir=into)
    try:
        for name, directory in adopted.items():
            staged_experiment(directory, name, staging)
        for name in adopted:
            old = existing.get(name, os.path.join(into, name))
            if os.path.exists(old):
                shutil.rmtree(old)
            os.replace(os.path.join(staging, name), os.path.join(into, name))
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    write_json(os.path.join(into, "study.json"), study)
    if theorem1 is not None:
        write_json(os.path.join(into, "theorem1.json"), theorem1)
    return sorted(adopted), kept


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("study", help="the study's results root")
    parser.add_argument("--into", required=True, help="the committed results (paper/results)")
    args = parser.parse_args(argv)
    try:
        adopted, kept = commit_study(args.study, args.into)
    except InputError as error:
        print(f"{PROG}: {error}", file=sys.stderr)
        return 2
    print(f"{PROG}: {len(adopted)} experiments adopted into {args.into}"
          + (f", {len(kept)} kept (assembled study)" if kept else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
