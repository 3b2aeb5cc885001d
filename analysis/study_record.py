#!/usr/bin/env -S /usr/bin/python3
"""study.json of a results root: which build made its trials and how they were run
(scripts/reproduce.sh writes it; analysis/report.py shows it as the report's provenance).

Usage:
    /usr/bin/python3 analysis/study_record.py OUT --phase start|finish|adopt|refresh
        [--command TEXT] [--jobs N] [--quick]

- `commit` is the one build every trial record names (null when they name several: a study
  resumed with another build), `tag` the tag at it (`git describe --tags --exact-match`),
  `builds` each build with its number of trials.
- Phases: `start` and `finish` of a run of scripts/reproduce.sh (appended to `runs`), or
  `adopt` for trials run some other way (shards on a cluster): then `how` is made from the runs
  the experiments' machine.json files record (how many, their --jobs, how many were Slurm array
  tasks). `refresh` is `adopt` unless study.json records runs of its own or is assembled
  (analysis/commit_study.py's), which it leaves as they are: scripts/reproduce.sh
  --report-only calls it, so an adopted study says what its results hold now, not what they
  held when the first experiment was adopted.
- `machine`: the top-level facts `btit run` wrote into each experiment's machine.json (host,
  cpu, cores, memory, system), when they are the same for all; `machines` lists each once.

Exit status 0, or 2 on bad input (naming the file and the field).
"""

import argparse
import datetime
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import provenance  # noqa: E402
import report  # noqa: E402

PROG = "study_record.py"
InputError = report.InputError
read_json = report.read_json
MACHINE_FACTS = ("host", "cpu", "cores", "memory", "system")


def git_tag(commit):
    """The tag at a build's commit, or None (not tagged, not in this clone, no git)."""
    try:
        result = subprocess.run(["git", "describe", "--tags", "--exact-match",
                                 provenance.parse_describe(commit)[0]],
                                capture_output=True, text=True)
    except OSError:
        return None
    if result.returncode != 0:
        return None
    return result.stdout.strip() or None


def machine_files(out):
    """[(path, machine.json's object)] of the experiments under out that have one."""
    found = []
    for directory in report.experiment_directories(out):
        path = os.path.join(directory, "machine.json")
        if os.path.exists(path):
            machine = read_json(path)
            if not isinstance(machine, dict):
                raise InputError(f"{path}: expected an object")
            found.append((path, machine))
    return found


def adopted_how(machines):
    """How trials run outside scripts/reproduce.sh were run, from the runs machine.json records."""
    total, slurm, jobs = 0, 0, set()
    for path, machine in machines:
        runs = machine.get("runs", [])
        if not isinstance(runs, list):
            raise InputError(f"{path}: field 'runs': expected a list, got {runs!r}")
        for run in runs:
            if not isinstance(run, dict):
                raise InputError(f"{path}: field 'runs': expected objects, got {run!r}")
            total += 1
            slurm += 1 if run.get("slurm") else 0
            jobs.add(run.get("jobs"))
    shown = ", ".join(f"--jobs {j}" for j in sorted(jobs, key=str))
    return (f"trials run outside scripts/reproduce.sh: {total} runs of btit run"
            + (f" ({shown})" if shown else "")
            + (f", {slurm} of them Slurm array tasks (scripts/slurm.sh, one CPU per task)"
               if slurm else "")
            + "; each experiment's machine.json records its runs")


def update(out, phase, command=None, jobs=None, quick=False, now=None, tag_of=git_tag):
    """Writes OUT/study.json for phase; returns the document (or the unchanged one when
    `refresh` leaves it)."""
    if phase not in ("start", "finish", "adopt", "refresh"):
        raise InputError(f"--phase: expected start, finish, adopt or refresh, got {phase!r}")
    path = os.path.join(out, "study.json")
    study = read_json(path) if os.path.exists(path) else {}
    if not isinstance(study, dict):
        raise InputError(f"{path}: expected an object")
    runs = study.get("runs", [])
    if not isinstance(runs, list):
        raise InputError(f"{path}: field 'runs': expected a list, got {runs!r}")
    if phase == "refresh":
        if runs or study.get("assembled"):
            return study
        phase = "adopt"
    now = now or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    if phase == "start":
        runs.append({"command": command, "jobs": jobs, "started": now})
    elif phase == "finish":
        if not runs:
            raise InputError(f"{path}: field 'runs': no run to finish")
        runs[-1]["finished"] = now
    builds = {}
    for counts in provenance.experiment_builds(out).values():
        for build, n in counts.items():
            builds[build] = builds.get(build, 0) + (n or 0)
    commit = next(iter(builds)) if len(builds) == 1 else None
    tag = tag_of(commit) if commit and not commit.endswith("-dirty") else None
    machines_found = machine_files(out)
    how = "; ".join(f"{r['command']} (--jobs {r['jobs']}, {r['started']} to "
                    f"{r.get('finished', '?')})" for r in runs) or (
        adopted_how(machines_found) if phase == "adopt" else study.get("how"))
    machines = []
    for _, machine in machines_found:
        facts = {k: v for k, v in machine.items() if k in MACHINE_FACTS}
        if facts and facts not in machines:
            machines.append(facts)
    study.update({"commit": commit, "tag": tag, "builds": builds, "quick": quick, "runs": runs,
                  "how": how, "machine": machines[0] if len(machines) == 1 else None,
                  "machines": machines})
    if runs:
        study.setdefault("started", runs[0]["started"])
        study["finished"] = runs[-1].get("finished")
    with open(path + ".tmp", "w") as stream:
        json.dump(study, stream, indent=1, sort_keys=True)
        stream.write("\n")
    os.replace(path + ".tmp", path)
    return study


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("out", help="the study's results root")
    parser.add_argument("--phase", required=True)
    parser.add_argument("--command", default=None, help="the run's command line (start)")
    parser.add_argument("--jobs", type=int, default=None, help="the run's --jobs (start)")
    parser.add_argument("--quick", action="store_true", help="a quick study")
    args = parser.parse_args(argv)
    try:
        update(args.out, args.phase, args.command, args.jobs, args.quick)
    except InputError as error:
        print(f"{PROG}: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
