"""Tests of analysis/report.py: claims and verdicts, ablation tables, the ratio interval,
reproducibility, bad input.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import gzip
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
REPORT = os.path.join(ROOT, "analysis", "report.py")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import report as rp  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_fixture  # noqa: E402


def record(label, planner, trial, first=None, final=None, limit=2.0):
    events = [] if first is None else [{"time": first, "cost": 40.0}, {"time": first * 2,
                                                                      "cost": final}]
    return {"label": label, "planner": planner, "trial": trial, "time_limit": limit,
            "status": "solved" if events else "unsolved", "improvements": events,
            "first_solution": events[0] if events else None,
            "final_cost": final if events else None}


def write_experiment(root, name, records, packed=True):
    directory = os.path.join(root, name)
    os.makedirs(directory)
    results_fixture.write_results(directory, records,
                                  {"name": name, "cost_resolution": 0.01,
                                   "problem_source": "lab.problem.json"}, packed=packed)
    with open(os.path.join(directory, "version.json"), "w") as f:
        json.dump({"btit": "0.2.0", "git_describe_build": "abc", "host": "vm",
                   "created": "2026-12-15T00:00:00Z"}, f)
    return directory


def paper_dir_trials(n=40, seed=3):
    """BTIT* 10 ms, ABIT* 36 ms (3.6x: reproduced), BIT* 20 ms (2x: weaker than 8.1x), EIT*
    all solved (89%: higher), AIT* 30% (70%: lower); BTIT* final 27 vs 35 (converges lower)."""
    rng = random.Random(seed)
    out = []
    for k in range(n):
        jitter = lambda: math.exp(rng.gauss(0, 0.1))  # noqa: E731
        out.append(record("BTIT*", "btitstar", k, 0.010 * jitter(), 27 + rng.random()))
        out.append(record("ABIT*", "abitstar", k, 0.036 * jitter(), 35 + rng.random()))
        out.append(record("BIT*", "bitstar", k, 0.020 * jitter(), 35 + rng.random()))
        out.append(record("EIT*", "eitstar", k, 0.025 * jitter(), 26 + rng.random()))
        solved = k % 10 < 3
        out.append(record("AIT*", "aitstar", k, 0.5 if solved else None, 30 if solved else None))
    return out


class MachineLine(unittest.TestCase):
    def test_a_hand_written_machine_is_printed_key_by_key(self):
        self.assertEqual(rp.machine_line({"cpu": "AMD EPYC", "cores": 2, "note": "idle."}),
                         "Machine: cpu AMD EPYC, cores 2, note idle.")

    def test_a_merge_names_each_machine_with_its_trials_and_the_runs_jobs(self):
        machine = {"cpu": "A + B", "merged": True, "mixed": True,
                   "machines": [{"host": "n1", "cpu": "A", "cores": 8, "trials": 30},
                                {"host": "n2", "cpu": "B", "cores": 4, "trials": 10}],
                   "runs": [{"jobs": 1, "host": "n1"}, {"jobs": 1, "host": "n2"}]}
        self.assertEqual(rp.machine_line(machine),
                         "Machine: cpu A + B. Mixed CPU models (merged with --allow-mixed). "
                         "Ran on n1 (A, 8 cores): 30 trials; n2 (B, 4 cores): 10 trials. "
                         "2 runs, --jobs 1.")


class RatioInterval(unittest.TestCase):
    def test_contains_the_true_ratio_of_scaled_samples(self):
        rng = random.Random(1)
        base = [math.exp(rng.gauss(0, 0.3)) for _ in range(100)]
        value, low, high = rp.median_ratio_interval([2 * x for x in base], base, 0.95)
        self.assertAlmostEqual(value, 2.0, places=9)
        self.assertLess(low, 2.0)
        self.assertGreater(high, 2.0)
        self.assertLess(high / low, 1.5)  # 100 trials of 30% spread: a few tens of percent

    def test_is_reproducible(self):
        a, b = [0.1, 0.2, 0.3, 0.4] * 5, [0.2, 0.3] * 10
        self.assertEqual(rp.median_ratio_interval(a, b, 0.95), rp.median_ratio_interval(a, b, 0.95))

    def test_infinite_medians_are_handled(self):
        value, _, _ = rp.median_ratio_interval([math.inf] * 10, [1.0] * 10, 0.95)
        self.assertEqual(value, math.inf)
        value, low, high = rp.median_ratio_interval([math.inf] * 10, [math.inf] * 10, 0.95)
        self.assertTrue(math.isnan(value))
        self.assertIsNone(low)


class Holm(unittest.TestCase):
    class Fake:
        def __init__(self, p):
            self.p = p

    def test_step_down_levels_and_adjusted_p_values(self):
        tests = [self.Fake(p) for p in (0.01, 0.04, 0.03, None)]
        rp.holm(tests, 0.95)
        # Sorted 0.01 <= 0.05/3: rejected, level 1 - 0.05/3; 0.03 > 0.05/2 stops the procedure:
        # it and every later one at 1 - 0.05/2. The test without a p-value keeps 95%.
        self.assertAlmostEqual(tests[0].level, 1 - 0.05 / 3)
        self.assertAlmostEqual(tests[2].level, 1 - 0.05 / 2)
        self.assertAlmostEqual(tests[1].level, 1 - 0.05 / 2)
        self.assertEqual(tests[3].level, 0.95)
        self.assertAlmostEqual(tests[0].p_adjusted, 0.03)
        self.assertAlmostEqual(tests[2].p_adjusted, 0.06)
        self.assertAlmostEqual(tests[1].p_adjusted, 0.06)
        self.assertIsNone(tests[3].p_adjusted)

    def test_an_interval_excludes_1_exactly_when_its_p_value_is_below_its_level(self):
        rng = random.Random(4)
        decided = 0
        for shift in (0.9, 1.0, 1.05, 1.1, 1.2, 1.5):
            a = [shift * math.exp(rng.gauss(0, 0.3)) for _ in range(40)]
            b = [math.exp(rng.gauss(0, 0.3)) for _ in range(40)]
            test = rp.RatioTest(a, b)
            for level in (0.9, 0.95, 0.99, 1 - 0.05 / 7):
                low, high = test.interval(level)
                excludes = low > 1.0 or high < 1.0
                decided += excludes
                self.assertEqual(excludes, test.p < 1 - level, (shift, level, test.p, low, high))
        self.assertGreater(decided, 4)  # both outcomes occur

    def test_the_success_rate_p_value_matches_clopper_pearson(self):
        for successes, n, null in ((15, 100, 0.10), (80, 100, 0.70), (3, 30, 0.10), (0, 40, 0.1)):
            test = rp.RateTest(successes, n, null)
            for level in (0.9, 0.95, 0.99):
                low, high = test.interval(level)
                self.assertEqual(not low <= null <= high, test.p < 1 - level,
                                 (successes, n, level, test.p))


class Verdicts(unittest.TestCase):
    def test_speedup_verdicts(self):
        self.assertEqual(rp.speedup_verdict(3.6, 3.0, 4.0), "reproduced")
        self.assertEqual(rp.speedup_verdict(3.6, 4.0, 5.0), "exceeded")
        self.assertEqual(rp.speedup_verdict(3.6, 1.2, 2.0), "weaker")
        self.assertEqual(rp.speedup_verdict(3.6, 0.4, 0.8), "contradicted")
        self.assertEqual(rp.speedup_verdict(3.6, 0.8, 1.3), "undecided")
        # The paper's value inside, but so is 1: no speed-up is as consistent with the data.
        self.assertEqual(rp.speedup_verdict(1.48, 0.9, 1.6), "undecided")

    def test_gap_verdicts(self):
        self.assertEqual(rp.gap_verdict(2.2, 8.4, 3.6), "reproduces 3.6x")
        self.assertEqual(rp.gap_verdict(0.39, 1.96, 1.48),
                         "undecided: consistent with 1.48x and with no difference")
        self.assertEqual(rp.gap_verdict(1.1, 1.7, 3.6), "BTIT* sooner, less than the paper")
        self.assertEqual(rp.gap_verdict(0.3, 0.6, 3.6), "ABIT* sooner")
        self.assertEqual(rp.gap_verdict(0.5, 1.4, 3.6), "no measurable difference")


class Scoreboard(unittest.TestCase):
    def test_a_family_claim_tested_on_two_studies_names_each(self):
        # The doors claim is tested on the DI and on the quadrotor family study: two entries,
        # which only the experiment tells apart.
        claim = rp.family_claims.DOORS
        lines = rp.scoreboard_lines([], [
            (claim, "families-doors-di", {"verdict": "undecided"}),
            (claim, "families-doors-lq", {"verdict": "too few worlds or trials"}),
            (claim, None, None)])
        board = "\n".join(lines)
        self.assertIn("3 claims", board)
        self.assertIn(f"| undecided | 1 | {claim['text']} (`families-doors-di`) |", board)
        self.assertIn(f"| too few worlds or trials | 1 | {claim['text']} (`families-doors-lq`) |",
                      board)
        self.assertIn(f"| not measured | 1 | {claim['text']} |", board)


class Report(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = os.path.join(self.tmp.name, "results")
        os.makedirs(self.root)
        write_experiment(self.root, "paper-dir", paper_dir_trials())
        ablation = []
        for k in range(30):
            ablation.append(record("BTIT* eager", "btitstar", k, 0.010, 27.0))
            ablation.append(record("BTIT* lazy", "btitstar", k, 0.005, 27.5))
        write_experiment(self.root, "ablation-edges-dir", ablation, packed=False)

    def tearDown(self):
        self.tmp.cleanup()

    def run_report(self, *extra, out=None):
        out = out or os.path.join(self.tmp.name, "README.md")
        result = subprocess.run([sys.executable, REPORT, self.root, "-o", out, *extra],
                                capture_output=True, text=True)
        text = None
        if result.returncode == 0:
            with open(out) as f:
                text = f.read()
        return result, text

    def claim_verdicts(self, text):
        verdicts = {}
        for line in text.splitlines():
            cells = [c.strip() for c in line.strip("|").split("|")]
            if len(cells) == 5 and cells[0].startswith("DI:"):
                verdicts[cells[0]] = cells[4]
        return verdicts

    def test_each_claim_gets_the_verdict_its_data_imply(self):
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        verdicts = self.claim_verdicts(text)
        self.assertEqual(len(verdicts), 5, verdicts)
        self.assertEqual(verdicts["DI: BTIT* reaches a first solution 3.6x sooner than ABIT*"],
                         "reproduced")
        self.assertEqual(verdicts["DI: BTIT* reaches a first solution 8.1x sooner than BIT*"],
                         "weaker")
        # btit's EIT* and AIT* are not the paper's planners: the value, no verdict.
        self.assertEqual(verdicts["DI: EIT* succeeds in 89%"],
                         "not comparable (EIT* is btit's own implementation, not the authors')")
        self.assertTrue(verdicts["DI: AIT* succeeds in 70%"].startswith("not comparable ("))
        self.assertEqual(verdicts["DI: BTIT* converges to lower costs than BIT* and ABIT*"],
                         "reproduced")
        # The scoreboard counts them, at the top.
        board = text[text.index("## Scoreboard"):text.index("## Provenance")]
        self.assertLess(text.index("## Scoreboard"), text.index("## Claims"))
        self.assertIn("| reproduced | 2 | DI: BTIT* reaches a first solution 3.6x sooner than "
                      "ABIT*; DI: BTIT* converges to lower costs than BIT* and ABIT* |", board)
        self.assertIn("| not comparable | 2 |", board)
        self.assertIn("| weaker | 1 |", board)
        self.assertIn("| not measured | 1 | doors:", board)

    def test_no_verdict_below_the_minimum_number_of_trials(self):
        small = os.path.join(self.tmp.name, "small")
        write_experiment(small, "paper-dir", paper_dir_trials(n=rp.MIN_TRIALS - 1))
        out = os.path.join(self.tmp.name, "small.md")
        result = subprocess.run([sys.executable, REPORT, small, "-o", out], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out) as f:
            text = f.read()
        verdicts = self.claim_verdicts(text)
        few = f"too few trials (n = {rp.MIN_TRIALS - 1} < {rp.MIN_TRIALS})"
        self.assertEqual(verdicts["DI: BTIT* reaches a first solution 3.6x sooner than ABIT*"],
                         few)
        self.assertEqual(verdicts["DI: BTIT* converges to lower costs than BIT* and ABIT*"], few)
        self.assertIn("| too few trials | 3 |", text)
        # The value is still shown, with its interval.
        row = [l for l in text.splitlines() if l.startswith("| DI: BTIT* reaches a first "
                                                           "solution 3.6x")][0]
        self.assertRegex(row, r"\| 3\.\d\dx \[")

    def test_a_tiny_experiment_says_n_is_too_small_instead_of_question_marks(self):
        tiny = os.path.join(self.tmp.name, "tiny")
        write_experiment(tiny, "paper-dir", paper_dir_trials(n=2))
        out = os.path.join(self.tmp.name, "tiny.md")
        result = subprocess.run([sys.executable, REPORT, tiny, "-o", out], capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out) as f:
            text = f.read()
        self.assertNotIn("?", text)
        self.assertIn("(n too small for a 95% interval; n >= 7 gives one)", text)
        self.assertIn("(no interval: n too small; n >= 7 gives one)", text)

    def test_ablation_table_has_the_ratio_against_the_first_configuration(self):
        _, text = self.run_report()
        lines = [l for l in text.splitlines() if l.startswith("| BTIT* lazy |")]
        self.assertEqual(len(lines), 1)
        self.assertIn("0.50x", lines[0])
        self.assertTrue(any(l.startswith("| BTIT* eager |") and "reference" in l
                            for l in text.splitlines()))

    def test_the_report_and_its_figures_are_reproducible_to_the_byte(self):
        figures = os.path.join(self.tmp.name, "figures")
        a = os.path.join(self.tmp.name, "a.md")
        result, first = self.run_report("--figures", figures, out=a)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(figures, "paper-dir.svg")) as f:
            svg = f.read()
        self.assertIn("<svg", svg[:2000])
        self.assertTrue(os.path.getsize(os.path.join(figures, "ablation-edges-dir.png")) > 10000)
        _, second = self.run_report("--figures", figures, out=a)
        self.assertEqual(first, second)
        with open(os.path.join(figures, "paper-dir.svg")) as f:
            self.assertEqual(svg, f.read())
        self.assertIn("](figures/paper-dir.png)", first)

    def test_a_report_beside_its_results_reads_its_figures_folder_as_no_experiment(self):
        figures = os.path.join(self.root, "figures")  # as scripts/slurm.sh writes it
        out = os.path.join(self.root, "README.md")
        os.makedirs(figures)  # as an earlier report left it
        result, text = self.run_report("--figures", figures, out=out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("](figures/paper-dir.png)", text)
        os.makedirs(os.path.join(self.root, "stray"))
        result, _ = self.run_report("--figures", figures, out=out)
        self.assertEqual(result.returncode, 2, "any other folder is still read as an experiment")
        self.assertIn("stray/descriptor.json", result.stderr)

    def test_bad_input_names_the_file_and_writes_nothing(self):
        bad = os.path.join(self.root, "broken")
        os.makedirs(bad)
        with open(os.path.join(bad, "descriptor.json"), "w") as f:
            f.write("{not json")
        out = os.path.join(self.tmp.name, "never.md")
        result, _ = self.run_report(out=out)
        self.assertEqual(result.returncode, 2)
        self.assertIn("broken/descriptor.json", result.stderr)
        self.assertFalse(os.path.exists(out))

    def test_a_record_without_improvements_is_refused_with_its_line(self):
        directory = os.path.join(self.root, "ablation-edges-dir")
        path = os.path.join(directory, "trials.jsonl")
        with open(path) as f:
            lines = f.readlines()
        last = json.loads(lines[-1])
        last.update(status="solved", improvements=[])
        lines[-1] = json.dumps(last) + "\n"
        with open(path, "w") as f:
            f.writelines(lines)
        result, _ = self.run_report()
        self.assertEqual(result.returncode, 2)
        self.assertIn(f"trials.jsonl:{len(lines)}", result.stderr)
        self.assertIn("improvements", result.stderr)

    def test_the_header_names_the_inputs_and_the_command_it_was_given(self):
        out = os.path.join(self.tmp.name, "mine.md")
        result, text = self.run_report("--confidence", "0.9", out=out)
        self.assertEqual(result.returncode, 0, result.stderr)
        head = text[:text.index("## Scoreboard")]
        self.assertTrue(head.startswith(f"# Reproduction report: `{self.root}`\n"), head)
        self.assertIn(f"/usr/bin/python3 analysis/report.py {self.root} -o {out} --confidence "
                      "0.9 -->", head)
        self.assertNotIn("paper/README.md", head)
        self.assertNotIn("paper —", head)

    def test_setup_items_that_a_claim_names_must_exist(self):
        setup = os.path.join(self.tmp.name, "setup.md")
        with open(setup, "w") as f:
            f.write("## What differs from the paper's setup\n\n- **EIT\\*** is ours.\n")
        result, _ = self.run_report("--setup", setup)
        self.assertEqual(result.returncode, 2)
        self.assertIn("has no item 'AIT*'s heuristic'", result.stderr)
        self.assertEqual(rp.setup_items(setup), ["EIT*"])

    def test_setup_text_and_missing_descriptors_are_included(self):
        setup = os.path.join(self.tmp.name, "setup.md")
        with open(setup, "w") as f:
            f.write("## What differs\n\nThe worlds.\n\n- **EIT\\*** ours.\n"
                    "- **AIT\\*'s heuristic.** symmetric.\n- **Quadrotor sampling.** mixed.\n")
        descriptors = os.path.join(self.tmp.name, "experiments")
        os.makedirs(os.path.join(descriptors, "paper"))
        os.makedirs(os.path.join(descriptors, "bench"))
        for name in ("paper-dir", "paper-lq"):
            with open(os.path.join(descriptors, "paper", name + ".json"), "w") as f:
                json.dump({"name": name, "planners": [{"planner": "btitstar"}]}, f)
        with open(os.path.join(descriptors, "bench", "settings.json"), "w") as f:
            json.dump({"name": "budgets", "planners": [{"planner": "bitstar"}]}, f)
        result, text = self.run_report("--setup", setup, "--descriptors", descriptors)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("## What differs\n\nThe worlds.\n", text)
        missing = text[text.index("## Descriptors without results here"):]
        self.assertIn("paper-lq.json", missing)
        self.assertNotIn("paper-dir.json", missing, "paper-dir has results")
        self.assertNotIn("settings.json", missing, "bench/ is not a folder of the study")

    def test_one_provenance_section_with_stale_and_not_as_described_marks(self):
        note = "run at --jobs 2 beside a build"
        for name in ("paper-dir", "ablation-edges-dir"):
            with open(os.path.join(self.root, name, "machine.json"), "w") as f:
                json.dump({"cpu": "x", "note": note}, f)
        with open(os.path.join(self.root, "study.json"), "w") as f:
            json.dump({"commit": "abc1234", "tag": "v9.9", "how": "scripts/reproduce.sh",
                       "machine": {"cpu": "x", "cores": 2}}, f)
        with open(os.path.join(self.root, "provenance.json"), "w") as f:
            json.dump({"reference": {"build": "abc1234", "from": "study.json: commit"},
                       "planning_paths": ["algorithms"], "experiments": {
                           "paper-dir": {"status": "current", "reason": "same"},
                           "ablation-edges-dir": {"status": "stale",
                                                  "reason": "3 files of planning code differ"}}},
                      f)
        with open(os.path.join(self.root, "conformance.json"), "w") as f:
            json.dump({"experiments": {"paper-dir": {"differences": []},
                                       "ablation-edges-dir": {"differences": [
                                           "time: described 2.0, recorded 1.0"]}}}, f)
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(text.count("## Provenance"), 1)
        section = text[text.index("## Provenance"):text.index("## Claims")]
        self.assertIn("btit built from `abc1234`, tag `v9.9`. How it was run: "
                      "scripts/reproduce.sh.", section)
        self.assertIn("| `ablation-edges-dir` | 60 | not recorded | 1 | - | **stale**: 3 files "
                      "of planning code differ | **no**: time: described 2.0, recorded 1.0 |",
                      section)
        self.assertIn("| `paper-dir` | 200 | not recorded | 1 | - | current | yes |", section)
        # The machine and its note, shared by two experiments, appear once; each experiment
        # names their numbers.
        self.assertEqual(text.count(note), 1)
        self.assertIn(f"1. {note} (`ablation-edges-dir`, `paper-dir`)", section)
        self.assertIn("1. Machine: cpu x. (`ablation-edges-dir`, `paper-dir`)", section)
        ablation = text[text.index("### `ablation-edges-dir`"):]
        self.assertIn("(Provenance: machine 1, note 1). **Stale**: 3 files of planning code "
                      "differ. **Not as described**: time: described 2.0, recorded 1.0.", ablation)

    def test_the_load_of_each_run_from_machine_json(self):
        with open(os.path.join(self.root, "paper-dir", "machine.json"), "w") as f:
            json.dump({"host": "vm", "cpu": "x", "runs": [
                {"jobs": 1, "load_start": [0.21, 0.3, 0.4], "load_end": [1.96, 1, 1]},
                {"jobs": 1, "load_start": [3.0, 3, 3], "load_end": [2.5, 2, 2]}]}, f)
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("| `paper-dir` | 200 | not recorded | 1 | 0.2-2.0, 3.0-2.5 | - | - |", text)
        self.assertIn("1. Machine: host vm, cpu x. 2 runs, --jobs 1. (`paper-dir`)", text)

    def test_no_output_over_an_input_and_no_input_that_is_not_a_regular_file(self):
        trials = os.path.join(self.root, "paper-dir", "trials.jsonl.gz")
        with open(trials, "rb") as f:
            before = f.read()
        for out in (trials, os.path.join(self.root, "paper-dir", "descriptor.json")):
            result, _ = self.run_report(out=out)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertIn("refusing to write over it", result.stderr)
            self.assertNotIn("Traceback", result.stderr)
        with open(trials, "rb") as f:
            self.assertEqual(f.read(), before, "the records are untouched")
        # A FIFO as version.json is refused, not opened (which would block for ever).
        version = os.path.join(self.root, "paper-dir", "version.json")
        os.remove(version)
        os.mkfifo(version)
        result, _ = self.run_report()
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("version.json: cannot read the file: it is a FIFO, not a regular file",
                      result.stderr)

    def test_a_door_family_in_the_results_gets_its_declared_claim(self):
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from test_family_claims import family

        trials = []
        for t in family({0.5: 8.0, 0.6: 4.5, 0.8: 3.0, 1.1: 1.5}):
            first = t["first_solution"]["time"] if t["first_solution"] else None
            trials.append(dict(record(t["label"], "x", t["trial"], first, 30.0),
                               world=t["world"]))
        write_experiment(self.root, "family-doors", trials)
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        section = text[text.index("## World families"):]
        self.assertIn("`family-doors`: threshold 0.7", section)
        self.assertIn("verdict: holds below 0.7", section)
        self.assertIn("| 0.5 | 8 | 48 | 48 | 8.", section)
        board = text[text.index("## Scoreboard"):text.index("## Provenance")]
        self.assertIn("| holds below 0.7", board)

    def test_a_replication_section_is_quoted(self):
        replication = os.path.join(self.tmp.name, "REPLICATION.md")
        with open(replication, "w") as f:
            f.write("## Replication: `new` against `old`\n\n3 held.\n")
        result, text = self.run_report("--replication", replication)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("## Replication: `new` against `old`\n\n3 held.\n", text)
        with open(replication, "w") as f:
            f.write("hand-written\n")
        result, _ = self.run_report("--replication", replication)
        self.assertEqual(result.returncode, 2)
        self.assertIn("REPLICATION.md: expected a section written by analysis/replicate.py",
                      result.stderr)

    def test_benchmark_targets_are_quoted(self):
        bench = os.path.join(self.tmp.name, "bench.md")
        with open(bench, "w") as f:
            f.write("# Bench\n\n## Machine\n\nvm\n\n## Targets (issue 11)\n\n| t | met |\n\n## More\n")
        result, text = self.run_report("--bench", bench)
        self.assertEqual(result.returncode, 0, result.stderr)
        quoted = text[text.index("## Microbenchmarks"):]
        self.assertIn("| t | met |", quoted)
        self.assertNotIn("## More", quoted)
        self.assertNotIn("vm", quoted)

    def test_rival_ratio_and_work_until_the_first_solution(self):
        records = []
        for k in range(20):
            btit = record("BTIT*", "btitstar", k, 0.010, 27.0)
            btit["progress"] = {"first solution batches": 2 + k % 2, "first solution samples": 400,
                                "first solution collision checks": 3000 + k,
                                "first solution steering evaluations": 6000}
            btit["ordinal"] = 2 * k
            records.append(btit)
            abit = record("ABIT*", "abitstar", k, 0.005, 34.0)
            abit["ordinal"] = 2 * k + 1
            records.append(abit)
        # As parallel trials finish: out of order. The reference stays the ordinal-0 configuration.
        write_experiment(self.root, "components-x", records[::-1])
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        section = text[text.index("### `components-x`"):]
        btit_row = [l for l in section.splitlines() if l.startswith("| BTIT* |")][0]
        self.assertIn("reference | 2.00x", btit_row)  # twice ABIT*'s time
        work = [l for l in section.splitlines() if l.startswith("| BTIT* | 20 |") and "%" not in l]
        self.assertEqual(work, ["| BTIT* | 20 | 2 | 400 | 3010 | 6000 | - |"])
        self.assertFalse(any(l.startswith("| ABIT* | 20 |") and "%" not in l
                             for l in section.splitlines()),
                         "ABIT* records no such progress properties")

    def test_enclosure_family_table_orders_doors_and_gives_the_ratio_against_btit(self):
        for suffix, abit_time in (("060", 0.040), ("open", 0.010), ("160", 0.020)):
            records = []
            for k in range(30):
                records.append(record("BTIT*", "btitstar", k, 0.010, 27.0))
                records.append(record("ABIT*", "abitstar", k, abit_time, 34.0))
                records.append(record("BIT*", "bitstar", k, 0.050, 34.0))
            write_experiment(self.root, "headline-enclosure-" + suffix, records)
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        section = text[text.index("## The headline against the world"):]
        rows = [l for l in section.splitlines() if l.startswith("| `headline-enclosure-")]
        # No enclosure first, then the doors from wide to narrow.
        self.assertEqual([r.split("|")[2].strip() for r in rows], ["none", "1.60 m", "0.60 m"])
        # ABIT* 4x slower than BTIT* behind the 0.6 m door, BIT* 5x everywhere.
        self.assertIn("| 4.00x [4.00x, 4.00x] | 5.00x [5.00x, 5.00x] |", rows[2])
        self.assertIn("| 1.00x [1.00x, 1.00x] |", rows[0])

    def test_hypotheses_table_gives_each_effect_its_direction_and_the_gap_with_it_applied(self):
        # The radius variant makes BTIT* 2x sooner (the paper's direction) and ABIT* / BTIT*
        # 2x -> 4x (contains 3.6x? no: exactly 4x, outside); ABIT* at OMPL's defaults is 0.5x
        # as slow (against it); an enclosed world where ABIT* is 3.6x slower reproduces it.
        radius, settings, world = [], [], []
        for k in range(30):
            radius += [record("BTIT*", "btitstar", k, 0.010, 27.0),
                       record("BTIT* radius=reference", "btitstar", k, 0.005, 28.0),
                       record("ABIT*", "abitstar", k, 0.020, 30.0)]
            settings += [record("BTIT*", "btitstar", k, 0.010, 27.0),
                         record("ABIT*", "abitstar", k, 0.020, 30.0),
                         record("ABIT* OMPL defaults", "abitstar", k, 0.010, 30.0),
                         record("ABIT* 100 per batch", "abitstar", k, 0.020 * (2 + k % 3), 30.0)]
            world += [record("BTIT*", "btitstar", k, 0.010 * (1 + 0.01 * k), 27.0),
                      record("ABIT*", "abitstar", k, 0.036 * (1 + 0.01 * k), 30.0)]
        write_experiment(self.root, "headline-reference-radius-dir", radius)
        write_experiment(self.root, "headline-baseline-settings-dir", settings)
        write_experiment(self.root, "headline-enclosure-060", world)  # paper-dir: setUp
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        section = text[text.index("## The headline hypotheses"):]
        section = section[:section.index("\n## ", 5)]
        rows = {l.split("|")[1].strip(): l for l in section.splitlines()
                if l.startswith("| ") and "`headline-" in l}
        self.assertEqual(len(rows), 4)  # experiments not in the results are left out
        radius_row = rows["the authors' smaller r-disc radius (the 2 inside the root)"]
        self.assertIn("0.50x [0.50x, 0.50x]", radius_row)
        self.assertIn("| 4.00x [4.00x, 4.00x] |", radius_row)
        self.assertIn("BTIT* sooner: in the paper's direction; BTIT* sooner |", radius_row)
        defaults_row = [r for k, r in rows.items() if k.startswith("ABIT* at OMPL's")][0]
        self.assertIn("ABIT* sooner: against it; no measurable difference |", defaults_row)
        batch_row = rows["ABIT* at 100 samples per batch"]
        self.assertIn("ABIT* later: in the paper's direction; BTIT* sooner |", batch_row)
        world_row = rows["start and goal enclosed (0.6 m doors)"]
        self.assertIn("| the whole world |", world_row)
        # Chosen after its results were seen: the verdict is marked so.
        self.assertIn("| exploratory: reproduces 3.6x |", world_row)
        # Holm over the table's seven tests: the smallest p-value's interval at 1 - 0.05/7.
        self.assertIn("at 99.29%", section)
        # Below the DI claims, the pointer names the hypotheses in the paper's direction first.
        claims = text[text.index("## Claims: `paper-dir`"):text.index("## The headline hypotheses")]
        self.assertIn("the data point to the authors' smaller r-disc radius (the 2 inside the "
                      "root); ABIT* at 100 samples per batch; start and goal enclosed (0.6 m "
                      "doors) (exploratory) (in the paper's direction), and not to ABIT* at "
                      "OMPL's defaults", claims)

    def test_quadrotor_hypotheses_have_their_own_section_against_1_48x_and_a_pointer(self):
        # paper-lq: ABIT* twice as fast as BTIT* (the paper: BTIT* 1.48x sooner), AIT* solving
        # 30% and EIT* every trial where the paper has both fail. The authors' radius would make
        # BTIT* 1.48x sooner than ABIT* (reproduces 1.48x, not the DI's 3.6x); restarting the
        # trees makes BTIT* later (against it).
        rng = random.Random(5)
        jitter = lambda: math.exp(rng.gauss(0, 0.05))  # noqa: E731
        lq, radius, reuse = [], [], []
        for k in range(30):
            solved = k % 10 < 3
            lq += [record("BTIT*", "btitstar", k, 0.2 * jitter(), 25.0, 10.0),
                   record("ABIT*", "abitstar", k, 0.1 * jitter(), 28.0, 10.0),
                   record("BIT*", "bitstar", k, 0.3 * jitter(), 27.0, 10.0),
                   record("AIT*", "aitstar", k, 5.0 if solved else None,
                          30.0 if solved else None, 10.0),
                   record("EIT*", "eitstar", k, 0.7 * jitter(), 30.0, 10.0)]
            radius += [record("BTIT*", "btitstar", k, 0.2 * jitter(), 25.0),
                       record("BTIT* radius=reference", "btitstar", k, 0.1 / 1.48 * jitter(), 26.0),
                       record("ABIT*", "abitstar", k, 0.1 * jitter(), 28.0)]
            reuse += [record("BTIT* tree_reuse=persist", "btitstar", k, 0.2 * jitter(), 25.0),
                      record("BTIT* tree_reuse=restart", "btitstar", k, 0.4 * jitter(), 25.0)]
        write_experiment(self.root, "paper-lq", lq)
        write_experiment(self.root, "headline-reference-radius-lq", radius)
        write_experiment(self.root, "ablation-tree-reuse-lq", reuse)
        result, text = self.run_report()
        self.assertEqual(result.returncode, 0, result.stderr)
        # The DI section holds none of the quadrotor's experiments (setUp's DI ablation has no
        # hypothesis' labels, so the DI section is absent or free of them).
        if "## The headline hypotheses" in text:
            di = text[text.index("## The headline hypotheses"):]
            self.assertNotIn("-lq`", di[:di.index("\n## ", 5)])
        section = text[text.index("## The quadrotor headline hypotheses"):]
        section = section[:section.index("\n## ", 5)]
        self.assertIn("on `lab_lq` are not 1.48x sooner", section)
        rows = {l.split("|")[1].strip(): l for l in section.splitlines()
                if l.startswith("| ") and "-lq`" in l}
        self.assertEqual(len(rows), 2)
        self.assertIn("BTIT* sooner: in the paper's direction; reproduces 1.48x |",
                      rows["the authors' smaller r-disc radius (the 2 inside the root)"])
        self.assertRegex(rows["trees restarted at every batch instead of persistent"],
                         r"\| - \| effect \[[0-9.]+x, [0-9.]+x\] at [0-9.]+% \| BTIT\* later: "
                         r"against it \|$")
        claims = text[text.index("## Claims: `paper-lq`"):]
        claims = claims[:claims.index("\n## ", 5)]
        self.assertIn("Where the quadrotor first-solution ratios differ from the paper's, the data "
                      "point to the authors' smaller r-disc radius (the 2 inside the root) (in "
                      "the paper's direction), and not to trees restarted at every batch instead "
                      "of persistent (\"The quadrotor headline hypotheses\" below).", claims)
        self.assertIn("btit's solve (AIT* 30%, EIT* 100% of the trials)", claims)
        # paper-dir's claims have no failure pointer: its claims are success rates, not failures.
        di_claims = text[text.index("## Claims: `paper-dir`"):text.index("## Claims: `paper-lq`")]
        self.assertNotIn("btit's solve", di_claims)


if __name__ == "__main__":
    unittest.main()
