#!/usr/bin/env -S /usr/bin/python3
"""Write btit's reproduction report from committed raw results and nothing else.

Usage:
    /usr/bin/python3 analysis/report.py RESULTS_ROOT -o paper/README.md [--figures DIR]
        [--theorem1 FILE.json] [--bench FILE.md] [--setup FILE.md] [--descriptors DIR]
        [--confidence 0.95]

RESULTS_ROOT holds one directory per experiment, as `btit run` writes them (descriptor.json,
trials.jsonl or trials.jsonl.gz, version.json) plus an optional machine.json ({"cpu": ...,
"cores": ..., "memory": ..., "note": ...}). Experiments are told apart by their descriptor's
`name`:

- `paper-dir`, `paper-lq`: the paper's two experiments. Each claim of the paper (CLAIMS below)
  is set beside the measured value with its interval and a verdict (VERDICTS);
- any other experiment (ablations, hypotheses): a table of its configurations with success,
  median initial time and cost and final cost, each with its interval, and the ratio of median
  initial times against the experiment's first configuration (the reference: the paper's
  setting in every ablation descriptor), and against ABIT*'s when the experiment has it, with
  a bootstrap interval; and, for btit's planners, the median work until the first solution.

Statistics: summarize.py (PDT's median interval, Clopper-Pearson); unsolved trials count as
infinite time and cost. The ratio of two median initial-solution times r = m(A) / m(B) gets a
percentile bootstrap interval: both samples are resampled with replacement (B = 4000 times,
numpy's default_rng(20240601), so the report is reproducible to the byte), the ratio of the
resampled medians is taken each time (infinite medians give inf or 0), and the interval is
the (alpha/2, 1 - alpha/2) quantiles of those ratios.

Figures (PNG and SVG, with --figures): median cost and success rate over time on a log grid
per experiment (plot_results.py). The Theorem 1 table comes from `btit_theorem1 --json`
output (--theorem1), the microbenchmark summary from the benchmark report (--bench; its
section "## Summary", or else "## Targets", is quoted). --setup inserts a hand-written text (how the setup differs
from the paper's; prose only) after the introduction; --descriptors lists every experiment
descriptor under DIR whose results are not (yet) under RESULTS_ROOT, so the report says what it
does not cover. Exit status 2 on bad input, naming the file and the field; the output is
written only when everything was read.
"""

import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_results  # noqa: E402
import summarize  # noqa: E402

PROG = "report.py"
INF = float("inf")
BOOTSTRAP_SAMPLES = 4000
BOOTSTRAP_SEED = 20240601

# The paper's claims (Experimental Results). kind: "speedup" = median initial time of `other`
# over BTIT*'s (the paper's "x times faster"); "success" = success rate of `label`;
# "fails" = `label` solves (almost) no trial; "final_cost" = BTIT*'s median final cost below
# every other non-lazy batch planner's.
CLAIMS = {
    "paper-dir": [
        {"kind": "speedup", "label": "BTIT*", "other": "ABIT*", "paper": 3.6,
         "text": "DI: BTIT* reaches a first solution 3.6x sooner than ABIT*"},
        {"kind": "speedup", "label": "BTIT*", "other": "BIT*", "paper": 8.1,
         "text": "DI: BTIT* reaches a first solution 8.1x sooner than BIT*"},
        {"kind": "success", "label": "EIT*", "paper": 0.89, "text": "DI: EIT* succeeds in 89%"},
        {"kind": "success", "label": "AIT*", "paper": 0.70, "text": "DI: AIT* succeeds in 70%"},
        {"kind": "final_cost", "label": "BTIT*", "others": ["BIT*", "ABIT*"],
         "text": "DI: BTIT* converges to lower costs than BIT* and ABIT*"},
    ],
    "paper-lq": [
        {"kind": "speedup", "label": "BTIT*", "other": "ABIT*", "paper": 1.48,
         "text": "LQ: BTIT* reaches a first solution 1.48x sooner than ABIT*"},
        {"kind": "speedup", "label": "BTIT*", "other": "BIT*", "paper": 2.37,
         "text": "LQ: BTIT* reaches a first solution 2.37x sooner than BIT*"},
        {"kind": "fails", "label": "AIT*", "text": "LQ: AIT* fails"},
        {"kind": "fails", "label": "EIT*", "text": "LQ: EIT* fails"},
        {"kind": "final_cost", "label": "BTIT*", "others": ["BIT*", "ABIT*"],
         "text": "LQ: BTIT* converges to lower costs than BIT* and ABIT*"},
    ],
}

VERDICTS = """Verdicts: a ratio claim is *reproduced* when the paper's value lies inside the measured
ratio's interval and 1 does not, *exceeded* when the whole interval lies above it, *weaker* when
the interval lies between 1 and the paper's value, *contradicted* when the interval lies below 1
(the claimed winner is slower); *undecided* when the interval contains 1. A success
claim is *reproduced* when the paper's rate lies inside the Clopper-Pearson interval, *higher* or
*lower* otherwise; "fails" is *reproduced* when at most 10% of the trials solve. A convergence
claim is *reproduced* when BTIT*'s median final cost interval lies below every other planner's,
*not reproduced* when one of them lies below BTIT*'s, *undecided* when they overlap."""


class InputError(Exception):
    """Bad input; the message names the file and the field."""


# -- reading ----------------------------------------------------------------------------------


def read_experiment(directory):
    """(descriptor, trials, version, machine) of one results directory."""
    descriptor = read_json(os.path.join(directory, "descriptor.json"))
    if not isinstance(descriptor, dict) or not isinstance(descriptor.get("name"), str):
        raise InputError(f"{directory}/descriptor.json: field 'name': expected a string")
    plain = os.path.join(directory, "trials.jsonl")
    if os.path.exists(plain) == os.path.exists(plain + ".gz"):
        raise InputError(f"{directory}: expected exactly one of trials.jsonl and trials.jsonl.gz")
    trials, _ = plot_results.load([directory])  # validated, each with its "file:line"
    # In the runner's order (trial-major, the descriptor's configurations within a trial), not
    # in the order parallel trials finished: the first configuration is every table's reference.
    trials.sort(key=lambda t: t.get("ordinal", 0) if isinstance(t.get("ordinal"), int) else 0)
    version = optional_json(os.path.join(directory, "version.json"))
    machine = optional_json(os.path.join(directory, "machine.json"))
    return descriptor, trials, version, machine


def read_json(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return json.load(stream)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except json.JSONDecodeError as error:
        raise InputError(f"{path}: not JSON ({error})") from None


def optional_json(path):
    return read_json(path) if os.path.exists(path) else None


def read_results(root, figures=None):
    """{experiment name: (directory, descriptor, trials, version, machine)}, sorted by name.
    The figures directory, when it lies in root (a report written beside its results), is not
    an experiment."""
    if not os.path.isdir(root):
        raise InputError(f"{root}: no such results directory")
    experiments = {}
    for entry in sorted(os.listdir(root)):
        directory = os.path.join(root, entry)
        if not os.path.isdir(directory) or (
                figures and os.path.realpath(directory) == os.path.realpath(figures)):
            continue
        descriptor, trials, version, machine = read_experiment(directory)
        name = descriptor["name"]
        if name in experiments:
            raise InputError(f"experiment {name!r} twice: {experiments[name][0]} and {directory}")
        experiments[name] = (directory, descriptor, trials, version, machine)
    if not experiments:
        raise InputError(f"{root}: no experiment directories")
    return experiments


# -- statistics -------------------------------------------------------------------------------


def initial_times(trials, label):
    values = []
    for t in trials:
        if t["label"] != label:
            continue
        first = t.get("first_solution") or {}
        ok = t.get("status") == "solved" and first.get("time") is not None
        values.append(first["time"] if ok else INF)
    return values


def ratio(a, b):
    if math.isinf(a) and math.isinf(b):
        return math.nan
    if b == 0:
        return INF
    return a / b


def median_ratio_interval(numerator, denominator, confidence, seed=BOOTSTRAP_SEED):
    """(ratio of medians, lower, upper): percentile bootstrap over both samples."""
    import numpy as np

    def median(values):
        return summarize.median_interval(list(values), confidence)[0]

    point = ratio(median(numerator), median(denominator))
    rng = np.random.default_rng(seed)
    a, b = np.array(numerator, dtype=float), np.array(denominator, dtype=float)
    ia = rng.integers(0, len(a), size=(BOOTSTRAP_SAMPLES, len(a)))
    ib = rng.integers(0, len(b), size=(BOOTSTRAP_SAMPLES, len(b)))
    # PDT's median index ceil(0.5 (n - 1)) of each resample, as summarize.median_interval.
    ma = np.sort(a[ia], axis=1)[:, math.ceil(0.5 * (len(a) - 1))]
    mb = np.sort(b[ib], axis=1)[:, math.ceil(0.5 * (len(b) - 1))]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.where(np.isinf(ma) & np.isinf(mb), np.nan, ma / mb)
    ratios = ratios[~np.isnan(ratios)]
    if len(ratios) < BOOTSTRAP_SAMPLES / 2:
        return point, None, None
    alpha = 1.0 - confidence
    low, high = np.quantile(ratios, [alpha / 2, 1 - alpha / 2], method="inverted_cdf")
    return point, float(low), float(high)


def rows_by_label(trials, confidence):
    return {r["label"]: r for r in summarize.summarise(trials, confidence)}


# -- verdicts ---------------------------------------------------------------------------------


def speedup_verdict(paper, low, high):
    if low is None or high is None:
        return "undecided (too few solved trials)"
    if low <= paper <= high:
        return "reproduced" if low > 1.0 else "undecided"
    if low > paper:
        return "exceeded"
    if high < 1.0:
        return "contradicted"
    if low >= 1.0:
        return "weaker"
    return "undecided"


def claim_row(claim, trials, rows, confidence):
    """(claim text, paper value, measured text, verdict)."""
    kind = claim["kind"]
    label = claim["label"]
    if label not in rows:
        return claim["text"], paper_text(claim), f"no configuration {label!r}", "not measured"
    if kind == "speedup":
        other = claim["other"]
        if other not in rows:
            return claim["text"], paper_text(claim), f"no configuration {other!r}", "not measured"
        value, low, high = median_ratio_interval(initial_times(trials, other),
                                                 initial_times(trials, label), confidence)
        mine, theirs = rows[label]["initial_time"][0], rows[other]["initial_time"][0]
        measured = (f"{fmt_ratio(value)} [{fmt_ratio(low)}, {fmt_ratio(high)}] "
                    f"({fmt_ms(theirs)} vs {fmt_ms(mine)})")
        return claim["text"], paper_text(claim), measured, speedup_verdict(claim["paper"], low,
                                                                           high)
    row = rows[label]
    low, high = row["success_interval"]
    success = f"{100 * row['success']:.0f}% [{100 * low:.0f}, {100 * high:.0f}] of {row['trials']}"
    if kind == "success":
        paper = claim["paper"]
        verdict = "reproduced" if low <= paper <= high else ("higher" if low > paper else "lower")
        return claim["text"], paper_text(claim), success, verdict
    if kind == "fails":
        verdict = "reproduced" if row["success"] <= 0.10 else "not reproduced"
        return claim["text"], paper_text(claim), success, verdict
    if kind == "final_cost":
        mine = row["final_cost"]
        parts, verdicts = [f"{label} {fmt_triple(mine)}"], []
        for other in claim["others"]:
            if other not in rows:
                continue
            theirs = rows[other]["final_cost"]
            parts.append(f"{other} {fmt_triple(theirs)}")
            if None in mine or None in theirs:
                verdicts.append("undecided")
            elif mine[2] < theirs[1]:
                verdicts.append("reproduced")
            elif theirs[2] < mine[1]:
                verdicts.append("not reproduced")
            else:
                verdicts.append("undecided")
        verdict = ("not reproduced" if "not reproduced" in verdicts
                   else "undecided" if "undecided" in verdicts or not verdicts else "reproduced")
        return claim["text"], paper_text(claim), "; ".join(parts), verdict
    raise InputError(f"claim kind {kind!r} unknown")


def paper_text(claim):
    kind = claim["kind"]
    if kind == "speedup":
        return f"{claim['paper']:g}x"
    if kind == "success":
        return f"{100 * claim['paper']:.0f}%"
    if kind == "fails":
        return "fails"
    return "lower"


# -- formatting -------------------------------------------------------------------------------


def fmt(value, digits=2, scale=1.0):
    if value is None:
        return "?"
    if math.isinf(value):
        return "inf"
    if math.isnan(value):
        return "n/a"
    return f"{value * scale:.{digits}f}"


def fmt_ms(value):
    return "inf" if value is None or math.isinf(value) else f"{value * 1e3:.1f} ms"


def fmt_ratio(value):
    return fmt(value, 2) + ("x" if value is not None and math.isfinite(value) else "")


def fmt_triple(triple, digits=2, scale=1.0):
    median, low, high = triple
    return (f"{fmt(median, digits, scale)} [{fmt(low, digits, scale)}, "
            f"{fmt(high, digits, scale)}]")


# The planner every ablation of the paper is measured against besides its own reference: the
# paper's headline is BTIT*'s first-solution time against ABIT*'s.
RIVAL = "ABIT*"


def configuration_table(trials, confidence):
    rows = summarize.summarise(trials, confidence)
    reference = rows[0]["label"]
    labels = [r["label"] for r in rows]
    rival = RIVAL if RIVAL in labels and RIVAL != reference else None
    pct = f"{100 * confidence:g}%"
    header = (f"| configuration | trials | success ({pct}) | initial time, ms | initial cost "
              f"| final cost | initial time vs `{reference}` ({pct}, bootstrap) |")
    rule = "|---|---|---|---|---|---|---|"
    if rival:
        header += f" vs `{rival}` |"
        rule += "---|"
    lines = [header, rule]
    base = initial_times(trials, reference)

    def versus(label, against, times):
        if label == against:
            return "reference"
        value, lo, hi = median_ratio_interval(initial_times(trials, label), times, confidence)
        return f"{fmt_ratio(value)} [{fmt_ratio(lo)}, {fmt_ratio(hi)}]"

    rival_times = initial_times(trials, rival) if rival else None
    for r in rows:
        low, high = r["success_interval"]
        line = (f"| {r['label']} | {r['trials']} | {100 * r['success']:.0f}% [{100 * low:.0f}, "
                f"{100 * high:.0f}] | {fmt_triple(r['initial_time'], 1, 1e3)} "
                f"| {fmt_triple(r['initial_cost'])} | {fmt_triple(r['final_cost'])} "
                f"| {versus(r['label'], reference, base)} |")
        if rival:
            line += f" {versus(r['label'], rival, rival_times)} |"
        lines.append(line)
    return lines


# Progress properties of btit's planners that say where the time to a first solution goes
# (BTIT*: algorithms/planners/BTITstar.cpp); OMPL's planners record none of them.
EFFORT = [("first solution batches", "batches"), ("first solution samples", "samples"),
          ("first solution collision checks", "edge checks"),
          ("first solution steering evaluations", "steering evaluations"),
          ("first solution expansions", "expansions")]
# The first EFFORT_REQUIRED properties every BTIT* record has; "first solution expansions" came
# later (results measured before it show "-").
EFFORT_REQUIRED = 4


def effort_lines(trials):
    """Median work until the first solution, per configuration that records it."""
    labels = list(dict.fromkeys(t["label"] for t in trials))
    lines = []
    for label in labels:
        solved = [t for t in trials if t["label"] == label and t.get("status") == "solved"
                  and isinstance(t.get("progress"), dict)
                  and all(isinstance(t["progress"].get(key), (int, float))
                          for key, _ in EFFORT[:EFFORT_REQUIRED])]
        if not solved:
            continue
        cells = []
        for key, _ in EFFORT:
            if not all(isinstance(t["progress"].get(key), (int, float)) for t in solved):
                cells.append("-")  # recorded by later versions of btit only
                continue
            values = sorted(t["progress"][key] for t in solved)
            middle = len(values) // 2
            median = values[middle] if len(values) % 2 else 0.5 * (values[middle - 1] + values[middle])
            cells.append(f"{median:.0f}")
        lines.append(f"| {label} | {len(solved)} | " + " | ".join(cells) + " |")
    if not lines:
        return []
    return (["Work until the first solution (medians over the solved trials; progress properties "
             "of the trial records):", "",
             "| configuration | solved | " + " | ".join(name for _, name in EFFORT) + " |",
             "|---|---|" + "---|" * len(EFFORT)] + lines)


def setup_lines(name, directory, descriptor, trials, version, machine):
    labels = list(dict.fromkeys(t["label"] for t in trials))
    counts = {label: sum(t["label"] == label for t in trials) for label in labels}
    problem = descriptor.get("problem_source") or "inline problem"
    lines = [f"Results: `{directory}` ({len(trials)} trials: "
             + ", ".join(f"{label} {counts[label]}" for label in labels) + f"); problem "
             f"`{problem}`, {descriptor.get('time', '?')} s per trial."]
    if version:
        lines.append(f"btit {version.get('btit', '?')} (git {version.get('git_describe_build', '?')}),"
                     f" host {version.get('host', '?')}, run started {version.get('created', '?')}.")
    if machine:
        lines.append(machine_line(machine))
    return lines


def machine_line(machine):
    """machine.json in one sentence: its top-level facts (a hand-written note too); for a
    merge of shards (`btit merge`), each machine with the trials it ran; the runs' --jobs."""
    facts = {k: v for k, v in machine.items() if k not in ("runs", "machines", "merged", "mixed")}
    text = "Machine: " + ", ".join(f"{k} {v}" for k, v in facts.items()).rstrip(".") + "."
    machines = machine.get("machines")
    if isinstance(machines, list) and machines:
        text += (" Mixed CPU models (merged with --allow-mixed)." if machine.get("mixed") else "")
        text += " Ran on " + "; ".join(
            f"{m.get('host', '?')} ({m.get('cpu', '?')}, {m.get('cores', '?')} cores): "
            f"{m.get('trials', '?')} trials" for m in machines if isinstance(m, dict)) + "."
    runs = [r for r in machine.get("runs") or [] if isinstance(r, dict)]
    if runs:
        jobs = sorted({r.get("jobs") for r in runs if isinstance(r.get("jobs"), int)})
        text += (f" {len(runs)} run{'s' if len(runs) > 1 else ''}"
                 + (f", --jobs {', '.join(map(str, jobs))}" if jobs else "") + ".")
    return text


def figure_lines(name, trials, figures, confidence, relative):
    if figures is None:
        return []
    os.makedirs(figures, exist_ok=True)
    series = plot_results.analyse(trials, confidence, None, None,
                                  lambda limit: plot_results.log_grid(1e-3, limit, 40))
    known = list(dict.fromkeys(t["label"] for t in trials))
    colours = plot_results.colours_of(series, known)
    outputs = [os.path.join(figures, f"{name}.{ext}") for ext in ("png", "svg")]
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "btit"  # identical SVG ids from run to run
    matplotlib.rcParams["svg.fonttype"] = "none"
    plot_results.plot(series, colours, [(o, o) for o in outputs], confidence, True, None, name)
    return [f"![{name}: median cost and success rate over time]({relative}/{name}.png) "
            f"([SVG]({relative}/{name}.svg))"]


def theorem1_lines(path):
    data = read_json(path)
    if not isinstance(data, dict) or not isinstance(data.get("tables"), list):
        raise InputError(f"{path}: field 'tables': expected a list")
    lines = [f"From `{path}` (`btit_theorem1 --json`, {data.get('command', '')})."]
    for table in data["tables"]:
        if not isinstance(table, dict) or not isinstance(table.get("rows"), list):
            raise InputError(f"{path}: field 'tables[].rows': expected a list")
        lines += ["", f"**{table.get('title', '')}**", "",
                  "| policy | solved | % above optimum | median gap | worst gap |", "|---|---|---|---|---|"]
        for row in table["rows"]:
            lines.append(f"| {row.get('policy')} | {row.get('solved')} | "
                         f"{fmt(row.get('above_percent'), 1)} | {row.get('median_gap', '-')} | "
                         f"{row.get('worst_gap', '-')} |")
    return lines


def bench_lines(path):
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    # The benchmark report's summary is its table of targets (analysis/bench_report.py).
    start = text.find("## Summary")
    if start < 0:
        start = text.find("## Targets")
    if start < 0:
        raise InputError(f"{path}: no section '## Summary' or '## Targets' to quote")
    end = text.find("\n## ", start + 1)
    body = text[start:end if end > 0 else len(text)].splitlines()[1:]
    return [f"From `{path}`:", ""] + [line for line in body]


def setup_text(path):
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read().strip()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    return text.splitlines()


# The folders of experiments/ that make up the study (scripts/reproduce.sh runs these; the
# others, e.g. budgets/ and geometric/, are benchmarks of their own).
STUDY = ("paper", "headline", "components", "ablations", "baselines")


def missing_lines(descriptors, experiments):
    """Descriptors of the study's folders under `descriptors` with no results directory."""
    if not os.path.isdir(descriptors):
        raise InputError(f"{descriptors}: no such descriptors directory")
    missing = []
    for group in STUDY:
        folder = os.path.join(descriptors, group)
        if not os.path.isdir(folder):
            continue
        for entry in sorted(os.listdir(folder)):
            path = os.path.join(folder, entry)
            if not entry.endswith(".json"):
                continue
            data = read_json(path)
            if not isinstance(data, dict) or "planners" not in data or "name" not in data:
                continue  # not an experiment descriptor (e.g. benchmark settings)
            if data["name"] not in experiments:
                missing.append(f"`{path}` (`{data['name']}`)")
    if not missing:
        return []
    return ["## Not yet in the committed results", "",
            f"{len(missing)} experiment descriptors have no results here yet; "
            "`scripts/reproduce.sh --only REGEX` runs them:", ""] + [f"- {m}" for m in missing]


def with_blank(lines):
    return lines + [""] if lines else []


# -- the report -------------------------------------------------------------------------------


# The world-family hypothesis of the headline (experiments/headline/enclosure_*.json): one DI lab
# per start/goal door width, from no enclosure to 0.6 m.
FAMILY_PREFIX = "headline-enclosure-"


def family_key(name):
    """Sort key of an enclosure experiment: no enclosure first, then doors from wide to narrow."""
    suffix = name[len(FAMILY_PREFIX):]
    return (0, 0.0) if suffix == "open" else (1, -float(suffix) if suffix.isdigit() else 0.0)


def family_lines(experiments, confidence):
    """The ABIT*/BTIT* and BIT*/BTIT* ratios of median initial times on each enclosure world."""
    names = sorted((n for n in experiments if n.startswith(FAMILY_PREFIX)), key=family_key)
    if not names:
        return []
    pct = f"{100 * confidence:g}%"
    lines = ["## The headline against the world: enclosures around start and goal", "",
             "The paper's lab has start and goal enclosures; `lab_dir`'s start is open. One DI "
             "lab per door width (experiments/headline/, environments/worlds/enclosure_di_*), "
             "the rest of the world fixed. \"x times faster\" is the other planner's median "
             f"initial-solution time over BTIT*'s ({pct} percentile bootstrap of the ratio of "
             "medians); the paper reports 3.6x for ABIT* and 8.1x for BIT* on its lab.", "",
             f"| world | door | trials | BTIT* initial time, ms | ABIT* initial time, ms "
             f"| ABIT* / BTIT* ({pct}) | BIT* / BTIT* ({pct}) |",
             "|---|---|---|---|---|---|---|"]
    for name in names:
        _, _, trials, _, _ = experiments[name]
        rows = rows_by_label(trials, confidence)
        if "BTIT*" not in rows:
            continue
        suffix = name[len(FAMILY_PREFIX):]
        door = "none" if suffix == "open" else (f"{int(suffix) / 100:.2f} m" if suffix.isdigit()
                                                else suffix)
        btit = initial_times(trials, "BTIT*")

        def faster(label):
            if label not in rows:
                return "-"
            value, lo, hi = median_ratio_interval(initial_times(trials, label), btit, confidence)
            return f"{fmt_ratio(value)} [{fmt_ratio(lo)}, {fmt_ratio(hi)}]"

        abit = fmt_triple(rows["ABIT*"]["initial_time"], 1, 1e3) if "ABIT*" in rows else "-"
        lines.append(f"| `{name}` | {door} | {rows['BTIT*']['trials']} "
                     f"| {fmt_triple(rows['BTIT*']['initial_time'], 1, 1e3)} | {abit} "
                     f"| {faster('ABIT*')} | {faster('BIT*')} |")
    return lines


# The headline hypotheses (issue 12, item 2): why BTIT*'s first solutions are not as much sooner
# than ABIT*'s as the paper says (3.6x on the DI lab, 1.48x on the quadrotor lab). Each names
# its lab, the experiment that tests it and the two configurations whose median initial times it
# compares: `variant` (the hypothesis) against `reference`, on the BTIT* side ("btit": the
# paper's BTIT* may have run like the variant) or on the ABIT* side ("rival": the paper's ABIT*
# may have run like the variant), or a whole world ("world": every planner in it, BTIT* against
# ABIT*).
def _component_hypotheses(lab):
    return [
        {"lab": lab, "text": "lazy instead of eager edge checks",
         "experiment": f"ablation-edge-evaluation-{lab}", "side": "btit",
         "variant": "BTIT* edge_evaluation=lazy", "reference": "BTIT* edge_evaluation=eager"},
        {"lab": lab, "text": "trees restarted at every batch instead of persistent",
         "experiment": f"ablation-tree-reuse-{lab}", "side": "btit",
         "variant": "BTIT* tree_reuse=restart", "reference": "BTIT* tree_reuse=persist"},
        {"lab": lab, "text": "the authors' smaller r-disc radius (the 2 inside the root)",
         "experiment": f"headline-reference-radius-{lab}", "side": "btit",
         "variant": "BTIT* radius=reference", "reference": "BTIT*"},
        {"lab": lab, "text": "ABIT* at OMPL's defaults (k-nearest, 100 per batch, rewire factor 1.1)",
         "experiment": f"headline-baseline-settings-{lab}", "side": "rival",
         "variant": "ABIT* OMPL defaults", "reference": "ABIT*"},
        {"lab": lab, "text": "ABIT* at 100 samples per batch",
         "experiment": f"headline-baseline-settings-{lab}", "side": "rival",
         "variant": "ABIT* 100 per batch", "reference": "ABIT*"},
        {"lab": lab, "text": "only positions checked along edges (the authors' code)",
         "experiment": f"headline-position-only-{lab}", "side": "world"},
    ]


HYPOTHESES = _component_hypotheses("dir") + [
    {"lab": "dir", "text": "start and goal enclosed (0.8 m doors)",
     "experiment": "headline-enclosure-080", "side": "world"},
    {"lab": "dir", "text": "start and goal enclosed (0.6 m doors)",
     "experiment": "headline-enclosure-060", "side": "world"},
] + _component_hypotheses("lq")
# Per lab: the paper's ABIT* / BTIT*, the claims experiment, and how the report names the lab.
HEADLINE = {
    "dir": {"speedup": 3.6, "claims": "paper-dir", "world": "`lab_dir`", "short": "DI",
            "heading": "## The headline hypotheses"},
    "lq": {"speedup": 1.48, "claims": "paper-lq", "world": "`lab_lq`", "short": "quadrotor",
           "heading": "## The quadrotor headline hypotheses"},
}


def effect_verdict(side, low, high):
    """What the variant's effect on its own side says about the gap."""
    if low is None or high is None:
        return "undecided (too few solved trials)"
    sooner, later = high < 1.0, low > 1.0
    if side == "btit":
        return ("BTIT* sooner: in the paper's direction" if sooner else
                "BTIT* later: against it" if later else "no measurable effect")
    return ("ABIT* later: in the paper's direction" if later else
            "ABIT* sooner: against it" if sooner else "no measurable effect")


def gap_verdict(low, high, paper=HEADLINE["dir"]["speedup"]):
    """What ABIT* / BTIT* under the hypothesis says, against the paper's value."""
    if low is None or high is None:
        return "undecided"
    if low <= paper <= high:
        return (f"reproduces {paper:g}x" if low > 1.0 else
                f"undecided: consistent with {paper:g}x and with no difference")
    if low > 1.0:
        return "BTIT* sooner, less than the paper" if high < paper else "BTIT* sooner"
    if high < 1.0:
        return "ABIT* sooner"
    return "no measurable difference"


def hypothesis_results(experiments, confidence, lab="dir"):
    """(hypothesis, trials per configuration, effect, gap, verdict, helps) per hypothesis of lab
    whose experiment is in the results; effect and gap are (ratio, low, high) or None; helps
    says whether the data put the hypothesis in the paper's direction."""
    paper = HEADLINE[lab]["speedup"]
    results = []
    for h in HYPOTHESES:
        if h["lab"] != lab or h["experiment"] not in experiments:
            continue
        trials = experiments[h["experiment"]][2]
        labels = set(t["label"] for t in trials)

        def interval(numerator, denominator):
            if numerator not in labels or denominator not in labels:
                return None
            return median_ratio_interval(initial_times(trials, numerator),
                                         initial_times(trials, denominator), confidence)

        if h["side"] == "world":
            effect = None
            gap = interval("ABIT*", "BTIT*")
            verdict = gap_verdict(*gap[1:], paper) if gap else "not measured"
            helps = gap is not None and gap[1] is not None and gap[1] > 1.0
        else:
            if h["variant"] not in labels or h["reference"] not in labels:
                continue
            effect = interval(h["variant"], h["reference"])
            btit = h["variant"] if h["side"] == "btit" else "BTIT*"
            rival = h["variant"] if h["side"] == "rival" else "ABIT*"
            gap = interval(rival, btit)
            verdict = effect_verdict(h["side"], *effect[1:])
            helps = "paper's direction" in verdict
            if gap:
                verdict += "; " + gap_verdict(*gap[1:], paper)
        n = min(sum(1 for t in trials if t["label"] == label) for label in labels)
        results.append((h, n, effect, gap, verdict, helps))
    return results


def shown_interval(triple):
    if triple is None:
        return "-"
    value, low, high = triple
    return f"{fmt_ratio(value)} [{fmt_ratio(low)}, {fmt_ratio(high)}]"


def hypothesis_lines(experiments, confidence, lab="dir"):
    """One row per headline hypothesis of lab whose experiment is in the results."""
    pct = f"{100 * confidence:g}%"
    where = HEADLINE[lab]
    rows = []
    for h, n, effect, gap, verdict, _ in hypothesis_results(experiments, confidence, lab):
        effect_text = ("the whole world" if h["side"] == "world" else
                       f"`{h['variant']}` / `{h['reference']}`: {shown_interval(effect)}")
        rows.append(f"| {h['text']} | `{h['experiment']}` ({n}) | {effect_text} "
                    f"| {shown_interval(gap)} | {verdict} |")
    if not rows:
        return []
    return ([where["heading"], "",
             f"Why BTIT*'s first solutions on {where['world']} are not {where['speedup']:g}x "
             "sooner than ABIT*'s: one experiment per hypothesis. \"effect\" is the hypothesis' "
             "configuration over the paper's, as a ratio of median initial-solution times "
             "(below 1: sooner); \"ABIT* / BTIT*\" is the gap with the hypothesis applied (the "
             f"paper: {where['speedup']:g}x; `{where['claims']}` above for btit's own). "
             "Intervals: " + pct + " percentile bootstrap of the ratio of medians (the trials "
             "per configuration in brackets after the experiment).", "",
             f"| hypothesis | experiment (trials) | effect ({pct}) | ABIT* / BTIT* ({pct}) "
             "| verdict |",
             "|---|---|---|---|---|"] + rows)


def pointer_lines(experiments, confidence, lab="dir"):
    """Below a lab's claims: which hypotheses the data point to, from the hypotheses' verdicts."""
    results = hypothesis_results(experiments, confidence, lab)
    if not results:
        return []
    where = HEADLINE[lab]
    helping = [h["text"] for h, _, _, _, _, helps in results if helps]
    others = [h["text"] for h, _, _, _, _, helps in results if not helps]
    heading = where["heading"].lstrip("# ")
    text = (f"Where the {where['short']} first-solution ratios differ from the paper's, the "
            "data point to "
            + ("; ".join(helping) if helping else "none of the hypotheses measured so far")
            + (" (in the paper's direction), and not to " + "; ".join(others) if others else "")
            + f" (\"{heading[0].upper() + heading[1:]}\" below).")
    return [text]


def failure_pointer_lines(name, rows):
    """Below a lab's claims: the "fails" claims that did not reproduce, with what the setups say;
    rows are rows_by_label of the claims experiment."""
    solving = [f"{claim['label']} {100 * rows[claim['label']]['success']:.0f}%"
               for claim in CLAIMS.get(name, [])
               if claim["kind"] == "fails" and claim["label"] in rows
               and rows[claim["label"]]["success"] > 0.10]
    if not solving:
        return []
    return ["Where the paper has planners fail, btit's solve (" + ", ".join(solving)
            + " of the trials); no experiment here isolates why. The setups differ in three "
            "ways that bear on it (\"What differs from the paper's setup\" above): every "
            "planner draws the quadrotor's samples from the same rest-biased mixture, AIT* runs "
            "on the symmetric steering heuristic, and EIT* is btit's own implementation of the "
            "algorithm."]


def report(root, figures, relative, theorem1, bench, confidence, setup=None, descriptors=None):
    experiments = read_results(root, figures)
    out = ["# paper — the reproduction report", "",
           "<!-- Generated by analysis/report.py from the committed results; do not edit by hand:",
           f"     /usr/bin/python3 analysis/report.py {root} -o paper/README.md"
           # The figures folder as seen from the repository, whatever path produced it (the
           # report is regenerated into a scratch folder by tests/analysis/test_paper_report.py).
           + (f" --figures {os.path.normpath(os.path.join('paper', relative))}" if figures else "")
           + (f" --theorem1 {theorem1}" if theorem1 else "")
           + (f" --bench {bench}" if bench else "")
           + (f" --setup {setup}" if setup else "")
           + (f" --descriptors {descriptors}" if descriptors else "") + " -->", "",
           "Each claim of the BTIT* paper beside what btit measured, and every ablation, computed "
           "from the raw trial records under "
           f"`{root}`. Medians with {100 * confidence:g}% intervals (PDT's order statistics), "
           "success with Clopper-Pearson intervals, unsolved trials counted as infinite.", ""]
    if setup:
        out += setup_text(setup) + [""]
    for name in ("paper-dir", "paper-lq"):
        if name not in experiments:
            continue
        directory, descriptor, trials, version, machine = experiments[name]
        rows = rows_by_label(trials, confidence)
        out += [f"## Claims: `{name}`", ""]
        out += setup_lines(name, directory, descriptor, trials, version, machine) + [""]
        out += ["| claim | paper | btit | verdict |", "|---|---|---|---|"]
        for claim in CLAIMS[name]:
            text, paper, measured, verdict = claim_row(claim, trials, rows, confidence)
            out.append(f"| {text} | {paper} | {measured} | {verdict} |")
        lab = name[len("paper-"):]
        pointers = pointer_lines(experiments, confidence, lab)
        failures = failure_pointer_lines(name, rows)
        pointers += ([""] if pointers and failures else []) + failures
        out += ([""] + pointers) if pointers else []
        out += [""] + configuration_table(trials, confidence) + [""]
        out += with_blank(figure_lines(name, trials, figures, confidence, relative))
    out += [VERDICTS, ""]
    for lab in HEADLINE:
        out += with_blank(hypothesis_lines(experiments, confidence, lab))
    out += with_blank(family_lines(experiments, confidence))
    others = [n for n in experiments if n not in CLAIMS]
    if others:
        out += ["## Ablations and hypotheses", "",
                "Each table's first configuration is the reference (the paper's setting); the "
                "last column is the ratio of median initial-solution times, configuration over "
                "reference (below 1: sooner).", ""]
    for name in others:
        directory, descriptor, trials, version, machine = experiments[name]
        out += [f"### `{name}`", ""]
        out += setup_lines(name, directory, descriptor, trials, version, machine) + [""]
        out += configuration_table(trials, confidence) + [""]
        out += with_blank(effort_lines(trials))
        out += with_blank(figure_lines(name, trials, figures, confidence, relative))
    if theorem1:
        out += ["## Theorem 1", ""] + theorem1_lines(theorem1) + [""]
    if bench:
        out += ["## Microbenchmarks", ""] + bench_lines(bench) + [""]
    if descriptors:
        out += with_blank(missing_lines(descriptors, experiments))
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", help="directory of experiment results directories")
    parser.add_argument("-o", "--out", required=True, help="the report (Markdown)")
    parser.add_argument("--figures", help="write figures (PNG and SVG) into this directory")
    parser.add_argument("--theorem1", help="btit_theorem1 --json output to tabulate")
    parser.add_argument("--bench", help="benchmark report whose '## Summary' is quoted")
    parser.add_argument("--setup", help="hand-written prose inserted after the introduction")
    parser.add_argument("--descriptors", help="list the descriptors under this folder that have "
                        "no results")
    parser.add_argument("--confidence", type=float, default=0.95, help="interval level (0.95)")
    args = parser.parse_args(argv)
    if not 0.0 < args.confidence < 1.0:
        print(f"{PROG}: error: --confidence: must be in (0, 1), got {args.confidence}",
              file=sys.stderr)
        return 2
    relative = None
    if args.figures:
        relative = os.path.relpath(args.figures, os.path.dirname(os.path.abspath(args.out)))
    try:
        text = report(args.results, args.figures, relative, args.theorem1, args.bench,
                      args.confidence, args.setup, args.descriptors)
    except (InputError, plot_results.InputError) as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    temporary = args.out + ".tmp"
    with open(temporary, "w", encoding="utf-8") as stream:
        stream.write(text)
    os.replace(temporary, args.out)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
