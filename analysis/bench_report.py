#!/usr/bin/env -S /usr/bin/python3
"""Write btit's benchmark report (experiments/bench/README.md) from Google Benchmark runs.

Either runs the suite (--run: build/bin/bench_search, bench_steering, bench_collision, each with
--benchmark_out in JSON; the combined run is saved with --save) or reads saved runs (Google
Benchmark JSON files, or a combined file written by --save). Writes a Markdown report: the
machine (CPU model, cores, load), the btit version (git describe), the termination-check table
per policy and open-list size with the fitted log-log slope, the targets of issue 11 beside the
measurements, expansions and their parts, neighbour queries per structure, BTIT*'s time per
batch with the fitted exponent, steering and collision checks; and a log-log plot (PNG) of check
cost against open-list size per policy.

Examples:
    /usr/bin/python3 analysis/bench_report.py --run --save experiments/bench/data/run.json \
        -o experiments/bench/README.md
    /usr/bin/python3 analysis/bench_report.py experiments/bench/data/run.json \
        -o experiments/bench/README.md
"""

import argparse
import json
import math
import os
import platform
import re
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
SUITE = ["bench_search", "bench_steering", "bench_collision"]


class ReportError(Exception):
    """Bad input: the message names the file and what is wrong."""


# --------------------------------------------------------------------------------------------
# Reading runs.

def load_runs(paths):
    """Google Benchmark runs from files: a run JSON or a combined {"runs": [...]} file."""
    runs = []
    for path in paths:
        try:
            with open(path, encoding="utf-8") as f:
                data = json.load(f)
        except OSError as e:
            raise ReportError(f"{path}: cannot read: {e.strerror}") from e
        except json.JSONDecodeError as e:
            raise ReportError(f"{path}: malformed JSON: {e}") from e
        items = data.get("runs", [data]) if isinstance(data, dict) else None
        if not items:
            raise ReportError(f"{path}: expected a Google Benchmark run or {{\"runs\": [...]}}")
        for run in items:
            if not isinstance(run, dict) or "benchmarks" not in run or "context" not in run:
                raise ReportError(f"{path}: a run without \"context\" and \"benchmarks\"")
            runs.append(run)
    return runs


def base_name(name):
    """A benchmark's name without Google Benchmark's option suffixes (/iterations:1, ...)."""
    return re.sub(r"(/[a-z_]+:[^/]+)+$", "", name)


def benchmark_times(runs):
    """name -> dict(cpu_ns, real_ns, counters) with the median over repetitions when present."""
    grouped = {}
    medians = {}
    for run in runs:
        for b in run["benchmarks"]:
            if b.get("error_occurred"):
                continue
            scale = UNIT_NS.get(b.get("time_unit", "ns"), 1.0)
            entry = {"cpu_ns": b["cpu_time"] * scale, "real_ns": b["real_time"] * scale,
                     "iterations": b.get("iterations", 0),
                     "counters": {k: v for k, v in b.items() if isinstance(v, (int, float))}}
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    entry["repetitions"] = int(b.get("repetitions", 1))
                    medians[base_name(b["run_name"])] = entry
                continue
            grouped.setdefault(base_name(b.get("run_name", b["name"])), []).append(entry)
    result = {}
    for name, entries in grouped.items():
        entries.sort(key=lambda e: e["cpu_ns"])
        result[name] = dict(entries[len(entries) // 2], repetitions=len(entries))
    result.update(medians)
    return result


def fit_loglog(points):
    """Least-squares slope and intercept of log(y) on log(x); None with fewer than 2 points."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return slope, my - slope * mx


def family(times, prefix):
    """{(middle, size): entry} for names prefix/<middle>/<size> with an integer size."""
    out = {}
    for name, entry in times.items():
        if not name.startswith(prefix + "/"):
            continue
        rest = name[len(prefix) + 1:]
        middle, _, size = rest.rpartition("/")
        if size.isdigit():
            out[(middle, int(size))] = entry
    return out


def policy_order(runs):
    """The registry's order of the termination policies, which bench_search records in its
    context ("termination_policies", comma-separated): it benchmarks every registered policy,
    so no list of them is kept here. Empty for runs made before it recorded them."""
    for run in runs:
        names = run["context"].get("termination_policies")
        if isinstance(names, str) and names:
            return names.split(",")
    return []


def policies_of(data, order):
    """The policies of a termination family: those of order first, in its order, then any other
    the run measured (mm-naive, or every policy of an older run) by name."""
    measured = {policy for (policy, _) in data}
    return [p for p in order if p in measured] + sorted(measured - set(order))


# --------------------------------------------------------------------------------------------
# Formatting.

def fmt_ns(ns):
    """A duration in ns with a readable unit."""
    if ns is None:
        return "-"
    if ns < 1e3:
        return f"{ns:.3g} ns"
    if ns < 1e6:
        return f"{ns / 1e3:.3g} us"
    if ns < 1e9:
        return f"{ns / 1e6:.3g} ms"
    return f"{ns / 1e9:.3g} s"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def size_label(n):
    exponent = math.log10(n)
    return f"1e{int(round(exponent))}" if abs(exponent - round(exponent)) < 1e-9 else str(n)


# --------------------------------------------------------------------------------------------
# Sections.

def machine_section(runs):
    ctx = runs[0]["context"]
    model = ctx.get("cpu_model") or "unknown (not recorded in the run)"
    lines = ["## Machine and version", ""]
    rows = [("CPU", model),
            ("cores (Google Benchmark's num_cpus)", ctx.get("num_cpus", "?")),
            ("MHz per CPU", ctx.get("mhz_per_cpu", "?")),
            ("load average at the start of each run",
             "; ".join(", ".join(f"{x:.2f}" for x in r["context"].get("load_avg", []))
                       for r in runs) or "?"),
            ("date", ctx.get("date", "?")),
            ("host", ctx.get("host_name", "?")),
            ("btit version (git describe)", ctx.get("btit_version", "unknown")),
            ("Google Benchmark build", ctx.get("library_build_type", "?"))]
    lines.append(table(["", ""], rows))
    loads = [r["context"].get("load_avg", [0])[0] for r in runs if r["context"].get("load_avg")]
    cpus = ctx.get("num_cpus") or 1
    if loads and max(loads) > 0.5 * cpus:
        lines += ["", f"**The machine was busy during this run** (load average up to "
                      f"{max(loads):.1f} on {cpus} CPUs): other jobs shared its cores and "
                      "caches, so the figures are upper bounds; re-run on an idle machine."]
    return "\n".join(lines)


def repetitions_note(entries):
    """' Each value is the median of N repetitions ...' when the entries were repeated."""
    counts = sorted({e.get("repetitions", 1) for e in entries})
    if counts == [1] or not counts:
        return ""
    shown = str(counts[0]) if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return (f" Each value is the median of {shown} repetitions (run in random interleaved "
            "order by `--run`).")


def termination_section(times, prefix, title, plot_name, order=()):
    data = family(times, prefix)
    if not data:
        return "", {}
    sizes = sorted({size for (_, size) in data})
    policies = policies_of(data, order)
    rows = []
    slopes = {}
    for p in policies:
        pts = [(s, data[(p, s)]["cpu_ns"]) for s in sizes if (p, s) in data]
        fit = fit_loglog(pts)
        slopes[p] = fit[0] if fit else None
        rows.append([f"`{p}`"] + [fmt_ns(data[(p, s)]["cpu_ns"]) if (p, s) in data else "-"
                                  for s in sizes]
                    + [f"{fit[0]:.2f}" if fit else "-"])
    text = [f"### {title}", "",
            "CPU time of one search-loop iteration's termination work (the check before the "
            "expansion, the hooks during it, the check after it; two checks), per open-list "
            "size (both directions together). `exhaustive` is the harness alone (no-op hooks): "
            "subtract it for a policy's own cost. Slope: least-squares exponent of time "
            "against size (0 = constant, 1 = linear)." + repetitions_note(data.values()), "",
            table(["policy"] + [size_label(s) for s in sizes] + ["log-log slope"], rows)]
    if plot_name:
        text += ["", f"![check cost against open-list size]({plot_name})"]
    return "\n".join(text), data


def targets_section(times, term):
    rows = []

    def verdict(ok):
        return "met" if ok else "**not met**"

    harness = {s: e["cpu_ns"] for (q, s), e in term.items() if q == "exhaustive"}
    for p in ["first-intersection", "meet", "meet-safe"]:
        cells = sorted((s, e["cpu_ns"]) for (q, s), e in term.items() if q == p)
        if not cells:
            continue
        # Two checks per iteration; the policy's own cost is net of the harness (exhaustive).
        net = [(s, (t - harness[s]) / 2) for s, t in cells if s in harness]
        worst_gross = max(cells, key=lambda c: c[1])
        text = (f"per check, net of the harness: worst {fmt_ns(max(n for _, n in net))} "
                if net else "")
        text += (f"(gross, harness included: worst {fmt_ns(worst_gross[1] / 2)} at "
                 f"{size_label(worst_gross[0])})")
        ok = max(n for _, n in net) <= 20 if net else worst_gross[1] / 2 <= 20
        rows.append([f"`{p}` <= 20 ns per check at every size", text, verdict(ok)])
    mm = sorted((s, e["cpu_ns"]) for (q, s), e in term.items() if q == "mm")
    if len(mm) >= 2:
        growth = mm[-1][1] / mm[0][1]
        log_growth = math.log(mm[-1][0]) / math.log(mm[0][0])
        rows.append(["`mm` logarithmic in the open-list size (time grows at most 2x as fast "
                     "as log n)",
                     f"{fmt_ns(mm[0][1])} at {size_label(mm[0][0])} to {fmt_ns(mm[-1][1])} at "
                     f"{size_label(mm[-1][0])}: x{growth:.1f}, log n x{log_growth:.1f}",
                     verdict(growth <= 2 * log_growth)])
    if ("mm-naive", 10000) in term and ("meet", 10000) in term:
        ratio = term[("mm-naive", 10000)]["cpu_ns"] / term[("meet", 10000)]["cpu_ns"]
        rows.append(["`mm-naive` at 1e4 >= 100x `meet`", f"{ratio:.0f}x", verdict(ratio >= 100)])
    for name, label, limit in [("BM_SteerCostAndTau/double_integrator_2d", "DI", 300),
                               ("BM_SteerCostAndTau/linearized_quadrotor", "LQ", 1500)]:
        if name in times:
            ns = times[name]["cpu_ns"]
            rows.append([f"steering <= {limit / 1000:g} us per pair ({label})", fmt_ns(ns),
                         verdict(ns <= limit)])
    if "isValid/lab_dir/fast" in times:
        ns = times["isValid/lab_dir/fast"]["cpu_ns"]
        fcl = times.get("isValid/lab_dir/fcl")
        rows.append(["collision check of one state in lab_dir <= 100 ns (fast path)",
                     fmt_ns(ns) + (f" (FCL: {fmt_ns(fcl['cpu_ns'])})" if fcl else ""),
                     verdict(ns <= 100)])
    scaling = family(times, "Scaling")
    for system in sorted({m for (m, _) in scaling}):
        pts = sorted((n, e["cpu_ns"]) for (m, n), e in scaling.items() if m == system)
        fit = fit_loglog(pts)
        if fit:
            a, b = pts[0][0], pts[-1][0]
            nlogn = nlogn_slope(a, b)
            rows.append([f"time per batch grows no faster than n log n ({system})",
                         f"fitted exponent {fit[0]:.2f} (n log n: {nlogn:.2f})",
                         verdict(fit[0] <= nlogn)])
    for system, pts in run_batch_points(times).items():
        fit = fit_loglog([(x, y) for x, y, _ in pts])
        if fit:
            a, b = pts[0][0], pts[-1][0]
            nlogn = nlogn_slope(a, b)
            rows.append([f"time per batch in a run grows no faster than n log n ({system})",
                         f"fitted exponent {fit[0]:.2f} over {a:.0f}-{b:.0f} samples "
                         f"(n log n: {nlogn:.2f})", verdict(fit[0] <= nlogn)])
    shares = [(n, e["counters"].get("hook_share")) for n, e in times.items()
              if n.startswith("InSitu/") and n.split("/")[2] in ("meet", "meet-safe",
                                                                 "first-intersection-then-meet")]
    shares = [(n, v) for n, v in shares if v is not None]
    if shares:
        worst = max(shares, key=lambda x: x[1])
        rows.append(["termination checks < 1% of a search's time (MEET-style policies, in situ)",
                     f"worst {100 * worst[1]:.3f}% (`{worst[0]}`)", verdict(worst[1] < 0.01)])
    if not rows:
        return ""
    return "\n".join(["## Targets (issue 11)", "",
                      table(["target", "measured", "verdict"], rows)])


def expansion_section(times):
    data = {}
    parts = ["neighbours-rdisc", "neighbours-knn", "steering", "validation", "queue"]
    for name, entry in times.items():
        if not name.startswith("Expansion/"):
            continue
        fields = name.split("/")[1:]
        if len(fields) == 2:
            data[("whole",) + (fields[0], int(fields[1]))] = entry
        elif len(fields) == 3 and fields[2].isdigit():
            data[(fields[0], fields[1], int(fields[2]))] = entry
    if not data:
        return ""
    rows = []
    for system in sorted({k[1] for k in data}):
        for n in sorted({k[2] for k in data if k[1] == system}):
            whole = data.get(("whole", system, n))
            arcs = whole["counters"].get("arcs") if whole else None
            row = [system, n, f"{arcs:.0f}" if arcs is not None else "-",
                   fmt_ns(whole["cpu_ns"]) if whole else "-"]
            for part in parts:
                e = data.get((part, system, n))
                row.append(fmt_ns(e["cpu_ns"]) if e else "-")
            per_arc = [data.get((p, system, n)) for p in ("steering", "validation")]
            row += [fmt_ns(e["counters"].get("per_arc", 0) * 1e9) if e else "-" for e in per_arc]
            rows.append(row)
    return "\n".join([
        "## One vertex expansion", "",
        "A vertex of a fresh search on the lab's first batch (uniform valid samples, PRM* "
        "r-disc radius over OMPL's GNAT, as BTIT* builds it), every arc improving g: the "
        "neighbour query, the steering cost of every arc, the validation of every arc (200 "
        "trajectory states) and the queue pushes of the valid successors. Each part alone on "
        "the same vertices; CPU time per expansion, and per arc for steering and validation.",
        "",
        table(["system", "samples", "arcs", "expansion"] + parts
              + ["steering per arc", "validation per arc"], rows)])


def neighbours_section(times):
    data = {}
    for name, entry in times.items():
        fields = name.split("/")
        if fields[0] == "Neighbours" and len(fields) == 5 and fields[4].isdigit():
            data[(fields[1], fields[2], fields[3], int(fields[4]))] = entry
    if not data:
        return ""
    sizes = sorted({k[3] for k in data})
    rows = []
    for system in sorted({k[2] for k in data}):
        for query in ["rdisc", "knn"]:
            for structure in ["gnat", "gnat-safe", "sqrt-approx", "linear"]:
                cells = [data.get((structure, query, system, n)) for n in sizes]
                if not any(cells):
                    continue
                found = [c["counters"].get("found") for c in cells if c]
                rows.append([system, query, f"`{structure}`"]
                            + [fmt_ns(c["cpu_ns"]) if c else "-" for c in cells]
                            + [f"{found[-1]:.0f}" if found else "-"])
    return "\n".join([
        "## Neighbour queries", "",
        "One query from a graph vertex: r-disc with the batch's PRM* radius, k-nearest with "
        "its k (BTIT*'s settings at that size). `gnat` is what btit uses "
        "(NearestNeighborsGNATNoThreadSafety); `gnat-safe` OMPL's thread-safe GNAT; "
        "`sqrt-approx` is approximate. CPU time per query; `found`: neighbours per query at the "
        "largest size, averaged over the queries that structure made (the structures made "
        "different numbers of queries from the same list, so it differs a little).", "",
        table(["system", "query", "structure"] + [size_label(n) for n in sizes]
              + ["found"], rows)])


def insitu_section(times):
    rows = []
    for name, e in sorted(times.items()):
        fields = name.split("/")
        if fields[0] != "InSitu" or len(fields) != 4:
            continue
        c = e["counters"]
        rows.append([fields[1], f"`{fields[2]}`", fields[3], fmt_ns(e["cpu_ns"]),
                     f"{c.get('expansions', 0):.0f}", f"{c.get('checks_per_expansion', 0):.2f}",
                     fmt_ns(c.get("hook_seconds", 0) * 1e9),
                     f"{100 * c.get('hook_share', 0):.3f}%"])
    if not rows:
        return ""
    return "\n".join([
        "## Termination checks inside a search (in situ)", "",
        "A later batch's search as the planner runs it: C0 from a `meet-safe` search over half "
        "the samples, then a search over all of them with cold edge caches (every steering "
        "cost and edge check paid) and the policy's hooks timed with steady_clock around each "
        "call (clock reads included: an upper bound). Share = time in the hooks / wall time of "
        "the search. The trial-record version of this table is "
        "`analysis/termination_overhead.py` (needs BTIT*'s `termination seconds` property).", "",
        table(["system", "policy", "samples", "search (CPU)", "expansions",
               "checks per expansion", "time in hooks", "share of the search"], rows)])


def scaling_section(times):
    data = family(times, "Scaling")
    if not data:
        return ""
    sizes = sorted({s for (_, s) in data})
    systems = sorted({m for (m, _) in data})
    rows = []
    for system in systems:
        for n in sizes:
            e = data.get((system, n))
            if not e:
                continue
            c = e["counters"]
            steering = c.get("steering", 0)
            solved = c.get("solved")
            rows.append([system, n, fmt_ns(e["cpu_ns"]), f"{c.get('expansions', 0):.0f}",
                         f"{steering:.0f}",
                         fmt_ns(e["cpu_ns"] / steering) if steering else "-",
                         f"{solved:.0%}" if solved is not None else
                         ("none" if not math.isfinite(c.get("cost", math.inf)) else "yes")])
    fits = []
    for system in systems:
        pts = [(n, data[(system, n)]) for n in sizes if (system, n) in data]
        fit = fit_loglog([(n, e["cpu_ns"]) for n, e in pts])
        work = fit_loglog([(n, e["counters"]["steering"]) for n, e in pts
                           if e["counters"].get("steering")])
        per = fit_loglog([(n, e["cpu_ns"] / e["counters"]["steering"]) for n, e in pts
                          if e["counters"].get("steering")])
        fits.append(f"{system}: time {fit[0]:.2f}" if fit else f"{system}: -")
        if fit and work and per:
            fits[-1] += f" (steering evaluations {work[0]:.2f}, time per evaluation {per[0]:.2f})"
    return "\n".join([
        "## Time per batch (scaling)", "",
        "BTIT* (the paper's defaults; `-knn`: with `connection` k-nearest) with one batch of "
        "that many samples (`samples_per_batch`, `max_batches` 1): CPU time of solve(), i.e. the "
        "direct start-goal search and one batch (sampling, the search with its steering and edge "
        "checks), the mean over sampler seeds 1-3, and the mean work: expansions and steering "
        "evaluations (each arc the search looked at). `solved`: share of the seeds whose batch "
        "connected start and goal (the paper's policy then stops at the first intersection; a "
        "batch that does not connect searches its whole component).", "",
        table(["variant", "samples", "time per batch", "expansions", "steering evaluations",
               "time per evaluation", "solved"], rows), "",
        "Fitted exponents against samples (log-log least squares; n log n has about 1.15 over "
        "this range): " + "; ".join(fits) + "."])


def nlogn_slope(a, b):
    """The log-log slope of n log n between a and b: 1 + (ln ln b - ln ln a) / (ln b - ln a)."""
    return 1 + (math.log(math.log(b)) - math.log(math.log(a))) / math.log(b / a)


def run_batch_points(times):
    """{variant: [(samples in the graph, cpu ns per batch, entry)]} of RunBatches/, by samples.
    The x of a point is the graph's measured size (the `samples` counter), not the nominal one."""
    out = {}
    for (system, _), e in family(times, "RunBatches").items():
        samples = e["counters"].get("samples")
        if samples:
            out.setdefault(system, []).append((samples, e["cpu_ns"], e))
    return {system: sorted(pts, key=lambda p: p[0]) for system, pts in sorted(out.items())}


def run_batches_section(times):
    data = run_batch_points(times)
    if not data:
        return ""
    rows, fits = [], []
    for system, pts in data.items():
        for samples, ns, e in pts:
            c = e["counters"]
            steering = c.get("steering", 0)
            rows.append([system, f"{samples:.0f}", f"{c.get('batch', 0):.0f}", fmt_ns(ns),
                         f"{c.get('expansions', 0):.0f}", f"{steering:.0f}",
                         fmt_ns(ns / steering) if steering else "-",
                         "yes" if c.get("solved") else "no"])
        fit = fit_loglog([(x, y) for x, y, _ in pts])
        work = fit_loglog([(x, e["counters"]["steering"]) for x, _, e in pts
                           if e["counters"].get("steering")])
        if fit:
            text = (f"{system}: time {fit[0]:.2f} (n log n over {pts[0][0]:.0f}-{pts[-1][0]:.0f}: "
                    f"{nlogn_slope(pts[0][0], pts[-1][0]):.2f}")
            fits.append(text + (f"; steering evaluations {work[0]:.2f})" if work else ")"))
    return "\n".join([
        "## Time per batch in a run (scaling)", "",
        "One BTIT* run (seed 1) as the paper's experiments run it: 200 samples per batch on "
        "lab_dir, 300 on lab_lq, the other parameters at their defaults (`-knn`: `connection` "
        "k-nearest), batch after batch on one growing graph (persistent trees searched again, "
        "informed samples, pruning). Once the graph holds the row's size, three batches are "
        "timed one by one (pruning, sampling, the search with its steering and edge checks): "
        "CPU time per batch against the samples in the graph after it (`samples`, live "
        "vertices without the roots; mean of the three), the first timed batch, and the work "
        "per batch. The previous section is one batch of n samples from nothing; this one is "
        "what a batch costs when the graph has grown to n.", "",
        table(["variant", "samples", "batch", "time per batch", "expansions",
               "steering evaluations", "time per evaluation", "solved"], rows), "",
        "Fitted exponents against the samples in the graph (log-log least squares): " +
        "; ".join(fits) + "."])


def errors_section(runs):
    """Benchmarks that ended with an error (SkipWithError): listed, never silently left out."""
    rows = []
    for run in runs:
        for b in run["benchmarks"]:
            if b.get("error_occurred"):
                rows.append([f"`{base_name(b.get('run_name', b['name']))}`",
                             b.get("error_message", "")])
    if not rows:
        return ""
    return "\n".join(["## Benchmarks that reported an error", "",
                      "Left out of every table above.", "",
                      table(["benchmark", "error"], rows)])


def steering_collision_section(times):
    rows = []
    for name, entry in sorted(times.items()):
        if name.startswith("BM_") or name.startswith("isValid/"):
            rows.append([f"`{name}`", fmt_ns(entry["cpu_ns"])])
    if not rows:
        return ""
    return "\n".join(["## Steering and collision checks (bench_steering, bench_collision)", "",
                      table(["benchmark", "CPU time per call"], rows)])


def plot_termination(path, families, order):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    styles = {"Termination": "-", "TerminationLq": "--"}
    for prefix, data in families.items():
        policies = policies_of(data, order)
        for i, p in enumerate(policies):
            pts = sorted((s, e["cpu_ns"]) for (q, s), e in data.items() if q == p)
            label = p if prefix == "Termination" else None
            ax.plot([s for s, _ in pts], [t for _, t in pts], styles.get(prefix, "-"),
                    marker="o", color=f"C{i}", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("open-list size (both directions)")
    ax.set_ylabel("CPU time per loop iteration (ns)")
    ax.set_title("Termination check cost (solid: lab_dir data, dashed: lab_lq)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    os.chmod(path, 0o644)
    plt.close(fig)


def render(runs, plot_path=None, notes=None, command=None):
    """The report's Markdown text; writes the plot to plot_path when given."""
    times = benchmark_times(runs)
    order = policy_order(runs)
    plot_name = os.path.basename(plot_path) if plot_path else None
    dir_text, dir_data = termination_section(times, "Termination", "From lab_dir's open lists",
                                             plot_name, order)
    lq_text, lq_data = termination_section(times, "TerminationLq", "From lab_lq's open lists",
                                           None, order)
    if plot_path and (dir_data or lq_data):
        plot_termination(plot_path, {k: v for k, v in
                                     (("Termination", dir_data), ("TerminationLq", lq_data))
                                     if v}, order)
    parts = ["# btit benchmarks", "",
             "Generated by `analysis/bench_report.py`; do not edit by hand (notes come from "
             "`experiments/bench/NOTES.md`). The benchmarks are described in "
             "`experiments/bench/bench_search.cpp`; the termination workload in "
             "`experiments/bench/TerminationBench.h`."]
    if command:
        parts += ["", f"Command: `{command}`"]
    parts += ["", machine_section(runs)]
    targets = targets_section(times, dir_data)
    if targets:
        parts += ["", targets]
    if dir_text or lq_text:
        parts += ["", "## Termination checks"]
        parts += [t for t in ("", dir_text, "", lq_text) if t is not None]
    for section in (insitu_section(times), expansion_section(times), neighbours_section(times),
                    scaling_section(times), run_batches_section(times),
                    steering_collision_section(times), errors_section(runs)):
        if section:
            parts += ["", section]
    if notes:
        parts += ["", notes.strip()]
    return "\n".join(parts).rstrip() + "\n"


# --------------------------------------------------------------------------------------------
# Running the suite.

def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return platform.processor() or "unknown"
    fields = dict(line.split(":", 1) for line in out.splitlines() if ":" in line)
    model = fields.get("Model name", "unknown").strip()
    cores = fields.get("CPU(s)", "?").strip()
    return f"{model}, {cores} CPUs"


def btit_version():
    try:
        return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty", "--tags"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


# The termination families in one bench_search invocation of their own, with repetitions.
TERMINATION_FILTER = "^Termination"


def suite_commands(bin_dir, min_time, bench_filter, repetitions):
    """(binary, extra arguments) of each invocation --run makes. The termination checks differ
    by a few ns at 1e5-1e6 open vertices, where one run on a shared VM varies by 25%, so with
    repetitions > 1 they run apart from the rest of bench_search, each benchmark that many times
    in random interleaved order (Google Benchmark's own), and the report reads the medians."""
    commands = []
    for name in SUITE:
        binary = os.path.join(bin_dir, name)
        base = [f"--benchmark_min_time={min_time}"]
        if name != "bench_search":
            commands.append((binary, base))
            continue
        repeated = base + [f"--benchmark_repetitions={repetitions}",
                           "--benchmark_enable_random_interleaving=true",
                           "--benchmark_report_aggregates_only=true"]
        if bench_filter:
            commands.append((binary, (repeated if repetitions > 1 else base) +
                             [f"--benchmark_filter={bench_filter}"]))
        elif repetitions > 1:
            commands.append((binary, base + [f"--benchmark_filter=-{TERMINATION_FILTER}"]))
            commands.append((binary, repeated + [f"--benchmark_filter={TERMINATION_FILTER}"]))
        else:
            commands.append((binary, base))
    return commands


def run_suite(bin_dir, min_time, bench_filter, repetitions=1):
    runs = []
    context = f"cpu_model={cpu_model().replace(',', ';')},btit_version={btit_version()}"
    for binary, extra in suite_commands(bin_dir, min_time, bench_filter, repetitions):
        if not os.access(binary, os.X_OK):
            raise ReportError(f"--run: {binary}: not an executable (build it first)")
        with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
            out = tmp.name
        command = [binary, f"--benchmark_out={out}", "--benchmark_out_format=json",
                   f"--benchmark_context={context}"] + extra
        print("running:", " ".join(command), file=sys.stderr)
        subprocess.run(command, check=True, stdout=sys.stderr)
        runs += load_runs([out])
        os.unlink(out)
    return runs


def shown_path(path):
    """path relative to the repository when inside it, else as given."""
    relative = os.path.relpath(os.path.abspath(path), ROOT)
    return path if relative.startswith("..") else relative


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="*", help="saved Google Benchmark JSON files")
    parser.add_argument("--run", action="store_true", help="run the suite first")
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"),
                        help="where the benchmarks are (default build/bin)")
    parser.add_argument("--min-time", default="0.2", help="--benchmark_min_time for --run")
    parser.add_argument("--filter", default="", help="--benchmark_filter for bench_search")
    parser.add_argument("--repetitions", type=int, default=5,
                        help="for --run: interleaved repetitions of each termination benchmark "
                        "(the report shows their median; 1: one run like the rest)")
    parser.add_argument("--save", help="write the combined run (JSON) here")
    parser.add_argument("-o", "--output", required=True, help="the report (Markdown)")
    parser.add_argument("--plot", help="the plot (PNG); default: termination.png beside -o")
    parser.add_argument("--notes", help="Markdown appended verbatim (default: NOTES.md beside "
                        "-o when it exists)")
    args = parser.parse_args(argv)
    try:
        if not args.run and not args.runs:
            raise ReportError("give saved runs or --run")
        if args.repetitions < 1:
            raise ReportError(f"--repetitions: must be >= 1, got {args.repetitions}")
        runs = run_suite(args.bin, args.min_time, args.filter, args.repetitions) \
            if args.run else []
        runs += load_runs(args.runs)
        if args.save:
            with open(args.save, "w", encoding="utf-8") as f:
                json.dump({"runs": runs}, f, indent=1)
                f.write("\n")
        out_dir = os.path.dirname(os.path.abspath(args.output))
        if not os.path.isdir(out_dir):
            raise ReportError(f"-o: {args.output}: its folder does not exist")
        plot = args.plot or os.path.join(out_dir, "termination.png")
        notes_path = args.notes or os.path.join(out_dir, "NOTES.md")
        notes = None
        if os.path.exists(notes_path):
            with open(notes_path, encoding="utf-8") as f:
                notes = f.read()
        elif args.notes:
            raise ReportError(f"--notes: {args.notes}: no such file")
        shown = ["/usr/bin/python3 analysis/bench_report.py"] + \
            (["--run", "--min-time", args.min_time] if args.run else []) + \
            (["--repetitions", str(args.repetitions)] if args.run and args.repetitions != 5
             else []) + \
            ([f"--filter '{args.filter}'"] if args.run and args.filter else []) + \
            [shown_path(p) for p in args.runs] + \
            (["--save", shown_path(args.save)] if args.save else []) + \
            ["-o", shown_path(args.output)]
        text = render(runs, plot, notes, " ".join(shown))
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    except ReportError as e:
        print(f"bench_report: error: {e}", file=sys.stderr)
        return 2
    except subprocess.CalledProcessError as e:
        print(f"bench_report: error: {e.cmd[0]} exited with {e.returncode}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
