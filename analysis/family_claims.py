"""Claims about world families, declared before their results exist (issue 25, item 7).

The headline "BTIT* reaches a first solution 3.6x sooner than ABIT*" was reproduced on one of
five enclosure worlds, the one with 0.6 m doors, picked after the five results were seen. Over
a family of worlds the same question has an answer that does not depend on the pick: the door
width below which ABIT*'s median first-solution time exceeds 3.6 times BTIT*'s. This module
states that claim and its test; the family's results (trial records with a "world" object,
{"family", "parameter", "seed"}, written by family sweeps) come later, and the commit that
added this file comes before them, so the test was fixed before anyone saw the data.

The test, for a claim C (DOORS below):

- The trials of C's family are grouped by world (parameter, seed). At each parameter value p
  (a door width) the ratio R(p) is the median first-solution time of C's numerator label over
  its denominator's, pooled over all the trials of all worlds at p; an unsolved trial counts as
  infinite (as everywhere in btit's statistics), so R(p) is infinite when the denominator's
  median is finite and the numerator's is not, and undefined when both are infinite.
- The threshold p* is read off the parameter values in the claim's direction (door widths from
  narrow to wide): with k the number of leading values at which R >= C's threshold, p* is the
  crossing between the k-th and the (k+1)-th value, interpolated linearly in log R (the k-th
  value when either ratio is infinite); p* is "below the range" when k = 0 and "above the
  range" when R reaches the threshold at every value.
- Its interval is a percentile bootstrap over worlds: at each parameter value the worlds are
  resampled with replacement (their trials come along), p* is computed again (FAMILY_SAMPLES
  times, a fixed seed), and the (alpha/2, 1 - alpha/2) quantiles of those thresholds are taken,
  with "below the range" ordered below every value and "above the range" above.
- Verdict: *too few worlds* when some parameter value has fewer than MIN_WORLDS worlds or some
  label fewer than MIN_TRIALS trials pooled at a value; *holds below p** when the interval's
  lower end is inside the range (in the bootstrap the ratio reaches the threshold at the
  narrowest doors in at least 1 - alpha/2 of the resamples), *holds at every width measured*
  when its upper end is above the range too; *does not hold in the range* when its upper end is
  below the range; *undecided* otherwise.
"""

import math

INF = float("inf")
FAMILY_SAMPLES = 4000
FAMILY_SEED = 20240607
# At least this many worlds per parameter value and trials per label and value for a verdict.
MIN_WORLDS = 5
MIN_TRIALS = 30

# The declared claims. `direction` says which way along the parameter the claim's regime lies:
# "below" = smaller parameter values (narrower doors) are where the threshold is exceeded.
DOORS = {
    "id": "doors-3.6x",
    "family": "doors",
    "parameter": "door width (m)",
    "numerator": "ABIT*",
    "denominator": "BTIT*",
    "threshold": 3.6,
    "direction": "below",
    "text": ("doors: the door width below which ABIT*'s median first-solution time exceeds "
             "3.6x BTIT*'s (the paper's DI headline)"),
}
CLAIMS = [DOORS]

BELOW_RANGE = -INF  # p* < every parameter value measured
ABOVE_RANGE = INF  # p* >= every parameter value measured


class FamilyError(ValueError):
    """Family trials that cannot be analysed; the message names the field."""


def first_time(trial):
    first = trial.get("first_solution") or {}
    if trial.get("status") == "solved" and first.get("time") is not None:
        return float(first["time"])
    return INF


def worlds_of(trials, claim):
    """{parameter: {seed: {label: [first-solution times]}}} of the claim's family and labels."""
    grouped = {}
    for t in trials:
        world = t.get("world")
        if not isinstance(world, dict) or world.get("family") != claim["family"]:
            continue
        if t.get("label") not in (claim["numerator"], claim["denominator"]):
            continue
        parameter, seed = world.get("parameter"), world.get("seed")
        if not isinstance(parameter, (int, float)) or isinstance(parameter, bool):
            raise FamilyError(f"trial {t.get('label')!r} {t.get('trial')!r}: field "
                              f"'world.parameter': expected a number, got {parameter!r}")
        if not isinstance(seed, int) or isinstance(seed, bool):
            raise FamilyError(f"trial {t.get('label')!r} {t.get('trial')!r}: field "
                              f"'world.seed': expected an integer, got {seed!r}")
        labels = grouped.setdefault(float(parameter), {}).setdefault(seed, {})
        labels.setdefault(t["label"], []).append(first_time(t))
    return grouped


def pdt_median(values):
    """The median at 0-based index ceil(0.5 (n - 1)) (docs/ARCHITECTURE.md, Statistics)."""
    ordered = sorted(values)
    return ordered[math.ceil(0.5 * (len(ordered) - 1))]


def ratio_of_medians(numerator, denominator):
    a, b = pdt_median(numerator), pdt_median(denominator)
    if math.isinf(a) and math.isinf(b):
        return math.nan
    if b == 0:
        return INF
    return a / b


def threshold_of(parameters, ratios, threshold):
    """p* of ratios R at the parameter values (already ordered in the claim's direction)."""
    k = 0
    while k < len(ratios) and not math.isnan(ratios[k]) and ratios[k] >= threshold:
        k += 1
    if k == 0:
        return BELOW_RANGE
    if k == len(ratios):
        return ABOVE_RANGE
    inside, outside = ratios[k - 1], ratios[k]
    if math.isinf(inside) or math.isnan(outside) or outside <= 0:
        return parameters[k - 1]
    fraction = (math.log(inside) - math.log(threshold)) / (math.log(inside) - math.log(outside))
    return parameters[k - 1] + fraction * (parameters[k] - parameters[k - 1])


def family_claim(trials, claim, confidence=0.95, samples=FAMILY_SAMPLES, seed=FAMILY_SEED):
    """The claim's test on trial records (any mix; only the family's are read). Returns a dict:
    rows [(parameter, worlds, trials of numerator, trials of denominator, R, low, high)] in the
    claim's direction, threshold (p*, low, high), verdict, and the claim itself."""
    import numpy as np

    grouped = worlds_of(trials, claim)
    if claim["direction"] != "below":
        raise FamilyError(f"claim {claim['id']}: direction {claim['direction']!r} unknown")
    parameters = sorted(grouped)
    num, den = claim["numerator"], claim["denominator"]
    # Per parameter value: its worlds (sorted by seed), each with both labels' times.
    worlds = []
    for p in parameters:
        complete = [grouped[p][s] for s in sorted(grouped[p])
                    if grouped[p][s].get(num) and grouped[p][s].get(den)]
        worlds.append(complete)
    if not parameters or not all(worlds):
        return {"claim": claim, "rows": [], "threshold": None,
                "verdict": "not measured" if not parameters else
                "too few worlds (a width without both planners' trials)"}
    pooled = [([x for w in ws for x in w[num]], [x for w in ws for x in w[den]]) for ws in worlds]
    point_ratios = [ratio_of_medians(a, b) for a, b in pooled]
    point = threshold_of(parameters, point_ratios, claim["threshold"])

    rng = np.random.default_rng(seed)
    boot = np.empty((samples, len(parameters)))
    for j, ws in enumerate(worlds):
        picks = rng.integers(0, len(ws), size=(samples, len(ws)))
        for b in range(samples):
            chosen = [ws[i] for i in picks[b]]
            boot[b, j] = ratio_of_medians([x for w in chosen for x in w[num]],
                                          [x for w in chosen for x in w[den]])
    thresholds = np.array([threshold_of(parameters, list(row), claim["threshold"])
                           for row in boot])
    alpha = 1.0 - confidence

    def quantiles(values):
        values = values[~np.isnan(values)]
        if len(values) < samples / 2:
            return None, None
        low, high = np.quantile(values, [alpha / 2, 1 - alpha / 2], method="inverted_cdf")
        return float(low), float(high)

    low, high = quantiles(thresholds)
    rows = []
    for j, p in enumerate(parameters):
        r_low, r_high = quantiles(boot[:, j])
        rows.append((p, len(worlds[j]), len(pooled[j][0]), len(pooled[j][1]), point_ratios[j],
                     r_low, r_high))
    few = (min(len(ws) for ws in worlds) < MIN_WORLDS
           or min(min(len(a), len(b)) for a, b in pooled) < MIN_TRIALS)
    if few:
        verdict = (f"too few worlds or trials (fewer than {MIN_WORLDS} worlds or "
                   f"{MIN_TRIALS} trials per planner at a width)")
    elif low is None:
        verdict = "undecided (too few solved trials)"
    elif low > BELOW_RANGE and high == ABOVE_RANGE:
        verdict = "holds at every width measured"
    elif low > BELOW_RANGE:
        verdict = (f"holds below {fmt_threshold(point)} m [{fmt_threshold(low)}, "
                   f"{fmt_threshold(high)}]")
    elif high == BELOW_RANGE:
        verdict = "does not hold in the range measured"
    else:
        verdict = "undecided"
    return {"claim": claim, "rows": rows, "threshold": (point, low, high), "verdict": verdict}


def fmt_threshold(value):
    if value is None:
        return "?"
    if value == BELOW_RANGE:
        return "below the range"
    if value == ABOVE_RANGE:
        return "above the range"
    return f"{value:.2f}"
