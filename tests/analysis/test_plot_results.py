"""Tests of analysis/plot_results.py: cost and success over time, CSV, figures, bad input.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import contextlib
import csv
import io
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLOT = os.path.join(ROOT, "analysis", "plot_results.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import plot_results as pr  # noqa: E402
import summarize as sm  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def trial(label, improvements=(), limit=1.0):
    """A trial record; solved when it has improvements [(time, cost), ...]."""
    events = [{"time": t, "cost": c} for t, c in improvements]
    return {
        "label": label,
        "planner": "x",
        "status": "solved" if events else "unsolved",
        "time_limit": limit,
        "improvements": events,
        "first_solution": events[0] if events else None,
        "final_cost": events[-1]["cost"] if events else None,
        "_source": "test",
    }


def curves_at(trials, times, confidence=0.95):
    import numpy as np

    return pr.curves(trials, np.array(times), confidence)


class Grid(unittest.TestCase):
    def test_multiples_of_the_resolution_up_to_the_limit(self):
        points = list(pr.grid(0.1, 1.0))
        self.assertEqual(len(points), 10)
        self.assertAlmostEqual(points[0], 0.1)
        self.assertEqual(points[2], 0.3)  # rounded to a nanosecond, as btit export-ompl
        self.assertEqual(points[-1], 1.0)

    def test_the_limit_is_appended_when_not_a_multiple(self):
        points = list(pr.grid(0.3, 1.0))
        self.assertEqual(len(points), 4)
        self.assertAlmostEqual(points[2], 0.9)
        self.assertEqual(points[3], 1.0)


class LogGrid(unittest.TestCase):
    def test_log_spaced_from_t_min_to_the_limit_with_the_asked_density(self):
        import numpy as np

        points = pr.log_grid(1e-3, 2.0, 40)
        self.assertAlmostEqual(points[0], 1e-3)
        self.assertEqual(points[-1], 2.0)
        ratios = points[1:] / points[:-1]
        self.assertTrue(np.all(ratios > 1.0))
        self.assertAlmostEqual(float(np.max(ratios)), float(np.min(ratios)), places=4)
        decades = math.log10(2.0 / 1e-3)
        self.assertGreaterEqual(len(points), 40 * decades)

    def test_first_solutions_of_5_and_20_ms_fall_on_different_steps(self):
        # On the 0.01 s grid both show first at t = 0.01 s (and 20 ms at 0.02 s); on the log
        # grid each appears within 6% of its own time.
        trials = [trial("A", [(0.005, 10.0)]), trial("A", [(0.005, 10.0)]),
                  trial("A", [(0.020, 5.0)])]
        times = pr.log_grid(1e-3, 1.0, 40)
        c = curves_at(trials, times)
        first = [t for t, m in zip(c["t"], c["median"]) if math.isfinite(m)][0]
        self.assertTrue(0.005 <= first < 0.005 * 1.06, first)
        coarse = curves_at(trials, pr.grid(0.01, 1.0))
        self.assertEqual([t for t, m in zip(coarse["t"], coarse["median"])
                          if math.isfinite(m)][0], 0.01)

    def test_bad_t_min_is_an_input_error(self):
        with self.assertRaises(pr.InputError):
            pr.log_grid(3.0, 2.0, 10)


class Colours(unittest.TestCase):
    def test_each_planner_keeps_its_colour_whatever_the_label_order(self):
        a = [("x", None, {"planner": "abitstar"}), ("y", None, {"planner": "btitstar"})]
        b = [("y", None, {"planner": "btitstar"}), ("z", None, {"planner": "eitstar"}),
             ("x", None, {"planner": "abitstar"})]
        ca, cb = pr.colours_of(a), pr.colours_of(b)
        self.assertEqual(ca["x"], cb["x"])
        self.assertEqual(ca["y"], cb["y"])
        self.assertEqual(ca["y"], pr.PLANNER_COLOURS["btitstar"])

    def test_an_ablation_of_one_planner_gets_distinct_colours(self):
        series = [(f"c{k}", None, {"planner": "btitstar"}) for k in range(4)]
        self.assertEqual(len(set(pr.colours_of(series).values())), 4)


class CostOverTime(unittest.TestCase):
    def setUp(self):
        self.trials = [
            trial("A", [(0.15, 10.0), (0.55, 8.0)]),
            trial("A", [(0.25, 12.0), (0.65, 7.0)]),
            trial("A", [(0.35, 9.0)]),
            trial("A"),
        ]

    def test_cost_is_the_best_so_far_and_infinite_before_the_first_solution(self):
        costs = pr.cost_matrix(self.trials, [0.1, 0.15, 0.2, 0.6, 1.0])
        self.assertEqual(list(costs[0]), [math.inf, 10.0, 10.0, 8.0, 8.0])  # event at t counts
        self.assertEqual(list(costs[1]), [math.inf, math.inf, math.inf, 12.0, 7.0])
        self.assertTrue(all(math.isinf(c) for c in costs[3]))

    def test_median_is_infinite_until_more_than_half_solved(self):
        # n = 4: median at index ceil(1.5) = 2, the third smallest.
        c = curves_at(self.trials, [0.1, 0.2, 0.3, 0.4, 0.6, 0.7])
        self.assertEqual(c["success"], [0.0, 0.25, 0.5, 0.75, 0.75, 0.75])
        self.assertTrue(all(math.isinf(m) for m in c["median"][:3]))  # exactly half: still inf
        self.assertEqual(c["median"][3:], [12.0, 12.0, 9.0])  # {10,12,9,inf} {8,12,9} {8,7,9}

    def test_unsolved_status_is_infinite_even_with_improvements(self):
        # As summarize.py: only "solved" trials have a cost.
        overran = trial("A", [(0.1, 1.0)])
        overran["status"] = "overran"
        self.assertTrue(math.isinf(pr.cost_matrix([overran], [0.5])[0][0]))

    def test_median_index_and_interval_at_a_grid_time_for_100_trials(self):
        rng = random.Random(3)
        costs = [100.0 + i for i in range(100)]
        rng.shuffle(costs)
        trials = [trial("A", [(0.05, c + 50), (0.08, c)]) for c in costs]
        at95 = curves_at(trials, [0.1], 0.95)
        at99 = curves_at(trials, [0.1], 0.99)
        # docs/ARCHITECTURE.md (Statistics): n = 100, 95% -> indices 40..60, 99% -> 37..63 of the
        # sorted values.
        self.assertEqual((at95["median"][0], at95["lower"][0], at95["upper"][0]),
                         (150.0, 140.0, 160.0))
        self.assertEqual((at99["median"][0], at99["lower"][0], at99["upper"][0]),
                         (150.0, 137.0, 163.0))
        self.assertEqual(at95["median"][0], sm.median_interval(costs, 0.95)[0])

    def test_interval_matches_summarize_with_infinite_values(self):
        rng = random.Random(5)
        trials = []
        for _ in range(30):
            if rng.random() < 0.3:
                trials.append(trial("A"))
            else:
                t0 = rng.uniform(0.0, 0.9)
                trials.append(trial("A", [(t0, rng.uniform(20, 40)), (t0 + 0.05, rng.uniform(5, 20))]))
        times = [0.2, 0.5, 1.0]
        c = curves_at(trials, times)
        for k, t in enumerate(times):
            column = pr.cost_matrix(trials, [t])[:, 0].tolist()
            self.assertEqual((c["median"][k], c["lower"][k], c["upper"][k]),
                             sm.median_interval(column, 0.95))

    def test_too_few_trials_leave_the_interval_undefined(self):
        c = curves_at([trial("A", [(0.1, 3.0)])] * 3, [0.5])
        self.assertEqual(c["median"], [3.0])
        self.assertEqual((c["lower"], c["upper"]), ([None], [None]))

    def test_success_interval_is_clopper_pearson(self):
        trials = [trial("A", [(0.1 * (i + 1), 5.0)]) for i in range(7)] + [trial("A")] * 13
        c = curves_at(trials, [0.35, 1.0], 0.95)
        self.assertEqual(c["success"], [3 / 20, 7 / 20])
        self.assertEqual((c["success_lower"][0], c["success_upper"][0]),
                         sm.clopper_pearson(3, 20, 0.95))
        self.assertEqual((c["success_lower"][1], c["success_upper"][1]),
                         sm.clopper_pearson(7, 20, 0.95))


class CommandLine(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def results(self, name, trials, resolution=0.1, lines=None, count=None):
        path = os.path.join(self.dir, name)
        descriptor = {"name": name, "cost_resolution": resolution}
        if count is not None:
            descriptor["trials"] = count
        if not trials:
            descriptor["planners"] = [{"label": "A", "planner": "x"}]
        results_fixture.write_results(
            path, [{k: v for k, v in t.items() if k != "_source"} for t in trials], descriptor,
            raw_lines=[line + "\n" for line in lines or []])
        return path

    def main(self, *args):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            status = pr.main([str(a) for a in args])
        return status, err.getvalue()

    def read_csv(self, path):
        with open(path, newline="") as f:
            return list(csv.DictReader(f))

    def sample(self):
        return ([trial("A", [(0.15, 10.0), (0.55, 8.0)]), trial("A", [(0.25, 12.0)]),
                 trial("A", [(0.35, 9.0)]), trial("A")]
                + [trial("B", [(0.05, 20.0)])] * 2)

    def test_log_time_plots_on_a_log_spaced_grid(self):
        d = self.results("r", self.sample())
        png, table = (os.path.join(self.dir, "out", n) for n in ("g.png", "g.csv"))
        status, err = self.main(d, "-o", png, "--csv", table, "--log-time", "--per-decade", "10",
                                "--t-min", "0.01")
        self.assertEqual(status, 0, err)
        times = [float(r["t"]) for r in self.read_csv(table) if r["label"] == "A"]
        self.assertEqual(len(times), 21)  # two decades, 10 per decade, both ends
        self.assertAlmostEqual(times[0], 0.01)
        self.assertAlmostEqual(times[10], 0.1, places=9)
        status, err = self.main(d, "-o", png, "--log-time", "--t-min", "0")
        self.assertEqual(status, 2)
        self.assertIn("--t-min", err)

    def test_png_svg_and_csv(self):
        d = self.results("r", self.sample())
        png, svg, table = (os.path.join(self.dir, "out", n) for n in ("f.png", "f.svg", "f.csv"))
        status, err = self.main(d, "-o", png, "-o", svg, "--csv", table, "--title", "T")
        self.assertEqual(status, 0, err)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 10000)
        with open(svg) as f:
            self.assertIn("<svg", f.read(2000))
        rows = self.read_csv(table)
        self.assertEqual(list(rows[0]), pr.CSV_FIELDS)
        self.assertEqual([r["label"] for r in rows], ["A"] * 10 + ["B"] * 10)
        a = {round(float(r["t"]), 6): r for r in rows if r["label"] == "A"}
        self.assertEqual(a[0.3]["median"], "inf")
        self.assertEqual(float(a[0.4]["median"]), 12.0)
        self.assertEqual(float(a[0.6]["median"]), 12.0)  # {8, 12, 9, inf}
        self.assertEqual(float(a[0.4]["success"]), 0.75)
        self.assertEqual(a[0.4]["lower"], "")  # n = 4 is too few for a 95% interval
        low, high = sm.clopper_pearson(3, 4, 0.95)
        self.assertAlmostEqual(float(a[0.4]["success_lower"]), low, places=12)
        self.assertAlmostEqual(float(a[0.4]["success_upper"]), high, places=12)
        self.assertEqual(sorted(os.listdir(os.path.join(self.dir, "out"))),
                         ["f.csv", "f.png", "f.svg"])  # no temporary files left

    def test_the_legend_says_which_labels_have_too_few_trials_for_a_band(self):
        d = self.results("r", self.sample() + [trial("C", [(0.1, 5.0)])] * 7)
        svg = os.path.join(self.dir, "out", "legend.svg")
        matplotlib.rcParams["svg.fonttype"] = "none"  # text stays text
        status, err = self.main(d, "-o", svg)
        self.assertEqual(status, 0, err)
        with open(svg) as f:
            text = f.read()
        # A (4 trials) and B (2) have no band, C (7) has one: the axis still claims the band.
        self.assertIn("A: n too small for a 95% interval; n &gt;= 7 gives one", text)
        self.assertIn("B: n too small for a 95% interval; n &gt;= 7 gives one", text)
        self.assertNotIn("C: n too small", text)
        self.assertIn("median solution cost (95% CI)", text)
        few = self.results("few", self.sample())
        status, err = self.main(few, "-o", svg)
        self.assertEqual(status, 0, err)
        with open(svg) as f:
            text = f.read()
        self.assertIn("median solution cost (no interval)", text)
        self.assertNotIn("(95% CI)</text>", text.split("success rate")[0])

    def test_resolution_and_labels_select_and_order(self):
        d = self.results("r", self.sample())
        table = os.path.join(self.dir, "t.csv")
        status, err = self.main(d, "-o", os.path.join(self.dir, "f.png"), "--csv", table,
                                "--resolution", "0.25", "--labels", "B,A")
        self.assertEqual(status, 0, err)
        rows = self.read_csv(table)
        self.assertEqual([r["label"] for r in rows], ["B"] * 4 + ["A"] * 4)
        self.assertEqual([float(r["t"]) for r in rows[:4]], [0.25, 0.5, 0.75, 1.0])

    def test_directories_are_merged(self):
        # Shards of one experiment: the same descriptor, each trial in one of them.
        trials, counts = [], {}
        for t in self.sample():
            trials.append(dict(t, trial=counts.get(t["label"], 0)))
            counts[t["label"]] = trials[-1]["trial"] + 1
        one = self.results("one", trials[:2] + trials[4:5], count=4)
        two = self.results("two", trials[2:4] + trials[5:], count=4)
        whole = self.results("whole", trials, count=4)
        merged, single = (os.path.join(self.dir, n) for n in ("m.csv", "s.csv"))
        self.assertEqual(self.main(one, two, "-o", os.path.join(self.dir, "m.png"),
                                   "--csv", merged)[0], 0)
        self.assertEqual(self.main(whole, "-o", os.path.join(self.dir, "s.png"),
                                   "--csv", single)[0], 0)
        self.assertEqual(self.read_csv(merged), self.read_csv(single))

    def test_time_limit_conflict_names_both(self):
        one = self.results("one", [trial("A", [(0.1, 1.0)], limit=1.0)])
        two = self.results("two", [trial("A", [(0.1, 1.0)], limit=2.0)])
        out = os.path.join(self.dir, "f.png")
        status, err = self.main(one, two, "-o", out)
        self.assertEqual(status, 2)
        for needle in ("'A'", "1.0 s", "2.0 s", os.path.join(one, "trials.jsonl:1"),
                       os.path.join(two, "trials.jsonl:1")):
            self.assertIn(needle, err)
        self.assertFalse(os.path.exists(out))

    def test_a_trial_recorded_twice_is_an_error(self):
        records = [dict(trial("A", [(0.1, 1.0)]), trial=k) for k in range(2)]
        one = self.results("one", records)
        status, err = self.main(one, one, "-o", os.path.join(self.dir, "f.png"))
        self.assertEqual(status, 2)
        self.assertIn("trial 0 recorded twice", err)
        self.assertIn(os.path.join(one, "trials.jsonl:1"), err)
        self.assertEqual(self.main(one, "-o", os.path.join(self.dir, "f.png"))[0], 0)

    def assertBadInput(self, args, *needles):
        out = os.path.join(self.dir, "bad", "f.png")
        table = os.path.join(self.dir, "bad", "f.csv")
        status, err = self.main(*args, "-o", out, "--csv", table)
        self.assertEqual(status, 2, err)
        self.assertIn("plot_results.py: error:", err)
        for needle in needles:
            self.assertIn(needle, err)
        leftovers = os.listdir(os.path.dirname(out)) if os.path.isdir(os.path.dirname(out)) else []
        self.assertEqual(leftovers, [])

    def test_bad_inputs_exit_2_and_write_nothing(self):
        good = [trial("A", [(0.1, 1.0)])]
        missing = os.path.join(self.dir, "nowhere")
        self.assertBadInput([missing], missing, "no such results directory")
        empty = self.results("empty", [])
        self.assertBadInput([empty], "no trials", empty)
        bad = self.results("badjson", good, lines=["{not json"])
        self.assertBadInput([bad], os.path.join(bad, "trials.jsonl") + ":2", "malformed record")
        scalar = self.results("scalar", good, lines=["5"])
        self.assertBadInput([scalar], os.path.join(scalar, "trials.jsonl") + ":2",
                            "a trial record must be a JSON object")
        nolabel = self.results("nolabel", good, lines=['{"status": "solved"}'])
        self.assertBadInput([nolabel], ":2: label: required field is missing")
        broken = trial("A", [(0.1, 1.0)])
        broken["improvements"] = [{"time": 0.1}]
        noimp = self.results("noimp", [broken])
        self.assertBadInput([noimp], os.path.join(noimp, "trials.jsonl") + ":1",
                            "improvements[0].cost: required field is missing")
        nolimit = dict(good[0], time_limit=None)
        nl = self.results("nolimit", [nolimit])
        self.assertBadInput([nl], "time_limit: must be a number, got null")
        ok = self.results("ok", good)
        self.assertBadInput([ok, "--labels", "A,Z"], "--labels", "'Z'", "A")
        os.remove(os.path.join(ok, "descriptor.json"))
        self.assertBadInput([ok], "descriptor.json", "missing")
        coarse = self.results("coarse", good, resolution=0.2)
        fine = self.results("fine", good, resolution=0.1)
        self.assertBadInput([coarse, fine], "cost_resolution", "0.2", "0.1")

    def test_bad_extension_and_real_exit_status(self):
        d = self.results("r", self.sample())
        p = subprocess.run([sys.executable, PLOT, d, "-o", os.path.join(self.dir, "f.gif")],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 2)
        self.assertIn("f.gif", p.stderr)
        self.assertIn("unsupported extension", p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        p = subprocess.run([sys.executable, PLOT, os.path.join(self.dir, "none"), "-o",
                            os.path.join(self.dir, "f.png")], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(p.returncode, 2)
        self.assertIn("no such results directory", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    unittest.main()
