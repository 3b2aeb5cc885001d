"""Tests of analysis/bench_report.py on a small saved run (tests/analysis/data/bench_small.json,
a real bench_search/bench_steering/bench_collision run with --benchmark_min_time=0.001) and on
hand-made runs whose numbers are known.

Run: /usr/bin/python3 -m unittest discover -s tests/analysis
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "analysis", "bench_report.py")
SMALL = os.path.join(ROOT, "tests", "analysis", "data", "bench_small.json")
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import bench_report as br  # noqa: E402


def run_of(benchmarks, **context):
    """A Google Benchmark run with the given (name, cpu time in ns, counters) entries."""
    ctx = {"num_cpus": 2, "mhz_per_cpu": 2000, "load_avg": [0.5, 0.5, 0.5],
           "date": "2026-01-01", "host_name": "test", "library_build_type": "release"}
    ctx.update(context)
    return {"context": ctx, "benchmarks": [
        dict({"name": n, "run_name": n, "run_type": "iteration", "iterations": 100,
              "real_time": t, "cpu_time": t, "time_unit": "ns"}, **c) for n, t, c in benchmarks]}


class Fit(unittest.TestCase):
    def test_an_exact_power_law_gives_its_exponent(self):
        slope, _ = br.fit_loglog([(n, 3.0 * n ** 1.5) for n in (10, 100, 1000, 10000)])
        self.assertAlmostEqual(slope, 1.5, places=9)

    def test_a_constant_has_slope_zero_and_one_point_has_no_fit(self):
        self.assertAlmostEqual(br.fit_loglog([(10, 5.0), (1000, 5.0)])[0], 0.0, places=12)
        self.assertIsNone(br.fit_loglog([(10, 5.0)]))

    def test_option_suffixes_are_dropped_from_names(self):
        self.assertEqual(br.base_name("Scaling/di/100/iterations:1"), "Scaling/di/100")
        self.assertEqual(br.base_name("Termination/mm/100"), "Termination/mm/100")


class Report(unittest.TestCase):
    def render(self, runs, plotted=True):
        with tempfile.TemporaryDirectory() as tmp:
            plot = os.path.join(tmp, "t.png")
            text = br.render(runs, plot)
            self.assertEqual(os.path.exists(plot), plotted)  # only with termination results
            if plotted:
                self.assertTrue(os.path.getsize(plot) > 1000)
        return text

    def test_termination_table_slopes_and_targets_from_known_numbers(self):
        sizes = [100, 1000, 10000]
        rows = []
        for n in sizes:
            rows.append((f"Termination/meet/{n}", 30.0, {}))           # constant
            rows.append((f"Termination/exhaustive/{n}", 10.0, {}))     # the harness
            rows.append((f"Termination/mm-naive/{n}", 1.0 * n, {}))     # linear
        rows.append(("BM_SteerCostAndTau/double_integrator_2d", 400.0, {}))
        text = self.render([run_of(rows, cpu_model="Test CPU", btit_version="v1-2-gabc")])
        self.assertIn("Test CPU", text)
        self.assertIn("v1-2-gabc", text)
        self.assertRegex(text, r"\| `meet` \| 30 ns \| 30 ns \| 30 ns \| 0\.00 \|")
        self.assertRegex(text, r"\| `mm-naive` \| 100 ns \| 1 us \| 10 us \| 1\.00 \|")
        # meet: (30 - 10) / 2 = 10 ns per check net of the harness (met); mm-naive at 1e4 =
        # 10 us = 333x meet (met); steering 0.4 us > 0.3 us (not met).
        self.assertRegex(text, r"`meet` <= 20 ns per check at every size \| per check, net of "
                               r"the harness: worst 10 ns \(gross, harness included: worst 15 ns "
                               r"at 1e2\) \| met")
        self.assertIn("| 333x | met |", text)
        self.assertRegex(text, r"steering <= 0.3 us per pair \(DI\) \| 400 ns \| \*\*not met\*\*")

    def test_policies_come_in_the_registry_order_the_run_recorded_then_the_others(self):
        rows = [(f"Termination/{p}/{n}", 30.0, {}) for n in (100, 1000)
                for p in ("meet", "mm-naive", "my-policy", "exhaustive")]
        text = self.render([run_of(rows, termination_policies="exhaustive,my-policy,meet")])
        at = [text.index(f"| `{p}` |") for p in ("exhaustive", "my-policy", "meet", "mm-naive")]
        self.assertEqual(at, sorted(at), text)  # mm-naive is not registered: after them
        older = self.render([run_of(rows)])  # a run from before the context: by name
        at = [older.index(f"| `{p}` |") for p in ("exhaustive", "meet", "mm-naive", "my-policy")]
        self.assertEqual(at, sorted(at), older)

    def test_scaling_exponent_is_fitted_per_system(self):
        # Work (steering evaluations) grows as n^1.5 in lq, so the time per evaluation as n^0.5.
        rows = [(f"Scaling/di/{n}/iterations:3", 1e3 * n ** 1.2,
                 {"expansions": n, "steering": 10 * n ** 1.2, "solved": 1.0})
                for n in (100, 1000, 10000)]
        rows += [(f"Scaling/lq/{n}/iterations:3", 1e3 * n ** 2,
                  {"expansions": n, "steering": n ** 1.5, "solved": 0.5})
                 for n in (100, 1000)]
        text = self.render([run_of(rows)], plotted=False)
        self.assertIn("di: time 1.20 (steering evaluations 1.20, time per evaluation 0.00); "
                      "lq: time 2.00 (steering evaluations 1.50, time per evaluation 0.50)", text)
        self.assertRegex(text, r"\| lq \| 1000 \| [^|]+ \| 1000 \| 31623 \| [^|]+ \| 50% \|")
        self.assertRegex(text, r"n log n \(lq\) \| fitted exponent 2.00 \(n log n: [0-9.]+\) \| "
                               r"\*\*not met\*\*")

    def test_time_per_batch_in_a_run_is_fitted_against_the_measured_graph_size(self):
        # The graph holds 500 more samples than the row's nominal size: time is linear in what
        # the graph holds (exponent 1.00), not in the nominal size (whose fit would be below 1).
        rows = [(f"RunBatches/di/{n}/iterations:3", 2e3 * (n + 500),
                 {"samples": n + 500, "batch": n // 200 + 1, "expansions": 10,
                  "steering": 4 * (n + 500), "solved": 1.0})
                for n in (300, 1000, 3000, 10000)]
        rows += [(f"RunBatches/lq-knn/{n}/iterations:3", 1e3 * (n + 600) ** 1.6,
                  {"samples": n + 600, "batch": 2, "expansions": 5, "steering": 0,
                   "solved": 0.0})
                 for n in (300, 10000)]
        text = self.render([run_of(rows)], plotted=False)
        self.assertIn("## Time per batch in a run (scaling)", text)
        self.assertIn("di: time 1.00 (n log n over 800-10500: 1.13; steering evaluations 1.00)",
                      text)
        self.assertRegex(text, r"\| di \| 3500 \| 16 \| 7 ms \| 10 \| 14000 \| 500 ns \| yes \|")
        self.assertRegex(text, r"\| lq-knn \| 900 \| 2 \| [^|]+ \| 5 \| 0 \| - \| no \|")
        self.assertRegex(text, r"in a run grows no faster than n log n \(di\) \| fitted exponent "
                               r"1.00 over 800-10500 samples \(n log n: 1.13\) \| met")
        self.assertRegex(text, r"in a run grows no faster than n log n \(lq-knn\) \| fitted "
                               r"exponent 1.60 over 900-10600 samples \(n log n: [0-9.]+\) \| "
                               r"\*\*not met\*\*")

    def test_a_benchmark_that_ended_with_an_error_is_listed_not_dropped(self):
        run = run_of([("RunBatches/di/1000/iterations:3", 5e6, {"samples": 1400.0})])
        run["benchmarks"].append({"name": "RunBatches/lq/10000/iterations:3",
                                  "run_name": "RunBatches/lq/10000/iterations:3",
                                  "run_type": "iteration", "error_occurred": True,
                                  "error_message": "the run stopped with 812 samples",
                                  "iterations": 0, "real_time": 0, "cpu_time": 0,
                                  "time_unit": "ms"})
        text = self.render([run], plotted=False)
        self.assertIn("## Benchmarks that reported an error", text)
        self.assertIn("| `RunBatches/lq/10000` | the run stopped with 812 samples |", text)
        self.assertNotIn("| lq | ", text)
        clean = self.render([run_of([("RunBatches/di/1000/iterations:3", 5e6,
                                      {"samples": 1400.0})])], plotted=False)
        self.assertNotIn("reported an error", clean)

    def test_median_of_repetitions_is_used(self):
        run = run_of([("Termination/meet/100", t, {}) for t in (10.0, 50.0, 20.0)])
        self.assertEqual(br.benchmark_times([run])["Termination/meet/100"]["cpu_ns"], 20.0)


    def test_an_aggregate_median_is_used_and_mean_and_stddev_are_not(self):
        rows = [{"name": "Termination/meet/100_" + agg, "run_name": "Termination/meet/100",
                 "run_type": "aggregate", "aggregate_name": agg, "cpu_time": t, "real_time": t,
                 "time_unit": "ns", "iterations": 5}
                for agg, t in (("mean", 40.0), ("median", 25.0), ("stddev", 9.0))]
        for row in rows:
            row["repetitions"] = 5
        run = {"context": {}, "benchmarks": rows}
        times = br.benchmark_times([run])
        self.assertEqual(times["Termination/meet/100"]["cpu_ns"], 25.0)
        self.assertEqual(times["Termination/meet/100"]["repetitions"], 5)
        section, _ = br.termination_section(times, "Termination", "T", None)
        self.assertIn("median of 5 repetitions", section)
        single = br.benchmark_times([run_of([("Termination/meet/100", 10.0, {})])])
        plain, _ = br.termination_section(single, "Termination", "T", None)
        self.assertIn("| `meet` | 10 ns |", plain)
        self.assertNotIn("repetitions (run", plain)

    def test_the_termination_benchmarks_run_apart_with_interleaved_repetitions(self):
        commands = br.suite_commands("/b", "0.2", "", 5)
        search = [extra for binary, extra in commands if binary.endswith("bench_search")]
        self.assertEqual(len(search), 2)
        rest, termination = search
        self.assertIn("--benchmark_filter=-^Termination", rest)
        self.assertFalse(any("repetitions" in a for a in rest))
        self.assertIn("--benchmark_filter=^Termination", termination)
        self.assertIn("--benchmark_repetitions=5", termination)
        self.assertIn("--benchmark_enable_random_interleaving=true", termination)
        # Every other benchmark program runs once; one repetition is one plain run.
        self.assertEqual(len(commands), len(br.SUITE) + 1)
        single = br.suite_commands("/b", "0.2", "", 1)
        self.assertEqual(len(single), len(br.SUITE))
        self.assertFalse(any("repetitions" in a for _, extra in single for a in extra))
        # A filter is one invocation (with the repetitions asked for).
        filtered = [e for b, e in br.suite_commands("/b", "0.2", "^Scaling", 3)
                    if b.endswith("bench_search")]
        self.assertEqual(len(filtered), 1)
        self.assertIn("--benchmark_filter=^Scaling", filtered[0])
        self.assertIn("--benchmark_repetitions=3", filtered[0])


class CommandLine(unittest.TestCase):
    def test_the_saved_small_run_makes_a_report_with_every_section_and_a_plot(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "README.md")
            result = subprocess.run([sys.executable, SCRIPT, SMALL, "-o", out],
                                    capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(out, encoding="utf-8") as f:
                text = f.read()
            self.assertTrue(os.path.getsize(os.path.join(tmp, "termination.png")) > 1000)
        for heading in ["## Machine and version", "## Targets (issue 11)",
                        "## Termination checks", "## One vertex expansion",
                        "## Neighbour queries", "## Time per batch (scaling)",
                        "## Steering and collision checks"]:
            self.assertIn(heading, text)
        for policy in ["meet", "meet-safe", "mm", "mm-naive"]:
            self.assertIn(f"| `{policy}` |", text)

    def test_bad_input_is_an_error_naming_the_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.json")
            with open(bad, "w", encoding="utf-8") as f:
                json.dump({"benchmarks": []}, f)
            result = subprocess.run([sys.executable, SCRIPT, bad, "-o",
                                     os.path.join(tmp, "R.md")], capture_output=True, text=True)
            self.assertEqual(result.returncode, 2)
            self.assertIn("bad.json", result.stderr)

    def test_zero_repetitions_is_an_error_naming_the_option_and_writes_nothing(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "R.md")
            result = subprocess.run([sys.executable, SCRIPT, "--run", "--repetitions", "0",
                                     "--bin", tmp, "-o", out], capture_output=True, text=True)
            self.assertEqual(result.returncode, 2)
            self.assertIn("--repetitions", result.stderr)
            self.assertIn("got 0", result.stderr)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
