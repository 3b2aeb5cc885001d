#!/usr/bin/env -S /usr/bin/python3
"""Write btit's reproduction report from raw results and nothing else.

Usage:
    /usr/bin/python3 analysis/report.py RESULTS_ROOT -o REPORT.md [--figures DIR]
        [--theorem1 FILE.json] [--bench FILE.md] [--setup FILE.md] [--descriptors DIR]
        [--replication FILE.md] [--concurrency FILE.md] [--confidence 0.95]

RESULTS_ROOT holds one directory per experiment, as `btit run` writes them (descriptor.json,
trials.jsonl or trials.jsonl.gz, version.json) plus an optional machine.json ({"cpu": ...,
"cores": ..., "memory": ..., "note": ...}), and at its top optionally study.json (how the
study was run: scripts/reproduce.sh writes it), provenance.json (analysis/provenance.py: which
experiments are stale against the study's commit) and conformance.json
(analysis/conformance.py: which experiments are not what their descriptor describes).
Experiments are told apart by their descriptor's `name`:

- `paper-dir`, `paper-lq`: the paper's two experiments. Each claim of the paper (CLAIMS below)
  is set beside the measured value with its interval and a verdict (VERDICTS);
- the headline hypotheses (HYPOTHESES): why BTIT*'s first solutions are not as much sooner
  than ABIT*'s as the paper says, one table per lab;
- any other experiment (ablations, hypotheses): a table of its configurations with success,
  median initial time and cost and final cost, each with its interval, and the ratio of median
  initial times against the experiment's first configuration (the reference: the paper's
  setting in every ablation descriptor), and against ABIT*'s when the experiment has it, with
  a bootstrap interval; and, for btit's planners, the median work until the first solution.

The report opens with a scoreboard (the claims by verdict) and one provenance section (the
study's commit, tag, machine and how it was run; each experiment's builds, stale or current,
as described or not; each distinct note on how experiments were run, once).

Statistics: summarize.py (PDT's median interval, Clopper-Pearson); unsolved trials count as
infinite time and cost. The ratio of two medians r = m(A) / m(B) gets a percentile bootstrap
interval: both samples are resampled with replacement (B = 4000 times, numpy's
default_rng(20240601), so the report is reproducible to the byte), the ratio of the resampled
medians is taken each time (infinite medians give inf or 0), and the interval is the
(alpha/2, 1 - alpha/2) quantiles of those ratios; its p-value against a ratio of 1 is
2 min(P(r <= 1), P(r >= 1)) over the same resamples, so the interval at level 1 - a excludes 1
exactly when p < a. Within each table of claims or hypotheses, Holm's step-down procedure
adjusts the level of every interval a verdict reads (HOLM below), and the verdict reads the
adjusted interval.

Figures (PNG and SVG, with --figures): median cost and success rate over time on a log grid
per experiment (plot_results.py). The Theorem 1 table comes from `btit_theorem1 --json`
output (--theorem1), the microbenchmark summary from the benchmark report (--bench; its
section "## Summary", or else "## Targets", is quoted). --setup inserts a hand-written text
(how the setup differs from the paper's; prose only) after the provenance; --descriptors lists
every experiment descriptor under DIR whose results are not under RESULTS_ROOT, so the report
says what it does not cover; --replication quotes a comparison of this study with another
(analysis/replicate.py), --concurrency the paired effect of two trials at once against one
(analysis/concurrency.py). Exit status 2 on bad input, naming the file and the field; the output
is written only when everything was read.
"""

import argparse
import json
import math
import os
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import family_claims  # noqa: E402
import families as family_studies  # noqa: E402  (the world-family studies, analysis/families.py)
import plot_results  # noqa: E402
import summarize  # noqa: E402
import trial_records  # noqa: E402

PROG = "report.py"
INF = float("inf")
BOOTSTRAP_SAMPLES = 4000
BOOTSTRAP_SEED = 20240601
# No verdict on fewer trials than this per configuration: a percentile bootstrap of a median
# needs a few tens of values before its coverage is near the stated level.
MIN_TRIALS = 30
# The study's folders of experiments/ (scripts/reproduce.sh runs these; the others, e.g.
# budgets/ and geometric/, are benchmarks of their own).
STUDY = ("paper", "headline", "components", "ablations", "baselines")

# The paper's claims (Experimental Results). kind: "speedup" = median initial time of `other`
# over BTIT*'s (the paper's "x times faster"); "success" = success rate of `label`;
# "fails" = `label` solves (almost) no trial; "final_cost" = BTIT*'s median final cost below
# every other non-lazy batch planner's. `differs` names the items of "What differs from the
# paper's setup" (paper/setup.md, bold bullet titles) that make a claim not comparable: the
# planner measured is not the paper's.
CLAIMS = {
    "paper-dir": [
        {"kind": "speedup", "label": "BTIT*", "other": "ABIT*", "paper": 3.6,
         "text": "DI: BTIT* reaches a first solution 3.6x sooner than ABIT*"},
        {"kind": "speedup", "label": "BTIT*", "other": "BIT*", "paper": 8.1,
         "text": "DI: BTIT* reaches a first solution 8.1x sooner than BIT*"},
        {"kind": "success", "label": "EIT*", "paper": 0.89, "text": "DI: EIT* succeeds in 89%",
         "differs": ["EIT*"]},
        {"kind": "success", "label": "AIT*", "paper": 0.70, "text": "DI: AIT* succeeds in 70%",
         "differs": ["AIT*'s heuristic"]},
        {"kind": "final_cost", "label": "BTIT*", "others": ["BIT*", "ABIT*"],
         "text": "DI: BTIT* converges to lower costs than BIT* and ABIT*"},
    ],
    "paper-lq": [
        {"kind": "speedup", "label": "BTIT*", "other": "ABIT*", "paper": 1.48,
         "text": "LQ: BTIT* reaches a first solution 1.48x sooner than ABIT*"},
        {"kind": "speedup", "label": "BTIT*", "other": "BIT*", "paper": 2.37,
         "text": "LQ: BTIT* reaches a first solution 2.37x sooner than BIT*"},
        {"kind": "fails", "label": "AIT*", "text": "LQ: AIT* fails",
         "differs": ["AIT*'s heuristic", "Quadrotor sampling"]},
        {"kind": "fails", "label": "EIT*", "text": "LQ: EIT* fails",
         "differs": ["EIT*", "Quadrotor sampling"]},
        {"kind": "final_cost", "label": "BTIT*", "others": ["BIT*", "ABIT*"],
         "text": "LQ: BTIT* converges to lower costs than BIT* and ABIT*"},
    ],
}
# What each item of "What differs from the paper's setup" changes, as a verdict states it.
DIFFERENCES = {
    "EIT*": "EIT* is btit's own implementation, not the authors'",
    "AIT*'s heuristic": "AIT* runs on btit's symmetric steering heuristic, not the paper's",
    "Quadrotor sampling": "every planner samples the quadrotor from a rest-biased mixture",
}
FAILS_AT_MOST = 0.10

VERDICTS = f"""Verdicts. No verdict is given when a configuration it reads has fewer than {MIN_TRIALS} trials
(*too few trials*), or when the setup differs from the paper's in a way "What differs from the
paper's setup" names for that planner (*not comparable*: the value is shown, the verdict
withheld); a hypothesis whose world or setting was chosen after its results were seen is
marked *exploratory*. Otherwise a verdict reads its interval after Holm's correction (HOLM):
a ratio claim is *reproduced* when the paper's value lies inside the measured ratio's interval
and 1 does not, *exceeded* when the whole interval lies above it, *weaker* when the interval
lies between 1 and the paper's value, *contradicted* when the interval lies below 1 (the
claimed winner is slower); *undecided* when the interval contains 1. A success claim is
*reproduced* when the paper's rate lies inside the Clopper-Pearson interval, *higher* or
*lower* otherwise; "fails" is *reproduced* when the whole interval lies at or below
{100 * FAILS_AT_MOST:.0f}%, *not reproduced* when it lies above, *undecided* otherwise. A
convergence claim is *reproduced* when the ratio of every other planner's median final cost over
BTIT*'s has its interval above 1, *not reproduced* when one lies below 1, *undecided*
otherwise."""

HOLM = """Holm's correction: in each table, every interval a verdict reads is a test of its null value
(a ratio of 1; the paper's rate for a success claim, {fails}% for "fails") with p-value p
(bootstrap or exact binomial, matching the interval). With the m p-values sorted, p(1) <= ...
<= p(m), the i-th is rejected while p(j) <= alpha / (m - j + 1) for every j <= i; its interval
is shown at level 1 - alpha / (m - i + 1), and every interval from the first one not rejected
on at the level of that one, so that an adjusted interval excludes its null value exactly when
Holm rejects it. The adjusted p-value is max over j <= i of min(1, (m - j + 1) p(j))."""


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
    """The JSON file at path as btit reads its inputs (trial_records.read_json: a regular file,
    opened without blocking, strict JSON); InputError naming it and what is wrong."""
    if not os.path.lexists(path):
        raise InputError(f"{path}: no such file")
    try:
        return trial_records.read_json(path, "cannot read the file", "not JSON")
    except trial_records.TrialsError as error:
        raise InputError(str(error)) from None


def read_text(path):
    """The text of path (a regular file), stripped; InputError naming it when it does not exist
    or cannot be read."""
    if not os.path.lexists(path):
        raise InputError(f"{path}: no such file")
    try:
        return trial_records.read_bytes(path).decode("utf-8").strip()
    except trial_records.TrialsError as error:
        raise InputError(str(error)) from None
    except UnicodeDecodeError as error:
        raise InputError(f"{path}: not UTF-8 ({error})") from None


def write_output(path, text, inputs=()):
    """Writes text to path atomically (trial_records.write_text: a temporary file renamed over
    it), refused when it would replace one of inputs or a file of a results directory among
    them, and prints the path."""
    try:
        trial_records.write_text(path, text, inputs, "-o")
    except trial_records.TrialsError as error:
        raise InputError(str(error)) from None
    print(path)


def optional_json(path):
    return read_json(path) if os.path.exists(path) else None


EXPERIMENT_FILES = ("descriptor.json", "trials.jsonl", "trials.jsonl.gz")


def experiment_directories(root, figures=None):
    """The experiment directories under root, sorted: every directory but the figures folder of
    a report written beside its results (`figures`, or else a folder named figures holding none
    of EXPERIMENT_FILES); any other folder is read as an experiment, and refused if it is none."""
    if not os.path.isdir(root):
        raise InputError(f"{root}: no such results directory")
    found = []
    for entry in sorted(os.listdir(root)):
        directory = os.path.join(root, entry)
        if not os.path.isdir(directory):
            continue
        if figures is not None:
            if os.path.realpath(directory) == os.path.realpath(figures):
                continue
        elif entry == "figures" and not any(os.path.exists(os.path.join(directory, f))
                                            for f in EXPERIMENT_FILES):
            continue
        found.append(directory)
    return found


def read_results(root, figures=None):
    """{experiment name: (directory, descriptor, trials, version, machine)}, sorted by name
    (experiment_directories: the figures folder is none)."""
    experiments = {}
    for directory in experiment_directories(root, figures):
        descriptor, trials, version, machine = read_experiment(directory)
        name = descriptor["name"]
        if name in experiments:
            raise InputError(f"experiment {name!r} twice: {experiments[name][0]} and {directory}")
        experiments[name] = (directory, descriptor, trials, version, machine)
    if not experiments:
        raise InputError(f"{root}: no experiment directories")
    return experiments


def read_study(root):
    """(study, provenance, conformance) documents at the top of root, each None when absent."""
    study = optional_json(os.path.join(root, "study.json"))
    provenance = optional_json(os.path.join(root, "provenance.json"))
    conformance = optional_json(os.path.join(root, "conformance.json"))
    for name, document, key in (("study.json", study, None),
                                ("provenance.json", provenance, "experiments"),
                                ("conformance.json", conformance, "experiments")):
        if document is None:
            continue
        if not isinstance(document, dict) or (key and not isinstance(document.get(key), dict)):
            raise InputError(f"{root}/{name}: field '{key or '.'}': expected an object")
    return study, provenance, conformance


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


def final_costs(trials, label):
    values = []
    for t in trials:
        if t["label"] != label:
            continue
        ok = t.get("status") == "solved" and t.get("final_cost") is not None
        values.append(t["final_cost"] if ok else INF)
    return values


def ratio(a, b):
    if math.isinf(a) and math.isinf(b):
        return math.nan
    if b == 0:
        return INF
    return a / b


# No bootstrap interval of a median from fewer values than the smallest n whose median has an
# order-statistic interval at 95% (summarize.smallest_n: 7): resampling 2 values says nothing.
BOOTSTRAP_MIN_N = 7


class Bootstrap:
    """The ratio of the medians of two samples and its percentile bootstrap distribution."""

    def __init__(self, numerator, denominator, seed=BOOTSTRAP_SEED):
        import numpy as np

        def median(values):
            ordered = sorted(values)
            return ordered[math.ceil(0.5 * (len(ordered) - 1))]

        self.point = ratio(median(numerator), median(denominator))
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
        # Fewer than half the resamples with a defined ratio: no interval.
        self.ratios = ratios if len(ratios) >= BOOTSTRAP_SAMPLES / 2 else None
        self.why = None if self.ratios is not None else "too few solved trials"
        if min(len(a), len(b)) < BOOTSTRAP_MIN_N:
            self.ratios, self.why = None, f"n too small; n >= {BOOTSTRAP_MIN_N} gives one"

    def interval(self, level):
        import numpy as np

        if self.ratios is None:
            return None, None
        alpha = 1.0 - level
        low, high = np.quantile(self.ratios, [alpha / 2, 1 - alpha / 2], method="inverted_cdf")
        return float(low), float(high)

    def p_value(self, null=1.0):
        if self.ratios is None:
            return None
        below = float((self.ratios <= null).mean())
        above = float((self.ratios >= null).mean())
        return min(1.0, 2.0 * min(below, above))


def median_ratio_interval(numerator, denominator, confidence, seed=BOOTSTRAP_SEED):
    """(ratio of medians, lower, upper): percentile bootstrap over both samples; the bounds
    are None (with why_no_interval saying why) when there is no interval."""
    boot = Bootstrap(numerator, denominator, seed)
    return (boot.point,) + boot.interval(confidence)


def why_no_interval(numerator, denominator):
    """Why median_ratio_interval has no bounds for these samples (None when it has)."""
    if min(len(numerator), len(denominator)) < BOOTSTRAP_MIN_N:
        return f"n too small; n >= {BOOTSTRAP_MIN_N} gives one"
    return "too few solved trials"


class RatioTest:
    """A ratio of medians whose interval a verdict reads, tested against a ratio of 1."""

    def __init__(self, numerator, denominator):
        self.boot = Bootstrap(numerator, denominator)
        self.point = self.boot.point
        self.p = self.boot.p_value(1.0)
        self.level = None

    def interval(self, level):
        return self.boot.interval(level)


class RateTest:
    """A success rate with its Clopper-Pearson interval, tested against the rate `null` with
    the exact central p-value 2 min(P(X <= k), P(X >= k)) that the interval inverts."""

    def __init__(self, successes, n, null):
        from scipy.stats import binom

        self.successes, self.n, self.null = successes, n, null
        self.point = successes / n
        self.p = min(1.0, 2.0 * min(float(binom.cdf(successes, n, null)),
                                    float(binom.sf(successes - 1, n, null))))
        self.level = None

    def interval(self, level):
        return summarize.clopper_pearson(self.successes, self.n, level)


def holm(tests, confidence):
    """Sets each test's level (and p_adjusted) by Holm's step-down procedure (HOLM); tests
    without a p-value (no interval) are left out of the family and keep the plain level."""
    alpha = 1.0 - confidence
    family = [t for t in tests if t.p is not None]
    for t in tests:
        t.level, t.p_adjusted = confidence, None
    m = len(family)
    order = sorted(range(m), key=lambda k: family[k].p)
    stop = None
    running = 0.0
    for rank, k in enumerate(order):
        test = family[k]
        if stop is None and test.p > alpha / (m - rank):
            stop = rank
        test.level = 1.0 - alpha / (m - (rank if stop is None else stop))
        running = max(running, min(1.0, (m - rank) * test.p))
        test.p_adjusted = running
    return tests


def rows_by_label(trials, confidence):
    return {r["label"]: r for r in summarize.summarise(trials, confidence)}


def counts_by_label(trials):
    counts = {}
    for t in trials:
        counts[t["label"]] = counts.get(t["label"], 0) + 1
    return counts


def too_few(n):
    return f"too few trials (n = {n} < {MIN_TRIALS})"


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


def success_verdict(paper, low, high):
    return "reproduced" if low <= paper <= high else ("higher" if low > paper else "lower")


def fails_verdict(low, high):
    if high <= FAILS_AT_MOST:
        return "reproduced"
    return "not reproduced" if low > FAILS_AT_MOST else "undecided"


def cost_verdict(intervals):
    """BTIT*'s final cost lower than each other planner's: intervals of other / BTIT*."""
    verdicts = []
    for low, high in intervals:
        if low is None or high is None:
            verdicts.append("undecided")
        elif low > 1.0:
            verdicts.append("reproduced")
        elif high < 1.0:
            verdicts.append("not reproduced")
        else:
            verdicts.append("undecided")
    if "not reproduced" in verdicts:
        return "not reproduced"
    return "undecided" if "undecided" in verdicts or not verdicts else "reproduced"


def not_comparable(names):
    return "not comparable (" + "; ".join(DIFFERENCES[n] for n in names) + ")"


class ClaimResult:
    """One claim of the paper measured: the text, the paper's value, the measurement, the tests
    its verdict reads (Holm-adjusted by the claims table) and the verdict."""

    def __init__(self, claim, trials, rows, confidence):
        self.claim, self.text, self.paper = claim, claim["text"], paper_text(claim)
        self.confidence = confidence
        self.tests, self.withheld = [], None
        kind, label = claim["kind"], claim["label"]
        labels = [label] + ([claim["other"]] if kind == "speedup" else
                            claim.get("others", []) if kind == "final_cost" else [])
        missing = [x for x in labels if x not in rows]
        counts = counts_by_label(trials)
        self.n = min((counts.get(x, 0) for x in labels), default=0)
        if missing:
            self.measured = f"no configuration {missing[0]!r}"
            self.withheld = "not measured"
            return
        if kind == "speedup":
            other = claim["other"]
            self.tests = [RatioTest(initial_times(trials, other), initial_times(trials, label))]
            mine, theirs = rows[label]["initial_time"][0], rows[other]["initial_time"][0]
            self.measured = (f"{interval_text(self.tests[0], confidence)} "
                             f"({fmt_ms(theirs)} vs {fmt_ms(mine)})")
        elif kind in ("success", "fails"):
            row = rows[label]
            null = claim["paper"] if kind == "success" else FAILS_AT_MOST
            self.tests = [RateTest(row["solved"], row["trials"], null)]
            low, high = row["success_interval"]
            self.measured = (f"{100 * row['success']:.0f}% [{100 * low:.0f}, {100 * high:.0f}] "
                             f"of {row['trials']}")
        elif kind == "final_cost":
            mine = final_costs(trials, label)
            self.tests = [RatioTest(final_costs(trials, other), mine)
                          for other in claim["others"]]
            parts = [f"{label} {fmt_triple(rows[label]['final_cost'], confidence)}"]
            parts += [f"{other} {fmt_triple(rows[other]['final_cost'], confidence)}"
                      for other in claim["others"]]
            parts += [f"{other} / {label} {interval_text(t, confidence)}"
                      for other, t in zip(claim["others"], self.tests)]
            self.measured = "; ".join(parts)
        else:
            raise InputError(f"claim kind {kind!r} unknown")
        if claim.get("differs"):
            self.withheld = not_comparable(claim["differs"])
        elif self.n < MIN_TRIALS:
            self.withheld = too_few(self.n)

    def family(self):
        """The tests this claim adds to its table's Holm family (none when withheld)."""
        return [] if self.withheld else self.tests

    def verdict(self):
        if self.withheld:
            return self.withheld
        kind = self.claim["kind"]
        intervals = [t.interval(t.level) for t in self.tests]
        if kind == "speedup":
            return speedup_verdict(self.claim["paper"], *intervals[0])
        if kind == "success":
            return success_verdict(self.claim["paper"], *intervals[0])
        if kind == "fails":
            return fails_verdict(*intervals[0])
        return cost_verdict(intervals)

    def adjusted(self):
        """The Holm-adjusted intervals, as the claims table shows them."""
        if self.withheld:
            return "-"
        rate = self.claim["kind"] in ("success", "fails")
        parts = []
        for t in self.tests:
            low, high = t.interval(t.level)
            text = (f"[{100 * low:.0f}, {100 * high:.0f}]" if rate and low is not None else
                    f"[{fmt_ratio(low)}, {fmt_ratio(high)}]")
            parts.append(f"{text} at {fmt_level(t.level)}")
        return "; ".join(parts)


def claim_results(name, trials, confidence):
    """The claims of the paper experiment `name`, Holm-adjusted as one table."""
    rows = rows_by_label(trials, confidence)
    results = [ClaimResult(c, trials, rows, confidence) for c in CLAIMS[name]]
    holm([t for r in results for t in r.family()], confidence)
    return results


def paper_text(claim):
    kind = claim["kind"]
    if kind == "speedup":
        return f"{claim['paper']:g}x"
    if kind == "success":
        return f"{100 * claim['paper']:.0f}%"
    if kind == "fails":
        return "fails"
    return "lower"


def verdict_class(verdict):
    """The scoreboard's class of a verdict: its words before any parenthesis or colon."""
    for sep in (" (", ": ", "; "):
        verdict = verdict.split(sep)[0]
    return verdict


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


def fmt_level(level):
    return f"{100 * level:.4g}%"


def fmt_triple(triple, confidence, digits=2, scale=1.0, ratio=False):
    """A median with its interval, or with why it has none (summarize.too_small); ratio: as
    fmt_ratio formats it."""
    median, low, high = triple
    show = fmt_ratio if ratio else (lambda v: fmt(v, digits, scale))  # noqa: E731
    if median is not None and low is None and high is None:
        return f"{show(median)} ({summarize.too_small(confidence)})"
    return f"{show(median)} [{show(low)}, {show(high)}]"


def interval_text(test, confidence):
    """A ratio with its plain interval, or with why it has none."""
    return shown_interval((test.point,) + test.interval(confidence), test.boot.why)


def shown_interval(triple, why="too few solved trials"):
    """A ratio with its interval, or with `why` it has none."""
    if triple is None:
        return "-"
    value, low, high = triple
    if low is None:
        return f"{fmt_ratio(value)} (no interval: {why})"
    return f"{fmt_ratio(value)} [{fmt_ratio(low)}, {fmt_ratio(high)}]"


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
        mine = initial_times(trials, label)
        return shown_interval(median_ratio_interval(mine, times, confidence),
                              why_no_interval(mine, times))

    rival_times = initial_times(trials, rival) if rival else None
    for r in rows:
        low, high = r["success_interval"]
        line = (f"| {r['label']} | {r['trials']} | {100 * r['success']:.0f}% [{100 * low:.0f}, "
                f"{100 * high:.0f}] | {fmt_triple(r['initial_time'], confidence, 1, 1e3)} "
                f"| {fmt_triple(r['initial_cost'], confidence)} "
                f"| {fmt_triple(r['final_cost'], confidence)} "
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


# -- provenance -------------------------------------------------------------------------------


def record_builds(trials):
    """{build: trials} named by the records' btit_version ("0.2.0 (git X)" -> X)."""
    counts = {}
    for t in trials:
        version = t.get("btit_version")
        build = (version.split("(git ", 1)[1].rstrip(")") if isinstance(version, str)
                 and "(git " in version else None)
        if build is not None:
            counts[build] = counts.get(build, 0) + 1
    return counts


def jobs_of(trials):
    counts = {}
    for t in trials:
        if isinstance(t.get("jobs"), int):
            counts[t["jobs"]] = counts.get(t["jobs"], 0) + 1
    return counts


def marks(name, provenance, conformance):
    """(stale text or None, not-as-described text or None) of one experiment."""
    stale = described = None
    if provenance is not None:
        entry = provenance["experiments"].get(name)
        if entry is None:
            stale = "provenance not recorded"
        elif entry.get("status") != "current":
            stale = f"{entry.get('status')}: {entry.get('reason')}"
    if conformance is not None:
        entry = conformance["experiments"].get(name)
        if entry is None:
            described = "not checked against its descriptor"
        elif entry.get("differences"):
            described = "; ".join(entry["differences"])
    return stale, described


def machine_notes(experiments):
    """[(note, [experiment names])] of the distinct machine.json notes, in order of appearance."""
    notes = {}
    for name, (_, _, _, _, machine) in experiments.items():
        if isinstance(machine, dict) and machine.get("note"):
            notes.setdefault(machine["note"], []).append(name)
    return list(notes.items())


def machine_groups(experiments):
    """[(machine_line without the note, [experiment names])] of the distinct machines."""
    groups = {}
    for name, (_, _, _, _, machine) in experiments.items():
        if isinstance(machine, dict):
            line = machine_line({k: v for k, v in machine.items() if k != "note"})
            groups.setdefault(line, []).append(name)
    return list(groups.items())


def load_text(machine):
    """The 1-minute load averages at the start and end of the runs machine.json records."""
    runs = [r for r in (machine or {}).get("runs") or [] if isinstance(r, dict)]
    loads = [f"{r['load_start'][0]:.1f}-{r['load_end'][0]:.1f}" for r in runs
             if isinstance(r.get("load_start"), list) and isinstance(r.get("load_end"), list)
             and r["load_start"] and r["load_end"]]
    return ", ".join(loads) or "-"


def references(name, groups, notes):
    """"machine M, note N" of one experiment in the provenance section's lists."""
    found = [f"machine {k}" for k, (_, names) in enumerate(groups, 1) if name in names]
    found += [f"note {k}" for k, (_, names) in enumerate(notes, 1) if name in names]
    return ", ".join(found)


def provenance_lines(experiments, study, provenance, conformance):
    lines = ["## Provenance", ""]
    if study:
        commit = study.get("commit")
        lines.append("The study: " + (
            f"btit built from `{commit}`" if commit else "no single commit") + (
            f", tag `{study['tag']}`" if study.get("tag") else ", no tag") + ". " + (
            f"How it was run: {study['how']}" if study.get("how") else "").rstrip(".") + ".")
        for key, text in (("started", "Started"), ("finished", "finished")):
            if study.get(key):
                lines[-1] += f" {text} {study[key]}" + ("," if key == "started" else ".")
        lines[-1] = lines[-1].rstrip(",")
        machines = study.get("machines") or ([study["machine"]] if isinstance(
            study.get("machine"), dict) else [])
        for machine in machines:
            if isinstance(machine, dict):
                lines.append(machine_line(machine))
    else:
        lines.append("No study.json: how this study was run is not recorded.")
    lines.append("")
    if provenance:
        reference = provenance.get("reference", {})
        paths = ", ".join(f"`{p}`" for p in provenance.get("planning_paths", []))
        whose = ("the study's commit" if str(reference.get("from", "")).endswith("commit")
                 else "the commit the marks were computed against: the study has no single one")
        lines += ["An experiment is **stale** when a build that produced its trials differs from "
                  f"`{reference.get('build')}` ({whose}) in the code a planning run executes "
                  f"({paths}), or "
                  "was made from a modified tree (`-dirty`); analysis/provenance.py decides it "
                  "from git history. **Not as described**: the results differ from what the "
                  "experiment's committed descriptor describes (analysis/conformance.py).", ""]
    rows = []
    for name, (_, _, trials, _, machine) in experiments.items():
        builds = record_builds(trials)
        build_text = ", ".join(f"`{b}` ({n})" for b, n in builds.items()) or "not recorded"
        jobs = jobs_of(trials)
        jobs_text = ", ".join(f"{j} ({n})" if len(jobs) > 1 else f"{j}"
                              for j, n in sorted(jobs.items())) or "-"
        stale, described = marks(name, provenance, conformance)
        if stale:
            status, colon, reason = stale.partition(": ")
            stale_text = f"**{status}**{colon}{reason}"
        else:
            stale_text = "current" if provenance else "-"
        described_text = (f"**no**: {described}" if described else
                          "yes" if conformance else "-")
        rows.append(f"| `{name}` | {len(trials)} | {build_text} | {jobs_text} "
                    f"| {load_text(machine)} | {stale_text} | {described_text} |")
    stale_count = sum(1 for n in experiments if marks(n, provenance, conformance)[0])
    off_count = sum(1 for n in experiments if marks(n, provenance, conformance)[1])
    lines += [f"{len(experiments)} experiments: "
              + (f"{stale_count} stale or of unknown provenance, " if provenance else
                 "provenance not computed, ")
              + (f"{off_count} not as described." if conformance else
                 "not checked against their descriptors."), "",
              "| experiment | trials | builds (trials) | --jobs | load (1 min, start-end of each "
              "run) | provenance | as described |",
              "|---|---|---|---|---|---|---|"] + rows
    groups = machine_groups(experiments)
    if groups:
        lines += ["", "The machines (their machine.json, each once):", ""]
        for k, (line, names) in enumerate(groups, 1):
            lines.append(f"{k}. {line} ({', '.join(f'`{n}`' for n in names)})")
    notes = machine_notes(experiments)
    if notes:
        lines += ["", "How the experiments were run (their machine.json notes, each once):", ""]
        for k, (note, names) in enumerate(notes, 1):
            lines.append(f"{k}. {note} ({', '.join(f'`{n}`' for n in names)})")
    return lines


def setup_lines(name, directory, descriptor, trials, version, machine, provenance=None,
                conformance=None, groups=(), notes=()):
    counts = counts_by_label(trials)
    problem = descriptor.get("problem_source") or "inline problem"
    builds = record_builds(trials) or ({version.get("git_describe_build", "?"): len(trials)}
                                       if version else {})
    jobs = sorted(jobs_of(trials))
    text = (f"Results: `{directory}` ({len(trials)} trials: "
            + ", ".join(f"{label} {counts[label]}" for label in counts) + f"); problem "
            f"`{problem}`, {descriptor.get('time', '?')} s per trial; btit "
            + ", ".join(f"`{b}`" for b in builds) + (f", --jobs {'/'.join(map(str, jobs))}"
                                                     if jobs else ""))
    if version and version.get("created"):
        text += f", started {version['created']}"
    where = references(name, groups, notes)
    if where:
        text += f" (Provenance: {where})"
    stale, described = marks(name, provenance, conformance)
    text += "."
    if stale:
        status, _, reason = stale.partition(": ")
        text += f" **{status[0].upper() + status[1:]}**" + (f": {reason}." if reason else ".")
    if described:
        text += f" **Not as described**: {described}."
    return [text]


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


def quoted_section(path, headings):
    """The body of the first of `headings` found in the Markdown file at path."""
    text = read_text(path)
    for heading in headings:
        start = text.find(heading)
        if start >= 0:
            end = text.find("\n## ", start + 1)
            return text[start:end if end > 0 else len(text)].splitlines()[1:]
    raise InputError(f"{path}: no section " + " or ".join(f"'{h}'" for h in headings)
                     + " to quote")


def bench_lines(path):
    # The benchmark report's summary is its table of targets (analysis/bench_report.py).
    return [f"From `{path}`:", ""] + quoted_section(path, ("## Summary", "## Targets"))


def replication_lines(path, writer="analysis/replicate.py", heading="## "):
    """The section analysis/replicate.py (or writer) wrote, its heading included."""
    text = read_text(path)
    if not text.startswith(heading):
        raise InputError(f"{path}: expected a section written by {writer} "
                         f"(starting with '{heading}')")
    return text.splitlines() + ["", f"(Quoted from `{path}`.)"]


def setup_text(path):
    return read_text(path).splitlines()


def setup_items(path):
    """The bold titles of the bullets under "What differs from the paper's setup"."""
    items, inside = [], False
    for line in setup_text(path):
        if line.startswith("## "):
            inside = line.startswith("## What differs")
        elif inside and line.startswith("- **"):
            end = next((i for i in range(5, len(line) - 1)
                        if line[i:i + 2] == "**" and line[i - 1] != "\\"), None)
            if end is not None:  # the closing "**", not an escaped "\*" before it
                items.append(line[4:end].replace("\\", "").rstrip("."))
    return items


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
    return ["## Descriptors without results here", "",
            f"{len(missing)} experiment descriptors have no results here; "
            "`scripts/reproduce.sh --only REGEX` runs them:", ""] + [f"- {m}" for m in missing]


def with_blank(lines):
    return lines + [""] if lines else []


# -- the headline hypotheses ------------------------------------------------------------------


# The world-family hypothesis of the headline (experiments/headline/enclosure_*.json): one DI lab
# per start/goal door width, from no enclosure to 0.6 m.
FAMILY_PREFIX = "headline-enclosure-"
ENCLOSURES_PICKED = ("one of five enclosure worlds, picked after their results were seen; "
                     "the declared test is the `doors` family")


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
    lines = ["## The headline against the world: enclosures around start and goal (exploratory)",
             "",
             "The paper's lab has start and goal enclosures; `lab_dir`'s start is open. One DI "
             "lab per door width (experiments/headline/, environments/worlds/enclosure_di_*), "
             "the rest of the world fixed. \"x times faster\" is the other planner's median "
             f"initial-solution time over BTIT*'s ({pct} percentile bootstrap of the ratio of "
             "medians); the paper reports 3.6x for ABIT* and 8.1x for BIT* on its lab. "
             "Exploratory: these five worlds were chosen, and the 0.6 m one singled out, after "
             "their results were seen; the claim declared before its data is the `doors` "
             "family's (\"World families\" below).", "",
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
            theirs = initial_times(trials, label)
            return shown_interval(median_ratio_interval(theirs, btit, confidence),
                                  why_no_interval(theirs, btit))

        abit = (fmt_triple(rows["ABIT*"]["initial_time"], confidence, 1, 1e3)
                if "ABIT*" in rows else "-")
        lines.append(f"| `{name}` | {door} | {rows['BTIT*']['trials']} "
                     f"| {fmt_triple(rows['BTIT*']['initial_time'], confidence, 1, 1e3)} "
                     f"| {abit} | {faster('ABIT*')} | {faster('BIT*')} |")
    return lines


def family_claim_results(experiments, confidence):
    """[(claim, experiment name or None, result or None)]: each declared family claim on each
    experiment holding trials of its family, or unmeasured."""
    out = []
    for claim in family_claims.CLAIMS:
        found = False
        for name, (_, _, trials, _, _) in experiments.items():
            if not any(isinstance(t.get("world"), dict)
                       and t["world"].get("family") == claim["family"] for t in trials):
                continue
            found = True
            try:
                out.append((claim, name, family_claims.family_claim(trials, claim, confidence)))
            except family_claims.FamilyError as error:
                raise InputError(f"{experiments[name][0]}: {error}") from None
        if not found:
            out.append((claim, None, None))
    return out


def world_family_lines(results, confidence):
    pct = f"{100 * confidence:g}%"
    lines = ["## World families: claims declared before their results", "",
             "Each claim below was committed in analysis/family_claims.py before any of its "
             "family's results (the git history shows the order); its rules are that module's "
             f"docstring. Intervals: {pct} percentile bootstrap over worlds.", ""]
    for claim, name, result in results:
        lines.append(f"**{claim['text']}.**")
        if result is None:
            lines += ["", f"Not measured yet: no trial records of the `{claim['family']}` "
                      "family in these results.", ""]
            continue
        point, low, high = result["threshold"] or (None, None, None)
        lines += ["", f"`{name}`: threshold {family_claims.fmt_threshold(point)} "
                  f"[{family_claims.fmt_threshold(low)}, {family_claims.fmt_threshold(high)}] "
                  f"m; verdict: {result['verdict']}.", "",
                  f"| {claim['parameter']} | worlds | trials {claim['numerator']} "
                  f"| trials {claim['denominator']} "
                  f"| {claim['numerator']} / {claim['denominator']} ({pct}) |",
                  "|---|---|---|---|---|"]
        for p, worlds, n_num, n_den, r, r_low, r_high in result["rows"]:
            lines.append(f"| {p:g} | {worlds} | {n_num} | {n_den} "
                         f"| {shown_interval((r, r_low, r_high))} |")
        lines.append("")
    return lines[:-1] if lines[-1] == "" else lines


# The headline hypotheses (issue 12, item 2): why BTIT*'s first solutions are not as much sooner
# than ABIT*'s as the paper says (3.6x on the DI lab, 1.48x on the quadrotor lab). Each names
# its lab, the experiment that tests it and the two configurations whose median initial times it
# compares: `variant` (the hypothesis) against `reference`, on the BTIT* side ("btit": the
# paper's BTIT* may have run like the variant) or on the ABIT* side ("rival": the paper's ABIT*
# may have run like the variant), or a whole world ("world": every planner in it, BTIT* against
# ABIT*). `exploratory` says why a hypothesis' world or setting was chosen after its results
# were seen.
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
     "experiment": "headline-enclosure-080", "side": "world", "exploratory": ENCLOSURES_PICKED},
    {"lab": "dir", "text": "start and goal enclosed (0.6 m doors)",
     "experiment": "headline-enclosure-060", "side": "world", "exploratory": ENCLOSURES_PICKED},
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


class HypothesisResult:
    """One headline hypothesis measured: its effect and gap tests (Holm-adjusted by its table)."""

    def __init__(self, h, trials, confidence, paper):
        self.h, self.paper, self.confidence = h, paper, confidence
        labels = counts_by_label(trials)

        def test(numerator, denominator):
            if numerator not in labels or denominator not in labels:
                return None
            return RatioTest(initial_times(trials, numerator), initial_times(trials, denominator))

        if h["side"] == "world":
            self.effect, self.gap = None, test("ABIT*", "BTIT*")
            used = ["ABIT*", "BTIT*"]
        else:
            self.effect = test(h["variant"], h["reference"])
            btit = h["variant"] if h["side"] == "btit" else "BTIT*"
            rival = h["variant"] if h["side"] == "rival" else "ABIT*"
            self.gap = test(rival, btit)
            used = [h["variant"], h["reference"], btit, rival]
        present = [labels[x] for x in used if x in labels]
        self.n = min(present) if present else 0
        self.withheld = (too_few(self.n) if self.n < MIN_TRIALS else
                         None if self.gap or self.effect else "not measured")

    def tests(self):
        return [t for t in (self.effect, self.gap) if t is not None]

    def family(self):
        return [] if self.withheld else self.tests()

    def shown(self, test):
        if test is None:
            return "-"
        return interval_text(test, self.confidence)

    def verdict(self):
        if self.withheld:
            return self.withheld
        if self.h["side"] == "world":
            text = gap_verdict(*self.gap.interval(self.gap.level), self.paper)
        else:
            text = effect_verdict(self.h["side"], *self.effect.interval(self.effect.level))
            if self.gap:
                text += "; " + gap_verdict(*self.gap.interval(self.gap.level), self.paper)
        return ("exploratory: " + text) if self.h.get("exploratory") else text

    def helps(self):
        """Whether the data put the hypothesis in the paper's direction."""
        if self.withheld:
            return False
        if self.h["side"] == "world":
            low = self.gap.interval(self.gap.level)[0]
            return low is not None and low > 1.0
        return "paper's direction" in self.verdict()

    def adjusted(self):
        if self.withheld:
            return "-"
        parts = []
        for name, t in (("effect", self.effect), ("gap", self.gap)):
            if t is not None:
                low, high = t.interval(t.level)
                parts.append(f"{name} [{fmt_ratio(low)}, {fmt_ratio(high)}] at "
                             f"{fmt_level(t.level)}")
        return "; ".join(parts)


def hypothesis_results(experiments, confidence, lab="dir"):
    """The headline hypotheses of lab whose experiment is in the results, Holm-adjusted as one
    table."""
    paper = HEADLINE[lab]["speedup"]
    results = []
    for h in HYPOTHESES:
        if h["lab"] != lab or h["experiment"] not in experiments:
            continue
        trials = experiments[h["experiment"]][2]
        labels = counts_by_label(trials)
        if h["side"] != "world" and (h["variant"] not in labels or h["reference"] not in labels):
            continue
        results.append(HypothesisResult(h, trials, confidence, paper))
    holm([t for r in results for t in r.family()], confidence)
    return results


def hypothesis_lines(experiments, confidence, lab="dir"):
    """One row per headline hypothesis of lab whose experiment is in the results."""
    pct = f"{100 * confidence:g}%"
    where = HEADLINE[lab]
    rows = []
    for r in hypothesis_results(experiments, confidence, lab):
        h = r.h
        effect_text = ("the whole world" if h["side"] == "world" else
                       f"`{h['variant']}` / `{h['reference']}`: {r.shown(r.effect)}")
        rows.append(f"| {h['text']} | `{h['experiment']}` ({r.n}) | {effect_text} "
                    f"| {r.shown(r.gap)} | {r.adjusted()} | {r.verdict()} |")
    if not rows:
        return []
    return ([where["heading"], "",
             f"Why BTIT*'s first solutions on {where['world']} are not {where['speedup']:g}x "
             "sooner than ABIT*'s: one experiment per hypothesis. \"effect\" is the hypothesis' "
             "configuration over the paper's, as a ratio of median initial-solution times "
             "(below 1: sooner); \"ABIT* / BTIT*\" is the gap with the hypothesis applied (the "
             f"paper: {where['speedup']:g}x; `{where['claims']}` above for btit's own). "
             "Intervals: " + pct + " percentile bootstrap of the ratio of medians (the trials "
             "per configuration in brackets after the experiment); the verdicts read the "
             "intervals after Holm's correction over the table (\"Holm\" column).", "",
             f"| hypothesis | experiment (trials) | effect ({pct}) | ABIT* / BTIT* ({pct}) "
             "| Holm | verdict |",
             "|---|---|---|---|---|---|"] + rows)


def pointer_lines(experiments, confidence, lab="dir"):
    """Below a lab's claims: which hypotheses the data point to, from the hypotheses' verdicts."""
    results = hypothesis_results(experiments, confidence, lab)
    if not results:
        return []
    where = HEADLINE[lab]

    def name(r):
        return r.h["text"] + (" (exploratory)" if r.h.get("exploratory") else "")

    measured = [r for r in results if not r.withheld]
    helping = [name(r) for r in measured if r.helps()]
    others = [name(r) for r in measured if not r.helps()]
    heading = where["heading"].lstrip("# ")
    if not measured:
        return [f"The {where['short']} headline hypotheses have too few trials for a verdict "
                f"(\"{heading[0].upper() + heading[1:]}\" below)."]
    text = (f"Where the {where['short']} first-solution ratios differ from the paper's, the "
            "data point to "
            + ("; ".join(helping) if helping else "none of the hypotheses measured so far")
            + (" (in the paper's direction), and not to " + "; ".join(others) if others else "")
            + f" (\"{heading[0].upper() + heading[1:]}\" below).")
    return [text]


def failure_pointer_lines(name, rows):
    """Below a lab's claims: the "fails" claims where btit's planners solve, with what the
    setups say; rows are rows_by_label of the claims experiment."""
    solving = [f"{claim['label']} {100 * rows[claim['label']]['success']:.0f}%"
               for claim in CLAIMS.get(name, [])
               if claim["kind"] == "fails" and claim["label"] in rows
               and rows[claim["label"]]["success"] > FAILS_AT_MOST]
    if not solving:
        return []
    return ["Where the paper has planners fail, btit's solve (" + ", ".join(solving)
            + " of the trials); no experiment here isolates why. The setups differ in three "
            "ways that bear on it (\"What differs from the paper's setup\" above): every "
            "planner draws the quadrotor's samples from the same rest-biased mixture, AIT* runs "
            "on the symmetric steering heuristic, and EIT* is btit's own implementation of the "
            "algorithm."]


# -- the report -------------------------------------------------------------------------------


def scoreboard_lines(claims, families):
    """The claims by verdict class: [(verdict class, [claim texts])]."""
    board = {}
    for result in claims:
        board.setdefault(verdict_class(result.verdict()), []).append(result.text)
    for claim, name, result in families:
        verdict = result["verdict"] if result else "not measured"
        # One claim is tested on each family study that holds its family (doors on the DI and
        # on the quadrotor): the experiment tells the entries apart.
        board.setdefault(verdict_class(verdict), []).append(
            claim["text"] + (f" (`{name}`)" if name else ""))
    total = sum(len(v) for v in board.values())
    lines = ["## Scoreboard", "",
             f"{total} claims, by verdict (the rules: \"Verdicts\" below; the claims with their "
             "numbers: the sections after the provenance):", "",
             "| verdict | claims | which |", "|---|---|---|"]
    for verdict, texts in sorted(board.items(), key=lambda item: (-len(item[1]), item[0])):
        lines.append(f"| {verdict} | {len(texts)} | " + "; ".join(texts) + " |")
    return lines


def command_line(argv):
    return "/usr/bin/python3 analysis/report.py " + " ".join(shlex.quote(a) for a in argv)


def report(root, figures, relative, theorem1, bench, confidence, setup=None, descriptors=None,
           replication=None, argv=None, concurrency=None):
    experiments = read_results(root, figures)
    study, provenance, conformance = read_study(root)
    if setup:
        items = setup_items(setup)
        for claims in CLAIMS.values():
            for claim in claims:
                for item in claim.get("differs", []):
                    if item not in items:
                        raise InputError(f"{setup}: \"What differs from the paper's setup\" "
                                         f"has no item '{item}' (claim: {claim['text']})")
    claims = {name: claim_results(name, experiments[name][2], confidence)
              for name in CLAIMS if name in experiments}
    families = family_claim_results(experiments, confidence)
    groups, notes = machine_groups(experiments), machine_notes(experiments)
    out = [f"# Reproduction report: `{root}`", "",
           f"<!-- Generated by analysis/report.py from the results under {root}; do not edit by "
           "hand:", f"     {command_line(argv or [])} -->", "",
           "Each claim of the BTIT* paper beside what btit measured, and every ablation, computed "
           f"from the raw trial records under `{root}`. Medians with {100 * confidence:g}% "
           "intervals (PDT's order statistics), success with Clopper-Pearson intervals, unsolved "
           "trials counted as infinite.", ""]
    out += with_blank(scoreboard_lines([r for rs in claims.values() for r in rs], families))
    out += with_blank(provenance_lines(experiments, study, provenance, conformance))
    if setup:
        out += setup_text(setup) + [""]
    for name, results in claims.items():
        directory, descriptor, trials, version, machine = experiments[name]
        rows = rows_by_label(trials, confidence)
        out += [f"## Claims: `{name}`", ""]
        out += setup_lines(name, directory, descriptor, trials, version, machine, provenance,
                           conformance, groups, notes) + [""]
        out += ["| claim | paper | btit | Holm | verdict |", "|---|---|---|---|---|"]
        for result in results:
            out.append(f"| {result.text} | {result.paper} | {result.measured} "
                       f"| {result.adjusted()} | {result.verdict()} |")
        lab = name[len("paper-"):]
        pointers = pointer_lines(experiments, confidence, lab)
        failures = failure_pointer_lines(name, rows)
        pointers += ([""] if pointers and failures else []) + failures
        out += ([""] + pointers) if pointers else []
        out += [""] + configuration_table(trials, confidence) + [""]
        out += with_blank(figure_lines(name, trials, figures, confidence, relative))
    out += [VERDICTS, "", HOLM.format(fails=f"{100 * FAILS_AT_MOST:.0f}"), ""]
    for lab in HEADLINE:
        out += with_blank(hypothesis_lines(experiments, confidence, lab))
    out += with_blank(family_lines(experiments, confidence))
    out += with_blank(world_family_lines(families, confidence))
    out += with_blank(family_studies.section(experiments, confidence, figures, relative,
                                             median_ratio_interval))
    if replication:
        out += with_blank(replication_lines(replication))
    if concurrency:
        out += with_blank(replication_lines(concurrency, "analysis/concurrency.py",
                                            "## Two trials at once against one"))
    others = [n for n in experiments
              if n not in CLAIMS and not family_studies.is_family(experiments[n][1])]
    if others:
        out += ["## Ablations and hypotheses", "",
                "Each table's first configuration is the reference (the paper's setting); the "
                "last column is the ratio of median initial-solution times, configuration over "
                "reference (below 1: sooner).", ""]
    for name in others:
        directory, descriptor, trials, version, machine = experiments[name]
        out += [f"### `{name}`", ""]
        out += setup_lines(name, directory, descriptor, trials, version, machine, provenance,
                           conformance, groups, notes) + [""]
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
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("results", help="directory of experiment results directories")
    parser.add_argument("-o", "--out", required=True, help="the report (Markdown)")
    parser.add_argument("--figures", help="write figures (PNG and SVG) into this directory")
    parser.add_argument("--theorem1", help="btit_theorem1 --json output to tabulate")
    parser.add_argument("--bench", help="benchmark report whose '## Summary' is quoted")
    parser.add_argument("--setup", help="hand-written prose inserted after the provenance")
    parser.add_argument("--descriptors", help="list the descriptors under this folder that have "
                        "no results")
    parser.add_argument("--replication", help="a replication section (analysis/replicate.py) "
                        "to include")
    parser.add_argument("--concurrency", help="the paired effect of two trials at once against "
                        "one (analysis/concurrency.py) to include")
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
                      args.confidence, args.setup, args.descriptors, args.replication, argv,
                      args.concurrency)
        # Every input the report read: no output may replace one of them.
        inputs = [args.results] + [os.path.join(args.results, name)
                                   for name in sorted(os.listdir(args.results))
                                   if os.path.isdir(os.path.join(args.results, name))]
        inputs += [path for path in (args.theorem1, args.bench, args.setup, args.replication,
                                     args.concurrency) if path]
        write_output(args.out, text, inputs)
    except (InputError, plot_results.InputError, family_studies.FamilyError) as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
