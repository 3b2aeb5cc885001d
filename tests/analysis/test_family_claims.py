"""Tests of analysis/family_claims.py: the door-family claim's threshold, its bootstrap interval
over worlds and its verdicts, on synthetic family trials with a known answer.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import math
import os
import random
import sys
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import family_claims as fc  # noqa: E402


def trial(label, width, seed, k, time):
    solved = time is not None and math.isfinite(time)
    return {"label": label, "trial": k, "status": "solved" if solved else "unsolved",
            "first_solution": {"time": time, "cost": 30.0} if solved else None,
            "world": {"family": "doors", "parameter": width, "seed": seed}}


def family(factors, worlds=8, trials=6, spread=0.1, seed=1):
    """Trials of BTIT* (10 ms) and ABIT* (factor x 10 ms) at each door width, each world its own
    speed (one log-normal draw shared by both planners) and each trial its own noise."""
    rng = random.Random(seed)
    out = []
    for width, factor in factors.items():
        for s in range(worlds):
            world = math.exp(rng.gauss(0, 0.3))
            for k in range(trials):
                out.append(trial("BTIT*", width, s, k, 0.010 * world * math.exp(rng.gauss(0, spread))))
                abit = math.inf if factor == math.inf else 0.010 * factor * world * math.exp(
                    rng.gauss(0, spread))
                out.append(trial("ABIT*", width, s, k, abit))
    return out


class Threshold(unittest.TestCase):
    def test_crossing_interpolates_in_log_ratio(self):
        # 4.5 at 0.6 m, 3.0 at 0.8 m: log(4.5/3.6) / log(4.5/3) = 0.5503 of the way.
        p = fc.threshold_of([0.5, 0.6, 0.8, 1.1], [6.0, 4.5, 3.0, 1.0], 3.6)
        self.assertAlmostEqual(p, 0.6 + 0.2 * math.log(4.5 / 3.6) / math.log(1.5), places=12)

    def test_outside_the_range_and_undefined_ratios(self):
        self.assertEqual(fc.threshold_of([0.5, 0.6], [2.0, 1.0], 3.6), fc.BELOW_RANGE)
        self.assertEqual(fc.threshold_of([0.5, 0.6], [9.0, 4.0], 3.6), fc.ABOVE_RANGE)
        # Both planners failing at the narrowest doors: no evidence for the claim there.
        self.assertEqual(fc.threshold_of([0.5, 0.6], [math.nan, 9.0], 3.6), fc.BELOW_RANGE)
        # ABIT* never solving behind 0.5 m doors: the crossing is taken at 0.5 m.
        self.assertEqual(fc.threshold_of([0.5, 0.6], [math.inf, 1.0], 3.6), 0.5)
        # The first value below the threshold ends the regime, even if a later one is above it.
        self.assertEqual(fc.threshold_of([0.5, 0.6, 0.8], [5.0, 3.6 ** 2 / 5.0, 9.0], 3.6),
                         0.55)


class FamilyClaim(unittest.TestCase):
    def test_known_crossing_is_recovered_with_an_interval_around_it(self):
        factors = {0.5: 8.0, 0.6: 4.5, 0.8: 3.0, 1.1: 1.5, 1.6: 1.0}
        result = fc.family_claim(family(factors), fc.DOORS)
        point, low, high = result["threshold"]
        truth = 0.6 + 0.2 * math.log(4.5 / 3.6) / math.log(1.5)
        self.assertLess(abs(point - truth), 0.05)
        self.assertLess(low, truth)
        self.assertGreater(high, truth)
        self.assertGreater(low, 0.5)  # every resample reaches 3.6x at the narrowest doors
        self.assertLess(high, 0.8)
        self.assertTrue(result["verdict"].startswith("holds below "), result["verdict"])
        widths = [row[0] for row in result["rows"]]
        self.assertEqual(widths, sorted(factors))
        row = result["rows"][0]
        self.assertEqual(row[1:4], (8, 48, 48))  # worlds, trials of ABIT*, of BTIT*
        self.assertLess(abs(row[4] - 8.0), 0.8)

    def test_ratio_below_the_threshold_everywhere_does_not_hold(self):
        result = fc.family_claim(family({0.5: 1.5, 0.8: 1.2, 1.1: 1.0}), fc.DOORS)
        self.assertEqual(result["threshold"][0], fc.BELOW_RANGE)
        self.assertEqual(result["threshold"][2], fc.BELOW_RANGE)
        self.assertEqual(result["verdict"], "does not hold in the range measured")

    def test_ratio_above_the_threshold_everywhere(self):
        result = fc.family_claim(family({0.5: math.inf, 0.8: 9.0}), fc.DOORS)
        self.assertEqual(result["threshold"][1:], (fc.ABOVE_RANGE, fc.ABOVE_RANGE))
        self.assertEqual(result["verdict"], "holds at every width measured")

    def test_too_few_worlds_or_trials_give_no_verdict(self):
        few_worlds = fc.family_claim(family({0.5: 8.0, 0.8: 1.0}, worlds=3, trials=20),
                                     fc.DOORS)
        self.assertTrue(few_worlds["verdict"].startswith("too few worlds"), few_worlds["verdict"])
        self.assertIsNotNone(few_worlds["threshold"])  # the numbers are still shown
        few_trials = fc.family_claim(family({0.5: 8.0, 0.8: 1.0}, worlds=5, trials=2), fc.DOORS)
        self.assertTrue(few_trials["verdict"].startswith("too few worlds"))

    def test_other_families_and_fixed_worlds_are_ignored_and_results_are_reproducible(self):
        trials = family({0.5: 8.0, 0.8: 1.0})
        other = [dict(t, world=dict(t["world"], family="corridors")) for t in trials[:50]]
        fixed = [{k: v for k, v in t.items() if k != "world"} for t in trials[:50]]
        a = fc.family_claim(trials, fc.DOORS)
        b = fc.family_claim(other + trials + fixed, fc.DOORS)
        self.assertEqual(a, b)
        self.assertEqual(fc.family_claim([], fc.DOORS)["verdict"], "not measured")

    def test_bad_world_objects_name_the_field(self):
        bad = trial("BTIT*", "wide", 1, 0, 0.01)
        with self.assertRaises(fc.FamilyError) as caught:
            fc.family_claim([bad], fc.DOORS)
        self.assertIn("world.parameter", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
