"""Tests of analysis/families.py: the declared family studies, the ratio of medians with its
bootstrap over worlds, the ranges where a claim holds, the trend, the tables and figures, the
report's family section, a small real run.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import glob
import json
import math
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import families  # noqa: E402
import report  # noqa: E402
import results_fixture  # noqa: E402

SMALL_RUN = os.path.join(ROOT, "tests", "analysis", "data", "families_small")


def trial(label, k, world, first, final):
    solved = first is not None
    events = [{"time": first, "cost": final * 1.5}, {"time": 2 * first, "cost": final}] \
        if solved else []
    return {"label": label, "planner": "btitstar", "trial": k, "time_limit": 2.0,
            "status": "solved" if solved else "unsolved", "improvements": events,
            "first_solution": events[0] if solved else None,
            "final_cost": final if solved else None, "world": world}


def synthetic(family="clutter", values=(0.05, 0.1, 0.15, 0.2, 0.25), worlds=10, trials=3,
              factor=None, seed=5, spread=0.8, noise=0.1):
    """Trials of BTIT* and a lazy variant whose first-solution time is factor(p) times BTIT*'s
    on the same world; each world has its own difficulty (lognormal, `spread`), each trial its
    own noise. Returns (records, descriptor)."""
    rng = random.Random(seed)
    factor = factor or (lambda p: 3.0 if p < 0.12 else 1.0 if p < 0.18 else 0.3)
    records, generated, k = [], [], 0
    for p in values:
        for s in range(1, worlds + 1):
            generated.append({"parameter": p, "seed": s, "discarded": s % 2, "digest": "0" * 16})
            base = 0.01 * math.exp(rng.gauss(0, spread))
            world = {"family": family, "parameter": p, "seed": s}
            for _ in range(trials):
                for label, scale in (("BTIT*", 1.0), ("BTIT* edge_evaluation=lazy", factor(p))):
                    time = base * scale * math.exp(rng.gauss(0, noise))
                    records.append(trial(label, k, world, time, 25 + rng.random()))
                k += 1
    descriptor = {"name": "synthetic", "time": 2.0, "trials": trials, "cost_resolution": 0.01,
                  "problem_source": "x (family)",
                  "problem": {"family": family, "system": "double_integrator_2d", "dimension": 2,
                              "parameters": list(values), "worlds": worlds, "first_seed": 1,
                              "generated": generated}}
    return records, descriptor


def write_experiment(root, name, records, descriptor):
    """A results directory of records (completed as btit writes them: results_fixture)."""
    directory = os.path.join(root, name)
    results_fixture.write_results(directory, records, dict(descriptor, name=name), packed=True)
    return directory


LAZY = next(c for c in families.DI_COMPARISONS if c["id"] == "lazy")


class Curve(unittest.TestCase):
    def test_the_claim_holds_where_the_effect_is_and_is_reversed_where_it_turns(self):
        records, _ = synthetic()
        result = families.curve(families.worlds_of("s", records), LAZY, 0.95)
        standing = [(r["parameter"], r["standing"]) for r in result["rows"]]
        self.assertEqual(standing, [(0.05, "holds"), (0.1, "holds"), (0.15, "undecided"),
                                    (0.2, "reversed"), (0.25, "reversed")])
        self.assertEqual(families.range_text("clutter", result["rows"]),
                         "holds at 0.05, 0.1; reversed at 0.2, 0.25; undecided at 0.15")
        for row in result["rows"]:
            self.assertEqual(row["worlds"], 10)
            self.assertEqual(row["n"], (30, 30))
            self.assertLess(row["low"], row["ratio"])
            self.assertGreater(row["high"], row["ratio"])
        self.assertAlmostEqual(result["level"], 1 - 0.05 / 5)
        factor, low, high, direction = result["trend"]
        self.assertEqual(direction, "falls")
        self.assertLess(high, 1.0)
        self.assertLess(low, factor)

    def test_no_effect_is_undecided_everywhere_and_has_no_trend(self):
        records, _ = synthetic(factor=lambda p: 1.0, seed=9)
        result = families.curve(families.worlds_of("s", records), LAZY, 0.95)
        self.assertEqual({r["standing"] for r in result["rows"]}, {"undecided"})
        self.assertEqual(result["trend"][3], "no trend")

    def test_medians_are_the_pooled_medians_of_each_value(self):
        # statistics.median_high is PDT's median (index ceil((n - 1) / 2)): an independent
        # recomputation per (family, parameter) and configuration.
        records, _ = synthetic(seed=2)
        result = families.curve(families.worlds_of("s", records), LAZY, 0.95)
        for row in result["rows"]:
            times = {label: [r["first_solution"]["time"] for r in records
                             if r["label"] == label and r["world"]["parameter"] == row["parameter"]]
                     for label in ("BTIT*", "BTIT* edge_evaluation=lazy")}
            expected = (statistics.median_high(times["BTIT* edge_evaluation=lazy"])
                        / statistics.median_high(times["BTIT*"]))
            self.assertAlmostEqual(row["ratio"], expected, places=12)

    def test_worlds_not_trials_are_the_unit_of_replication(self):
        # The effect differs from world to world. Ten times the trials on the same ten worlds
        # say nothing more about the distribution of worlds: the interval over worlds keeps its
        # width, while one that (wrongly) took every trial as independent would shrink.
        rng = random.Random(8)
        effects = {s: 2.0 * math.exp(rng.gauss(0, 0.6)) for s in range(1, 11)}

        def at(copies):
            records, k = [], 0
            for s in range(1, 11):
                world = {"family": "clutter", "parameter": 0.1, "seed": s}
                for _ in range(3 * copies):
                    noise = math.exp(rng.gauss(0, 0.05))
                    records.append(trial("BTIT*", k, world, 0.01 * noise, 25.0))
                    records.append(trial("BTIT* edge_evaluation=lazy", k, world,
                                         0.01 * effects[s] * noise, 25.0))
                    k += 1
            return records

        widths = []
        for copies in (1, 10):
            records = at(copies)
            row = families.curve(families.worlds_of("s", records), LAZY, 0.95)["rows"][0]
            _, low, high = report.median_ratio_interval(
                [families.metric_value(r, "initial_time") for r in records if r["label"] != "BTIT*"],
                [families.metric_value(r, "initial_time") for r in records if r["label"] == "BTIT*"],
                0.95)
            widths.append((math.log(row["high"] / row["low"]), math.log(high / low)))
        (worlds_few, trials_few), (worlds_many, trials_many) = widths
        self.assertGreater(worlds_many, 0.7 * worlds_few)
        self.assertLess(trials_many, 0.5 * trials_few)

    def test_unsolved_trials_are_infinite_and_too_few_worlds_decide_nothing(self):
        records, _ = synthetic(worlds=4, seed=3)
        for r in records:
            if r["label"] != "BTIT*" and r["world"]["parameter"] == 0.05:
                r.update(status="unsolved", first_solution=None, final_cost=None)
        rows = families.curve(families.worlds_of("s", records), LAZY, 0.95)["rows"]
        self.assertTrue(math.isinf(rows[0]["ratio"]))
        self.assertEqual({r["standing"] for r in rows}, {"too few"})

    def test_a_record_without_its_world_is_refused_by_name(self):
        records, _ = synthetic(worlds=2, values=(0.1,))
        records[3]["_source"] = "x/trials.jsonl:4"
        del records[3]["world"]
        with self.assertRaisesRegex(families.FamilyError, r"x/trials.jsonl:4: field 'world'"):
            families.worlds_of("s", records)


class Declarations(unittest.TestCase):
    """The declared analysis belongs to the committed descriptors, and names today's worlds."""

    def test_every_family_descriptor_is_declared_with_its_configurations(self):
        paths = sorted(glob.glob(os.path.join(ROOT, "experiments", "families", "*.json")))
        self.assertEqual(len(paths), len(families.STUDIES))
        for path in paths:
            with open(path) as f:
                descriptor = json.load(f)
            study = families.STUDIES[descriptor["name"]]
            self.assertEqual(os.path.join(ROOT, study["descriptor"]), path)
            self.assertEqual(descriptor["problem"]["family"], study["family"])
            labels = [p["label"] for p in descriptor["planners"]]
            self.assertEqual(labels[0], "BTIT*", "the paper's BTIT* first")
            used = set()
            for c in study["comparisons"]:
                self.assertIn(c["numerator"], labels, c["id"])
                self.assertIn(c["denominator"], labels, c["id"])
                self.assertIn(c["claim"], families.OPPOSITE)
                used |= {c["numerator"], c["denominator"]}
            self.assertEqual(used, set(labels), "every configuration is in some comparison")

    def test_today_names_configurations_of_todays_descriptors(self):
        named = {}
        for path in glob.glob(os.path.join(ROOT, "experiments", "*", "*.json")):
            with open(path) as f:
                descriptor = json.load(f)
            if isinstance(descriptor, dict) and "planners" in descriptor:
                named[descriptor["name"]] = [p.get("label", p["planner"])
                                             for p in descriptor["planners"]]
        for study in families.STUDIES.values():
            for c in study["comparisons"]:
                experiment, numerator, denominator = c["today"]
                self.assertIn(experiment, named, c["id"])
                self.assertIn(numerator, named[experiment], c["id"])
                self.assertIn(denominator, named[experiment], c["id"])


class Section(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.root)

    def test_the_report_has_the_family_section_and_keeps_it_out_of_the_ablations(self):
        records, descriptor = synthetic()
        write_experiment(self.root, "families-clutter-di", records, descriptor)
        elsewhere = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, elsewhere)
        out = os.path.join(elsewhere, "report.md")
        figures = os.path.join(elsewhere, "figures")
        run = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "report.py"),
                              self.root, "-o", out, "--figures", figures],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        with open(out) as f:
            text = f.read()
        self.assertIn("## World families: which component helps where", text)
        self.assertIn("### `families-clutter-di`", text)
        self.assertNotIn("## Ablations and hypotheses", text)
        self.assertIn("holds at 0.05, 0.1; reversed at 0.2, 0.25; undecided at 0.15", text)
        self.assertIn("| draws discarded (no certified path) | 5 for 10 worlds |", text)
        self.assertIn("### Today's verdicts against the families", text)
        for ext in ("png", "svg"):
            self.assertTrue(os.path.exists(os.path.join(figures, f"families-clutter-di.{ext}")))
        with open(os.path.join(figures, "families-clutter-di.svg")) as f:
            first_svg = f.read()
        os.remove(out)  # the report names its command line: the same one again
        again = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "report.py"),
                                self.root, "-o", out, "--figures", figures],
                               capture_output=True, text=True)
        self.assertEqual(again.returncode, 0, again.stderr)
        with open(out) as f:
            self.assertEqual(f.read(), text, "the same results give the same report")
        with open(os.path.join(figures, "families-clutter-di.svg")) as f:
            self.assertEqual(f.read(), first_svg, "and the same figure")

    def test_an_undeclared_family_experiment_is_analysed_as_exploratory(self):
        records, descriptor = synthetic(values=(0.1, 0.2, 0.3))
        write_experiment(self.root, "my-own-sweep", records, descriptor)
        lines = families.section(report.read_results(self.root), 0.95)
        text = "\n".join(lines)
        self.assertIn("**Exploratory**", text)
        self.assertIn("`BTIT* edge_evaluation=lazy` / `BTIT*`", text)

    def test_without_family_experiments_the_section_is_empty(self):
        self.assertEqual(families.section({}, 0.95), [])

    def test_bad_family_records_exit_2_naming_the_field(self):
        records, descriptor = synthetic(values=(0.1,), worlds=2)
        records[0]["world"] = {"family": "clutter", "parameter": "wide", "seed": 1}
        write_experiment(self.root, "families-clutter-di", records, descriptor)
        out = os.path.join(tempfile.mkdtemp(), "report.md")
        self.addCleanup(shutil.rmtree, os.path.dirname(out))
        run = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "report.py"),
                              self.root, "-o", out], capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        # The shared reader (analysis/trial_records.py) refuses it before families.py sees it.
        self.assertIn("trials.jsonl.gz:1: world.parameter: must be a number, got \"wide\"",
                      run.stderr)
        self.assertNotIn("Traceback", run.stderr)
        self.assertFalse(os.path.exists(out))

    def test_a_small_real_run_regenerates_its_section(self):
        # tests/analysis/data/families_small: `btit run` of a doors sweep (3 widths x 5 worlds x
        # 1 trial of BTIT*, ABIT* and lazy BTIT*, 0.3 s; README.md there says how). Analysed as
        # the declared doors study, beside today's lazy ablation trials rebuilt from its table.
        shutil.copytree(SMALL_RUN, os.path.join(self.root, "families-doors-di"))
        with open(os.path.join(SMALL_RUN, "descriptor.json")) as f:
            descriptor = json.load(f)
        descriptor["name"] = "families-doors-di"
        with open(os.path.join(self.root, "families-doors-di", "descriptor.json"), "w") as f:
            json.dump(descriptor, f)
        os.remove(os.path.join(self.root, "families-doors-di", "README.md"))
        experiments = report.read_results(self.root)
        lines = families.section(experiments, 0.95, None, None, report.median_ratio_interval)
        text = "\n".join(lines)
        self.assertIn("family `doors` (door width 0.6, 1.1, 2)", text)
        trials = experiments["families-doors-di"][2]
        self.assertEqual(len(trials), 45)
        worlds = {(t["world"]["parameter"], t["world"]["seed"]) for t in trials}
        self.assertEqual(len(worlds), 15)
        # The medians table against an independent recomputation.
        for label in ("BTIT*", "ABIT*"):
            for p in (0.6, 1.1, 2.0):
                times = [families.metric_value(t, "initial_time") for t in trials
                         if t["label"] == label and t["world"]["parameter"] == p]
                median = statistics.median_high(times)
                shown = "inf" if math.isinf(median) else f"{1e3 * median:.1f}"
                row = next(line for line in lines if line.startswith(f"| {label} |"))
                self.assertIn(shown, row)


if __name__ == "__main__":
    unittest.main()
