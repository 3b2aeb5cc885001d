#!/usr/bin/env -S /usr/bin/python3
"""Compare one study with another, claim by claim: what held, what changed, by how much.

Usage:
    /usr/bin/python3 analysis/replicate.py NEW [--against paper/results] [-o NEW/REPLICATION.md]
        [--exploratory] [--confidence 0.95]

NEW and --against (OLD, default paper/results, the committed study) are results roots as
analysis/report.py reads them. The output is one Markdown section (report.py --replication
quotes it):

- for each claim of the paper and each headline hypothesis measured in both, both values with
  their intervals and both verdicts (report.py's rules), and whether the verdict held;
- the verdicts that changed, with what differs between the two experiments where the records
  say it (trial counts, budget and other descriptor fields, builds, --jobs);
- for each configuration in both: the ratio of median initial-solution times new / old with a
  percentile bootstrap interval (report.py's), and where the two hold trials with the same
  seeds (the same descriptor: a trial's seed is a function of the base seed, the label and the
  trial index), the median of the per-seed ratios of first-solution times, new / old, with
  PDT's order-statistic interval (an unsolved trial counts as infinite; a pair unsolved in
  both is left out). Run on the same descriptor at --jobs 2 against --jobs 1, this is the
  paired effect of two trials at once against one.

A study is exploratory when its study.json says `"quick": true` (scripts/reproduce.sh --quick)
or with --exploratory: the section is headed so, and says that its verdicts are no test.
Exit status 2 on bad input, naming the file and the field; the output is written only when
everything was read.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import conformance  # noqa: E402
import plot_results  # noqa: E402
import report  # noqa: E402
import summarize  # noqa: E402

PROG = "replicate.py"
INF = float("inf")


def first_time(trial):
    first = trial.get("first_solution") or {}
    if trial.get("status") == "solved" and first.get("time") is not None:
        return first["time"]
    return INF


def paired_ratios(old, new, label):
    """Per-seed ratios new / old of first-solution times of label: (ratios, pairs with the same
    (trial, seed), pairs left out because neither solved)."""
    by_trial = {(t.get("trial"), t.get("seed")): t for t in old if t["label"] == label
                and t.get("seed") is not None}
    ratios, pairs, neither = [], 0, 0
    for t in new:
        if t["label"] != label or t.get("seed") is None:
            continue
        match = by_trial.get((t.get("trial"), t.get("seed")))
        if match is None:
            continue
        pairs += 1
        a, b = first_time(t), first_time(match)
        if math.isinf(a) and math.isinf(b):
            neither += 1
            continue
        ratios.append(INF if b == 0 or math.isinf(a) else a / b)
    return ratios, pairs, neither


def what_differs(old_entry, new_entry):
    """What the records say differs between two runs of one experiment (besides the code)."""
    _, old_descriptor, old_trials, _, _ = old_entry
    _, new_descriptor, new_trials, _, _ = new_entry
    parts = []
    old_counts, new_counts = report.counts_by_label(old_trials), report.counts_by_label(new_trials)
    old_n, new_n = sorted(set(old_counts.values())), sorted(set(new_counts.values()))
    if old_n != new_n:
        parts.append("trials " + "/".join(map(str, old_n)) + " -> " + "/".join(map(str, new_n)))
    for line in conformance.differences(old_descriptor, new_descriptor):
        if line.startswith("trials:") or line.startswith("name:"):
            continue
        parts.append(line.replace("described", "old").replace("recorded", "new"))
    old_builds, new_builds = report.record_builds(old_trials), report.record_builds(new_trials)
    if set(old_builds) != set(new_builds):
        parts.append("builds " + ", ".join(old_builds) + " -> " + ", ".join(new_builds))
    old_jobs, new_jobs = report.jobs_of(old_trials), report.jobs_of(new_trials)
    if set(old_jobs) != set(new_jobs):
        parts.append("--jobs " + "/".join(map(str, sorted(old_jobs))) + " -> "
                     + "/".join(map(str, sorted(new_jobs))))
    return parts


def verdict_rows(old, new, confidence):
    """[(text, experiment, old value, old verdict, new value, new verdict)] of every claim and
    headline hypothesis measured in either study."""
    rows = []
    for name in report.CLAIMS:
        results = {}
        for key, study in (("old", old), ("new", new)):
            if name in study:
                results[key] = report.claim_results(name, study[name][2], confidence)
        if not results:
            continue
        count = len(report.CLAIMS[name])
        for k in range(count):
            o = results.get("old", [None] * count)[k]
            n = results.get("new", [None] * count)[k]
            text = (o or n).text
            rows.append((text, name, o.measured if o else "-",
                         o.verdict() if o else "not measured", n.measured if n else "-",
                         n.verdict() if n else "not measured"))
    for lab in report.HEADLINE:
        old_h = {r.h["text"]: r for r in report.hypothesis_results(old, confidence, lab)}
        new_h = {r.h["text"]: r for r in report.hypothesis_results(new, confidence, lab)}
        for h in report.HYPOTHESES:
            if h["lab"] != lab or (h["text"] not in old_h and h["text"] not in new_h):
                continue
            o, n = old_h.get(h["text"]), new_h.get(h["text"])

            def value(r):
                return "-" if r is None else r.shown(r.gap if h["side"] == "world" else r.effect)

            rows.append((f"{report.HEADLINE[lab]['short']} hypothesis: {h['text']}",
                         h["experiment"], value(o), o.verdict() if o else "not measured",
                         value(n), n.verdict() if n else "not measured"))
    return rows


NO_VERDICT = ("too few trials", "not measured", "not comparable")


def has_verdict(verdict):
    return not verdict.startswith(NO_VERDICT)


def configuration_lines(old, new, confidence):
    pct = f"{100 * confidence:g}%"
    lines = [f"| experiment | configuration | trials old / new | initial time old, ms "
             f"| new, ms | new / old ({pct}, bootstrap) | per seed new / old ({pct}; pairs) |",
             "|---|---|---|---|---|---|---|"]
    for name in sorted(set(old) & set(new)):
        old_trials, new_trials = old[name][2], new[name][2]
        old_rows = report.rows_by_label(old_trials, confidence)
        new_rows = report.rows_by_label(new_trials, confidence)
        for label in [l for l in new_rows if l in old_rows]:
            new_times = report.initial_times(new_trials, label)
            old_times = report.initial_times(old_trials, label)
            whole = report.median_ratio_interval(new_times, old_times, confidence)
            ratios, pairs, neither = paired_ratios(old_trials, new_trials, label)
            if not pairs:
                paired = "no trials with the same seeds"
            elif not ratios:
                paired = f"neither solved ({pairs} pairs)"
            else:
                paired = (report.fmt_triple(summarize.median_interval(ratios, confidence),
                                            confidence, ratio=True)
                          + f" ({len(ratios)}" + (f"; {neither} unsolved in both left out"
                                                  if neither else "") + ")")
            lines.append(f"| `{name}` | {label} | {old_rows[label]['trials']} / "
                         f"{new_rows[label]['trials']} "
                         f"| {report.fmt_triple(old_rows[label]['initial_time'], confidence, 1, 1e3)} "
                         f"| {report.fmt_triple(new_rows[label]['initial_time'], confidence, 1, 1e3)} "
                         f"| {report.shown_interval(whole, report.why_no_interval(new_times, old_times))} "
                         f"| {paired} |")
    return lines


def plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def describe_study(root, study, experiments):
    builds = {}
    for _, _, trials, _, _ in experiments.values():
        for build, count in report.record_builds(trials).items():
            builds[build] = builds.get(build, 0) + count
    text = f"`{root}`: {plural(len(experiments), 'experiment')}"
    if builds:
        text += f", {plural(len(builds), 'build')} (" + ", ".join(f"`{b}`" for b in builds) + ")"
    if study and study.get("commit"):
        text += f"; the study's commit `{study['commit']}`" + (f" (tag `{study['tag']}`)"
                                                               if study.get("tag") else "")
    if study and study.get("how"):
        text += f"; {study['how']}"
    return text


def replication(new_root, old_root, confidence, exploratory=False, old_name=None,
                new_name=None):
    """The replication section; old_name and new_name are how it names old_root and new_root
    (default: their paths; a committed section names no path outside the repository)."""
    new, old = report.read_results(new_root), report.read_results(old_root)
    new_study = report.read_study(new_root)[0]
    old_study = report.read_study(old_root)[0]
    exploratory = exploratory or bool(new_study and new_study.get("quick"))
    old_name = old_name or old_root
    new_name = new_name or new_root
    rows = verdict_rows(old, new, confidence)
    out = [f"## Replication: `{new_name}` against `{old_name}`"
           + (" (exploratory)" if exploratory else ""), "",
           f"<!-- Generated by analysis/replicate.py from {new_name} and {old_name}; do not edit "
           "by hand -->", "",
           "New: " + describe_study(new_name, new_study, new) + ".",
           "Old: " + describe_study(old_name, old_study, old) + ".", ""]
    if exploratory:
        out += ["Exploratory: the new study is a quick one (a few short trials per "
                "configuration). It shows that the whole study runs from this commit and "
                "where its numbers land, not whether the old study's verdicts hold: the rules "
                f"give no verdict below {report.MIN_TRIALS} trials per configuration.", ""]
    comparable = [r for r in rows if has_verdict(r[3]) and has_verdict(r[5])]
    held = [r for r in comparable if r[3] == r[5]]
    changed = [r for r in comparable if r[3] != r[5]]
    lost = [r for r in rows if has_verdict(r[3]) and not has_verdict(r[5])]
    gained = [r for r in rows if not has_verdict(r[3]) and has_verdict(r[5])]
    out += [f"Of {len(rows)} claims and hypotheses, {len(comparable)} have a verdict in both "
            f"studies: {len(held)} held, {len(changed)} changed; {len(lost)} have a verdict in "
            f"the old study only, {len(gained)} in the new one only.", "",
            "| claim or hypothesis | experiment | old | old verdict | new | new verdict "
            "| held |", "|---|---|---|---|---|---|---|"]
    for text, name, old_value, old_verdict, new_value, new_verdict in rows:
        mark = ("yes" if old_verdict == new_verdict else "**no**") if (
            has_verdict(old_verdict) and has_verdict(new_verdict)) else "-"
        out.append(f"| {text} | `{name}` | {old_value} | {old_verdict} | {new_value} "
                   f"| {new_verdict} | {mark} |")
    out += ["", "### Verdicts that changed", ""]
    if changed:
        out += ["What differs is what the two experiments' records show (besides the code, "
                "\"Provenance\"); why a verdict moved beyond that is for the text of the study "
                "to say.", "",
                "| claim or hypothesis | old verdict | new verdict | what differs |",
                "|---|---|---|---|"]
        for text, name, _, old_verdict, _, new_verdict in changed:
            differs = (what_differs(old[name], new[name]) if name in old and name in new
                       else ["measured in one study only"])
            out.append(f"| {text} | {old_verdict} | {new_verdict} | "
                       + ("; ".join(differs) or "nothing the records show") + " |")
    else:
        out.append("None" + (" (of the verdicts both studies give)." if comparable else
                             ": no verdict is given by both studies."))
    out += ["", "### Configurations, new against old", "",
            "The ratio of median initial-solution times, new over old (below 1: the new study's "
            "are sooner), over all trials, and the median of the per-seed ratios where the two "
            "studies ran the same trials (same label, trial index and seed).", ""]
    out += configuration_lines(old, new, confidence)
    only_old, only_new = sorted(set(old) - set(new)), sorted(set(new) - set(old))
    if only_old or only_new:
        out += [""]
        if only_old:
            out.append("In the old study only: " + ", ".join(f"`{n}`" for n in only_old) + ".")
        if only_new:
            out.append("In the new study only: " + ", ".join(f"`{n}`" for n in only_new) + ".")
    setups = [(n, what_differs(old[n], new[n])) for n in sorted(set(old) & set(new))]
    setups = [(n, d) for n, d in setups if d]
    if setups:
        out += ["", "What differs between the two runs of each experiment (from the records):",
                ""] + [f"- `{n}`: " + "; ".join(d) for n, d in setups]
    return "\n".join(out) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", help="the new study's results root")
    parser.add_argument("--against", default="paper/results",
                        help="the old study's results root (paper/results)")
    parser.add_argument("-o", "--out", help="output file (default: standard output)")
    parser.add_argument("--against-name", help="how the output names the old study (default: "
                        "its path; e.g. 'paper/results at 1a2b3c4' for a copy of a commit's)")
    parser.add_argument("--name", help="how the output names the new study (default: its "
                        "path; e.g. 'the study of v0.3.0' when the section is committed)")
    parser.add_argument("--exploratory", action="store_true",
                        help="head the comparison as exploratory (a quick study is anyway)")
    parser.add_argument("--confidence", type=float, default=0.95, help="interval level (0.95)")
    args = parser.parse_args(argv)
    if not 0.0 < args.confidence < 1.0:
        print(f"{PROG}: error: --confidence: must be in (0, 1), got {args.confidence}",
              file=sys.stderr)
        return 2
    try:
        text = replication(args.results, args.against, args.confidence, args.exploratory,
                           args.against_name, args.name)
    except (report.InputError, plot_results.InputError) as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    if not args.out:
        sys.stdout.write(text)
        return 0
    try:
        report.write_output(args.out, text, [args.results])
    except report.InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
