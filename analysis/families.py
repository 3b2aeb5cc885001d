"""World-family studies: which BTIT* component helps where, over distributions of worlds.

analysis/report.py calls section() for its "World families" section:

    /usr/bin/python3 analysis/report.py RESULTS_ROOT -o REPORT.md [--figures DIR]

A family experiment is one whose resolved descriptor's problem is a family sweep
(experiments/README.md, "World families"); each of its trial records carries
"world": {"family", "parameter", "seed"}. STUDIES below declares, for each family study of
experiments/families/, the comparisons it is analysed by, the claim each tests and the test.
They were committed before any result of these studies (the git history shows the order);
results do not change them.

The test (DECLARED, fixed before the runs):

- Unit of replication: the world. At each parameter value p, a comparison's effect R(p) is
  the ratio of two configurations' medians of a metric, each median over all the trials of all
  the worlds at p (PDT's median: the value at 0-based index ceil((n - 1) / 2) of the sorted
  values); an unsolved trial counts as infinite time and cost, so R is infinite when only the
  numerator's median is infinite, 0 when only the denominator's is, undefined when both are.
  Metrics: "initial_time" (time to the first solution) and "final_cost" (cost at the end of the
  budget).
- Interval: percentile bootstrap over worlds: the worlds at p are resampled with replacement
  (BOOTSTRAP_SAMPLES times, numpy's default_rng(BOOTSTRAP_SEED)), each world bringing all its
  trials of both configurations, and R is recomputed; undefined replicates are dropped (no
  interval when more than half are). Each curve (one comparison over the k values of a family)
  has family-wise confidence c (0.95): every point interval is at level 1 - (1 - c) / k
  (Bonferroni over the values of the curve).
- Verdict at p: "later" (the numerator's metric is larger: the interval lies above 1),
  "sooner" (below 1; for costs: "higher" and "lower"), "no difference" (it contains 1), "too few
  worlds" (fewer than MIN_WORLDS worlds with both configurations at p). A comparison's claim
  names the verdict it predicts; it *holds* at the values with that verdict, is *reversed* at
  those with the opposite one, and is undecided at the others.
- Trend: the least-squares slope of log R against p over the k values, with a percentile
  bootstrap interval at level c from the same replicates (replicates with a zero or infinite R
  at some value are dropped); reported as the factor by which R changes across the measured
  range, exp(slope (p_max - p_min)); the effect "rises" or "falls" with p when the interval
  excludes a slope of 0.
- Today: beside each comparison, the same ratio on the hand-built world of today's report (the
  experiment and labels in TODAY), with report.py's interval (trials as the unit, 95%), and
  its verdict by the same rule, so that each of today's verdicts can be set against the range
  of each family where it holds.

Family experiments that STUDIES does not declare are analysed too (every configuration against
the first, initial times), marked as exploratory: their analysis was not fixed before the run.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import family_claims  # noqa: E402  (PDT's median and the ratio of medians)

INF = float("inf")
BOOTSTRAP_SAMPLES = 4000
BOOTSTRAP_SEED = 20240629
MIN_WORLDS = 5
METRICS = {"initial_time": "first-solution time", "final_cost": "final cost"}


class FamilyError(Exception):
    """Family results that cannot be analysed; the message names the experiment and field."""


def _headline(lab):
    paper = "paper-" + lab
    return [
        {"id": "abitstar-initial", "numerator": "ABIT*", "denominator": "BTIT*",
         "metric": "initial_time", "claim": "later",
         "text": "BTIT* reaches a first solution sooner than ABIT* (ABIT* / BTIT*; the paper: "
                 + ("3.6x" if lab == "dir" else "1.48x") + ")",
         "today": (paper, "ABIT*", "BTIT*")},
        {"id": "bitstar-initial", "numerator": "BIT*", "denominator": "BTIT*",
         "metric": "initial_time", "claim": "later",
         "text": "BTIT* reaches a first solution sooner than BIT* (BIT* / BTIT*; the paper: "
                 + ("8.1x" if lab == "dir" else "2.37x") + ")",
         "today": (paper, "BIT*", "BTIT*")},
        {"id": "abitstar-final", "numerator": "BTIT*", "denominator": "ABIT*",
         "metric": "final_cost", "claim": "lower",
         "text": "BTIT* converges to lower costs than ABIT* (BTIT* / ABIT*)",
         "today": (paper, "BTIT*", "ABIT*")},
        {"id": "bitstar-final", "numerator": "BTIT*", "denominator": "BIT*",
         "metric": "final_cost", "claim": "lower",
         "text": "BTIT* converges to lower costs than BIT* (BTIT* / BIT*)",
         "today": (paper, "BTIT*", "BIT*")},
    ]


def _component(cid, variant, text, claim, experiment, today_variant, today_reference,
               metric="initial_time"):
    return {"id": cid, "numerator": "BTIT* " + variant, "denominator": "BTIT*",
            "metric": metric, "claim": claim, "text": text,
            "today": (experiment, today_variant, today_reference)}


def _lazy(lab):
    return _component("lazy", "edge_evaluation=lazy",
                      "lazy edge checks delay BTIT*'s first solution (lazy / eager)", "later",
                      f"ablation-edge-evaluation-{lab}", "BTIT* edge_evaluation=lazy",
                      "BTIT* edge_evaluation=eager")


TERMINATION = ["meet", "meet-tc2", "meet-safe", "mm", "first-intersection", "exhaustive"]

# The comparisons of every DI family study: the headline, then each component against the
# paper's BTIT* (the configuration "BTIT*" of the study, the first). The claims are the
# directions the paper argues for each component (or, where it argues none, the direction
# today's report measured on lab_dir), fixed here before any family result exists.
DI_COMPARISONS = _headline("dir") + [
    _lazy("dir"),
    _component("restart", "tree_reuse=restart",
               "restarting the trees at every batch delays the first solution (restart / "
               "persist)", "later", "ablation-tree-reuse-dir", "BTIT* tree_reuse=restart",
               "BTIT* tree_reuse=persist"),
    _component("inflation-10", "inflation=10 decay 2000/q",
               "an inflated heuristic (10, decaying as 1 + 2000/q) brings the first solution "
               "sooner (inflated / not)", "sooner", "ablation-inflation-dir",
               "BTIT* inflation=10 decay 2000/q", "BTIT* inflation=1"),
    _component("inflation-abit", "inflation=1e6 decay 10/q (ABIT*'s rule)",
               "ABIT*'s inflation rule brings the first solution sooner (inflated / not)",
               "sooner", "ablation-inflation-dir", "BTIT* inflation=1e6 decay 10/q (ABIT*'s rule)",
               "BTIT* inflation=1"),
] + [
    _component("termination-" + policy, "termination=" + policy,
               f"the paper's termination (first intersection, then MEET) finds the first "
               f"solution sooner than {policy} ({policy} / the paper's)", "later",
               "ablation-termination-dir", "BTIT* termination=" + policy,
               "BTIT* termination=first-intersection-then-meet")
    for policy in TERMINATION
] + [
    _component("k-nearest", "connection=k-nearest",
               "k-nearest neighbours delay the first solution (k-nearest / r-disc)", "later",
               "ablation-connection-dir", "BTIT* connection=k-nearest", "BTIT* connection=r-disc"),
    _component("k-nearest-final", "connection=k-nearest",
               "k-nearest neighbours converge to higher costs (k-nearest / r-disc)", "higher",
               "ablation-connection-dir", "BTIT* connection=k-nearest", "BTIT* connection=r-disc",
               metric="final_cost"),
    _component("heuristic-off", "heuristic_update=off",
               "without the heuristic update the first solution comes later (off / on)", "later",
               "ablation-heuristic_update-dir", "BTIT* heuristic_update=off",
               "BTIT* heuristic_update=on"),
    _component("uniform", "sampling=uniform",
               "uniform sampling finds the first solution sooner (uniform / informed; today's "
               "point estimate on lab_dir)", "sooner",
               "ablation-sampling-dir", "BTIT* sampling=uniform", "BTIT* sampling=informed"),
    _component("uniform-final", "sampling=uniform",
               "uniform sampling converges to higher costs (uniform / informed)", "higher",
               "ablation-sampling-dir", "BTIT* sampling=uniform", "BTIT* sampling=informed",
               metric="final_cost"),
]

LQ_COMPARISONS = _headline("lq") + [_lazy("lq")]

# The declared family studies: experiment name -> its descriptor, family and comparisons.
STUDIES = {
    "families-doors-di": {"descriptor": "experiments/families/doors_di.json", "family": "doors",
                          "lab": "`lab_dir`", "comparisons": DI_COMPARISONS},
    "families-clutter-di": {"descriptor": "experiments/families/clutter_di.json",
                            "family": "clutter", "lab": "`lab_dir`",
                            "comparisons": DI_COMPARISONS},
    "families-passages-di": {"descriptor": "experiments/families/passages_di.json",
                             "family": "passages", "lab": "`lab_dir`",
                             "comparisons": DI_COMPARISONS},
    "families-doors-lq": {"descriptor": "experiments/families/doors_lq.json", "family": "doors",
                          "lab": "`lab_lq`", "comparisons": LQ_COMPARISONS},
}

PARAMETER = {"doors": ("w", "m", "door width"), "clutter": ("rho", "", "clutter density"),
             "passages": ("w", "m", "passage width")}
OPPOSITE = {"later": "sooner", "sooner": "later", "higher": "lower", "lower": "higher"}
SYMBOL = {"holds": "+", "reversed": "-", "undecided": "=", "too few": "?"}


# -- reading ----------------------------------------------------------------------------------


def is_family(descriptor):
    """True when a resolved descriptor describes a family sweep."""
    problem = descriptor.get("problem") if isinstance(descriptor, dict) else None
    return isinstance(problem, dict) and "family" in problem


def metric_value(trial, metric):
    if trial.get("status") != "solved":
        return INF
    if metric == "initial_time":
        first = trial.get("first_solution") or {}
        return float(first["time"]) if first.get("time") is not None else INF
    final = trial.get("final_cost")
    return float(final) if final is not None else INF


def worlds_of(name, trials):
    """{parameter: {seed: {label: [trials]}}} of a family experiment's records."""
    grouped = {}
    for t in trials:
        world = t.get("world")
        where = t.get("_source", name)
        if not isinstance(world, dict):
            raise FamilyError(f"{where}: field 'world': a family experiment's trial needs "
                              f"{{family, parameter, seed}}, got {world!r}")
        parameter, seed = world.get("parameter"), world.get("seed")
        if isinstance(parameter, bool) or not isinstance(parameter, (int, float)):
            raise FamilyError(f"{where}: field 'world.parameter': expected a number, got "
                              f"{parameter!r}")
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise FamilyError(f"{where}: field 'world.seed': expected an integer, got {seed!r}")
        labels = grouped.setdefault(float(parameter), {}).setdefault(seed, {})
        labels.setdefault(t["label"], []).append(t)
    return grouped


# -- statistics -------------------------------------------------------------------------------


def _pooled(worlds, label, metric):
    """Per world the metric values of label, as a 2D array padded with NaN."""
    import numpy as np

    rows = [[metric_value(t, metric) for t in w[label]] for w in worlds]
    width = max(len(r) for r in rows)
    return np.array([r + [math.nan] * (width - len(r)) for r in rows], dtype=float)


def _resampled_medians(values, picks):
    """PDT medians of the pooled values of the picked worlds (picks: samples x worlds)."""
    import numpy as np

    chosen = values[picks].reshape(picks.shape[0], -1)  # NaN padding sorts last
    counts = np.sum(~np.isnan(chosen), axis=1)
    ordered = np.sort(chosen, axis=1)
    index = np.ceil(0.5 * (counts - 1)).astype(int)
    return ordered[np.arange(len(index)), index]


def _ratios(a, b):
    import numpy as np

    with np.errstate(divide="ignore", invalid="ignore"):
        out = a / b
    out = np.where(np.isinf(a) & np.isinf(b), np.nan, out)
    return np.where((b == 0) & ~np.isinf(a), np.inf, out)


def _quantiles(values, level):
    import numpy as np

    kept = values[~np.isnan(values)]
    if len(kept) < len(values) / 2 or len(kept) == 0:
        return None, None
    alpha = 1.0 - level
    low, high = np.quantile(kept, [alpha / 2, 1 - alpha / 2], method="inverted_cdf")
    return float(low), float(high)


def verdict_of(low, high, claim):
    """sooner/later (or lower/higher) when the interval excludes 1, else "no difference"."""
    smaller, larger = ("lower", "higher") if claim in ("lower", "higher") else ("sooner", "later")
    if low is None or high is None:
        return "no difference"
    if high < 1.0:
        return smaller
    if low > 1.0:
        return larger
    return "no difference"


def standing(verdict, claim):
    """holds / reversed / undecided of a claim against a verdict."""
    if verdict == claim:
        return "holds"
    if verdict == OPPOSITE[claim]:
        return "reversed"
    return "undecided"


def curve(grouped, comparison, confidence, samples=BOOTSTRAP_SAMPLES, seed=BOOTSTRAP_SEED):
    """The comparison's effect over the parameter values: a dict with rows [{parameter, worlds,
    n (numerator, denominator trials), ratio, low, high, verdict, standing}] in increasing
    parameter order, and the trend (factor, low, high, direction) or None."""
    import numpy as np

    num, den, metric = comparison["numerator"], comparison["denominator"], comparison["metric"]
    parameters = sorted(p for p in grouped
                        if any(num in w and den in w for w in grouped[p].values()))
    if not parameters:
        return None
    level = 1.0 - (1.0 - confidence) / len(parameters)
    rng = np.random.default_rng(seed)
    rows, replicates = [], []
    for p in parameters:
        worlds = [grouped[p][s] for s in sorted(grouped[p]) if num in grouped[p][s]
                  and den in grouped[p][s]]
        a, b = _pooled(worlds, num, metric), _pooled(worlds, den, metric)
        point = family_claims.ratio_of_medians([v for v in a.ravel() if not math.isnan(v)],
                                               [v for v in b.ravel() if not math.isnan(v)])
        picks = rng.integers(0, len(worlds), size=(samples, len(worlds)))
        boot = _ratios(_resampled_medians(a, picks), _resampled_medians(b, picks))
        replicates.append(boot)
        low, high = _quantiles(boot, level)
        if len(worlds) < MIN_WORLDS:
            verdict, where = "too few worlds", "too few"
        else:
            verdict = verdict_of(low, high, comparison["claim"])
            where = standing(verdict, comparison["claim"])
        rows.append({"parameter": p, "worlds": len(worlds),
                     "n": (int(np.sum(~np.isnan(a))), int(np.sum(~np.isnan(b)))),
                     "ratio": point, "low": low, "high": high, "verdict": verdict,
                     "standing": where})
    return {"rows": rows, "level": level, "trend": trend(parameters, rows, replicates,
                                                          confidence)}


def trend(parameters, rows, replicates, confidence):
    """(factor across the range, low, high, "rises"/"falls"/"no trend") or None."""
    import numpy as np

    if len(parameters) < 3:
        return None
    x = np.array(parameters, dtype=float)
    span = x[-1] - x[0]
    centred = x - x.mean()
    weights = centred / np.sum(centred ** 2)
    points = np.array([r["ratio"] for r in rows], dtype=float)
    if not np.all(np.isfinite(points)) or np.any(points <= 0):
        return None
    slope = float(np.dot(weights, np.log(points)))
    boot = np.stack(replicates, axis=1)  # samples x values
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.log(boot)
    usable = np.all(np.isfinite(logs), axis=1)
    slopes = np.full(len(logs), np.nan)
    slopes[usable] = logs[usable].dot(weights)
    low, high = _quantiles(slopes, confidence)
    if low is None:
        return None
    direction = "rises" if low > 0 else "falls" if high < 0 else "no trend"
    return (math.exp(slope * span), math.exp(low * span), math.exp(high * span), direction)


# -- today's verdicts on the hand-built worlds --------------------------------------------------


def today(comparison, experiments, ratio_interval, cache):
    """(experiment, ratio, low, high, standing) on today's world, or None when not measured;
    cache (a dict) keeps each one for the section's second table."""
    name, num, den = comparison["today"]
    key = (name, num, den, comparison["metric"], comparison["claim"])
    if key not in cache:
        cache[key] = _today(comparison, experiments, ratio_interval)
    return cache[key]


def _today(comparison, experiments, ratio_interval):
    name, num, den = comparison["today"]
    if ratio_interval is None or name not in experiments:
        return None
    trials = experiments[name][2]
    labels = set(t["label"] for t in trials)
    if num not in labels or den not in labels:
        return None

    def values(label):
        return [metric_value(t, comparison["metric"]) for t in trials if t["label"] == label]

    value, low, high = ratio_interval(values(num), values(den), 0.95)
    return name, value, low, high, standing(verdict_of(low, high, comparison["claim"]),
                                             comparison["claim"])


# -- formatting -------------------------------------------------------------------------------


def fmt_ratio(value):
    if value is None:
        return "?"
    if math.isnan(value):
        return "n/a"
    if math.isinf(value):
        return "inf"
    return f"{value:.2f}x"


def fmt_parameter(family, value):
    symbol, unit, _ = PARAMETER.get(family, ("p", "", "parameter"))
    return f"{value:g}" + (f" {unit}" if unit else "")


def range_text(family, rows):
    """'holds at 0.6, 0.8 m; reversed at 2 m; undecided at 1.1 m' from a curve's rows."""
    parts = []
    for key in ("holds", "reversed", "undecided", "too few"):
        values = [r["parameter"] for r in rows if r["standing"] == key]
        if not values:
            continue
        unit = PARAMETER.get(family, ("", "", ""))[1]
        shown = ", ".join(f"{v:g}" for v in values) + (f" {unit}" if unit else "")
        label = "too few worlds" if key == "too few" else key
        parts.append(f"{label} at {shown}")
    return "; ".join(parts) if parts else "-"


def trend_text(result):
    if result is None:
        return "-"
    factor, low, high, direction = result
    return f"{direction}: {factor:.2f} [{low:.2f}, {high:.2f}]"


# -- the section ------------------------------------------------------------------------------


def family_experiments(experiments):
    """Names of the family experiments, declared studies first (in STUDIES order)."""
    names = [n for n, e in experiments.items() if is_family(e[1])]
    return sorted(names, key=lambda n: (list(STUDIES).index(n) if n in STUDIES else len(STUDIES),
                                        n))


def exploratory_comparisons(trials):
    labels = list(dict.fromkeys(t["label"] for t in trials))
    return [{"id": label, "numerator": label, "denominator": labels[0], "metric": "initial_time",
             "claim": "sooner", "text": f"`{label}` / `{labels[0]}`", "today": (None, None, None)}
            for label in labels[1:]]


def analyse(name, experiment, confidence):
    """The analysis of one family experiment: (study or None, family, grouped, [(comparison,
    curve)])."""
    _, descriptor, trials, _, _ = experiment
    problem = descriptor["problem"]
    family = problem.get("family")
    declared = STUDIES.get(name)
    if declared and declared["family"] != family:
        raise FamilyError(f"{name}: problem.family is {family!r}; the declared study is over "
                          f"{declared['family']!r}")
    grouped = worlds_of(name, trials)
    comparisons = declared["comparisons"] if declared else exploratory_comparisons(trials)
    results = []
    for comparison in comparisons:
        result = curve(grouped, comparison, confidence)
        if result is not None:
            results.append((comparison, result))
    return declared, family, grouped, results


def discards(descriptor):
    """{parameter: (worlds, draws discarded before them)} from the resolved descriptor."""
    out = {}
    for entry in descriptor["problem"].get("generated") or []:
        worlds, dropped = out.get(float(entry["parameter"]), (0, 0))
        out[float(entry["parameter"])] = (worlds + 1, dropped + int(entry.get("discarded", 0)))
    return out


def medians_table(family, grouped, labels, descriptor):
    parameters = sorted(grouped)
    header = ("| configuration | " + " | ".join(fmt_parameter(family, p) for p in parameters)
              + " |")
    lines = [header, "|---|" + "---|" * len(parameters)]
    for label in labels:
        cells = []
        for p in parameters:
            trials = [t for w in grouped[p].values() for t in w.get(label, [])]
            if not trials:
                cells.append("-")
                continue
            times = [metric_value(t, "initial_time") for t in trials]
            solved = sum(1 for v in times if math.isfinite(v))
            median = family_claims.pdt_median(times)
            shown = "inf" if math.isinf(median) else f"{1e3 * median:.1f}"
            cells.append(f"{shown} ({100 * solved / len(times):.0f}% of {len(times)})")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    dropped = discards(descriptor)
    if dropped:
        cells = [f"{dropped[p][1]} for {dropped[p][0]} worlds" if p in dropped else "-"
                 for p in parameters]
        lines.append("| draws discarded (no certified path) | " + " | ".join(cells) + " |")
    return lines


def figure(name, family, results, figures, relative):
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "btit"
    matplotlib.rcParams["svg.fonttype"] = "none"
    import matplotlib.pyplot as plt

    columns = 4
    rows = math.ceil(len(results) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 2.8 * rows), squeeze=False)
    symbol, unit, title = PARAMETER.get(family, ("p", "", "parameter"))
    colours = {"holds": "tab:green", "reversed": "tab:red", "undecided": "tab:gray",
               "too few": "tab:gray"}
    for k, (comparison, result) in enumerate(results):
        ax = axes[k // columns][k % columns]
        finite = [v for r in result["rows"] for v in (r["ratio"], r["low"], r["high"])
                  if v is not None and math.isfinite(v) and v > 0] + [1.0]
        bottom, top = min(finite) / 2, max(finite) * 2
        for row in result["rows"]:
            value, colour = row["ratio"], colours[row["standing"]]
            if value is None or math.isnan(value):
                continue
            # An infinite or zero ratio (one median infinite) sits on the panel's edge.
            shown = top if math.isinf(value) else bottom if value <= 0 else value
            low = row["low"] if row["low"] is not None and row["low"] > 0 else bottom
            high = (row["high"] if row["high"] is not None and math.isfinite(row["high"])
                    else top)
            ax.errorbar([row["parameter"]], [shown],
                        yerr=[[max(0.0, shown - low)], [max(0.0, high - shown)]],
                        fmt="^" if math.isinf(value) else "v" if value <= 0 else "o",
                        color=colour, capsize=3)
        ax.set_ylim(bottom / 1.2, top * 1.2)
        ax.axhline(1.0, color="black", linewidth=0.8)
        ax.set_yscale("log")
        ax.set_title(f"{comparison['numerator']} / {comparison['denominator']}"
                     + (" (cost)" if comparison["metric"] == "final_cost" else ""), fontsize=8)
        ax.set_xlabel(f"{title} {symbol}" + (f" [{unit}]" if unit else ""), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3, which="both")
    for k in range(len(results), rows * columns):
        axes[k // columns][k % columns].axis("off")
    fig.suptitle(f"{name}: ratio of medians against the family parameter (green: the claim "
                 "holds, red: reversed, grey: undecided; triangles on an edge: infinite or zero)",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(figures, exist_ok=True)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(figures, f"{name}.{ext}"), dpi=110,
                    metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)
    return [f"![{name}: effects against the family parameter]({relative}/{name}.png) "
            f"([SVG]({relative}/{name}.svg))"]


def study_lines(name, experiment, confidence, figures, relative, ratio_interval, experiments,
                cache):
    directory, descriptor, trials, _, _ = experiment
    declared, family, grouped, results = analyse(name, experiment, confidence)
    problem = descriptor["problem"]
    values = ", ".join(f"{p:g}" for p in problem.get("parameters", []))
    pct = f"{100 * confidence:g}%"
    lines = [f"### `{name}`", "",
             f"Results: `{directory}` ({len(trials)} trials); family `{family}` "
             f"({PARAMETER.get(family, ('', '', 'parameter'))[2]} {values}), "
             f"{problem.get('worlds', '?')} worlds per value, trials per world and configuration: "
             f"{descriptor.get('trials', '?')}, {descriptor.get('time', '?')} s per trial, "
             f"system {problem.get('system')}."]
    if not declared:
        lines += ["", "**Exploratory**: STUDIES in analysis/families.py does not declare this "
                  "experiment, so its analysis was not fixed before the run: every "
                  "configuration against the first, by first-solution time."]
    lines += ["", f"Ratio of medians at each value ({pct} family-wise per row: each interval "
              f"at 1 - {1 - confidence:g}/k, k values; bootstrap over worlds). The sign after "
              "each value: + the claim holds there, - reversed, = undecided, ? too few worlds.",
              ""]
    parameters = sorted(grouped)
    header = ("| claim (ratio) | " + " | ".join(fmt_parameter(family, p) for p in parameters)
              + " | holds where | trend across the range |")
    if declared:
        header += " today |"
    lines += [header, "|---|" + "---|" * (len(parameters) + 2) + ("---|" if declared else "")]
    for comparison, result in results:
        by_value = {r["parameter"]: r for r in result["rows"]}
        cells = []
        for p in parameters:
            r = by_value.get(p)
            cells.append("-" if r is None else
                         f"{fmt_ratio(r['ratio'])} [{fmt_ratio(r['low'])}, {fmt_ratio(r['high'])}] "
                         f"{SYMBOL[r['standing']]}")
        line = (f"| {comparison['text']} | " + " | ".join(cells)
                + f" | {range_text(family, result['rows'])} | {trend_text(result['trend'])} |")
        if declared:
            measured = today(comparison, experiments, ratio_interval, cache)
            line += (" not measured |" if measured is None else
                     f" `{measured[0]}`: {fmt_ratio(measured[1])} [{fmt_ratio(measured[2])}, "
                     f"{fmt_ratio(measured[3])}], {measured[4]} |")
        lines.append(line)
    labels = list(dict.fromkeys(t["label"] for t in trials))
    lines += ["", "Median first-solution time per configuration and value, ms (PDT's median over "
              "all trials of all worlds at the value, unsolved = infinite), with the share of "
              "solved trials:", ""]
    lines += medians_table(family, grouped, labels, descriptor)
    if figures:
        lines += [""] + figure(name, family, results, figures, relative)
    return lines, family, results


def summary_lines(analysed, experiments, ratio_interval, cache):
    """For each declared claim: today's verdict and, per family experiment, where it holds."""
    names = [n for n, (declared, _, _) in analysed.items() if declared]
    if not names:
        return []
    lines = ["### Today's verdicts against the families", "",
             "Each row is a claim with its verdict on today's hand-built world (trials as the "
             "unit, 95%) and, per family study, the values of the family parameter where it "
             "holds, is reversed or is undecided (the tables above).", "",
             "| claim | today | " + " | ".join(f"`{n}`" for n in names) + " |",
             "|---|---|" + "---|" * len(names)]
    # Claims in the order of the first study that has them; each study's own comparison (its
    # `today` names its lab's experiment).
    ids = []
    for name in names:
        for comparison, _ in analysed[name][2]:
            if comparison["id"] not in ids:
                ids.append(comparison["id"])
    for cid in ids:
        cells, todays, text = [], [], None
        for name in names:
            _, family, results = analysed[name]
            found = [(c, r) for c, r in results if c["id"] == cid]
            if not found:
                cells.append("not measured")
                continue
            comparison, result = found[0]
            text = text or comparison["text"]
            cells.append(range_text(family, result["rows"]))
            measured = today(comparison, experiments, ratio_interval, cache)
            if measured and measured[0] not in [t[0] for t in todays]:
                todays.append(measured)
        today_text = "; ".join(f"`{t[0]}` {fmt_ratio(t[1])}, {t[4]}" for t in todays) or "-"
        lines.append(f"| {text} | {today_text} | " + " | ".join(cells) + " |")
    return lines


def declared_missing(experiments):
    missing = [f"`{study['descriptor']}` (`{name}`)" for name, study in STUDIES.items()
               if name not in experiments]
    if not missing:
        return []
    return ["Declared family studies without results here yet (analysis/families.py, STUDIES): "
            + ", ".join(missing) + "."]


def section(experiments, confidence, figures=None, relative=None, ratio_interval=None):
    """The report's "World families" section (Markdown lines); [] without family experiments.
    experiments: {name: (directory, descriptor, trials, version, machine)} as
    report.read_results gives them; ratio_interval: report.median_ratio_interval, for today's
    verdicts."""
    names = family_experiments(experiments)
    if not names:
        return []
    lines = ["## World families: which component helps where", "",
             "Which BTIT* component helps where: the headline and each component measured over "
             "distributions of generated worlds (environments/README.md, \"World families\"), "
             "with the analysis declared before the runs (analysis/families.py).", ""]
    analysed = {}
    cache = {}
    for name in names:
        study, family, results = study_lines(name, experiments[name], confidence, figures,
                                             relative, ratio_interval, experiments, cache)
        lines += study + [""]
        analysed[name] = (STUDIES.get(name), family, results)
    lines += summary_lines(analysed, experiments, ratio_interval, cache)
    missing = declared_missing(experiments)
    if missing:
        lines += [""] + missing
    return lines
