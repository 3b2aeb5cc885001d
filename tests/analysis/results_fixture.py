"""Results directories written by hand for the analysis tests.

The analysis tools read trial records through analysis/trial_records.py, which checks every
record as btit does (experiments/trial_record.schema.json, and the record's place in the
experiment of descriptor.json). A test states only the fields it is about; complete() fills in
the rest the way btit run writes them, and write_results() writes a descriptor.json whose
configurations, trial count, time and seed those records belong to (other keys only when the
test gives them).
"""

import copy
import gzip
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis"))
import trial_records  # noqa: E402

SEED = 7


def _defaults(time_limit):
    return {
        "status": "solved",
        "parameters": {},
        "adapter": {"states_per_edge": 200, "heuristic": "steering"},
        "setup_time": 0.02,
        "improvements": [],
        "first_solution": None,
        "final_cost": None,
        "progress": {},
        "counters": {"steering_calls": 0, "steering_solves": 0, "motion_checks": 0,
                     "state_checks": 0},
        "planning_time": time_limit,
        "wall_time": time_limit + 0.03,
        "overhead": {"total": 0.03},
        "peak_memory_kib": 1024,
        "exit": {"code": 0},
        "jobs": 1,
        "host": "test",
        "btit_version": "test",
    }


def _place_in_worlds(records, descriptor):
    """Records of a world-family sweep (with a "world") get the trial index btit gives them:
    repetition r on world w of W is trial r x W + w (experiments/runner/Descriptor.h), the
    repetition counted per label and world in record order. The worlds are the descriptor's
    problem.generated, else the records' worlds by parameter and seed, which then become the
    descriptor's family problem. A world that is not one of them (bad input) is left as it is."""
    worlds = [r["world"] for r in records if isinstance(r.get("world"), dict)]
    if not worlds:
        return
    problem = descriptor.get("problem")
    if not (isinstance(problem, dict) and isinstance(problem.get("generated"), list)):
        units = sorted({(w.get("parameter"), w.get("seed")) for w in worlds
                        if isinstance(w.get("parameter"), (int, float))
                        and isinstance(w.get("seed"), int)})
        parameters = sorted({p for p, _ in units})
        problem = {"family": worlds[0].get("family"), "system": "double_integrator_2d",
                   "dimension": 2, "parameters": parameters,
                   "worlds": max(sum(p == q for q, _ in units) for p in parameters),
                   "first_seed": min(seed for _, seed in units),
                   "generated": [{"parameter": p, "seed": seed, "discarded": 0,
                                  "digest": "0" * 16} for p, seed in units]}
        descriptor["problem"] = problem
    index = {(e["parameter"], e["seed"]): w for w, e in enumerate(problem["generated"])}
    count = len(index)
    repetitions = {}
    for record in records:
        world = record.get("world")
        key = (world.get("parameter"), world.get("seed")) if isinstance(world, dict) else None
        if key not in index:
            continue
        repetition = repetitions.get((record.get("label"), key), 0)
        repetitions[(record.get("label"), key)] = repetition + 1
        record["trial"] = repetition * count + index[key]
    descriptor.setdefault("trials", max(repetitions.values()))


def complete(records, descriptor=None):
    """(descriptor, records): the records with every field btit writes filled in (fields they
    have are kept), and a descriptor they are trials of. Labels become configurations in order
    of first appearance (planner: the record's, else "bitstar"); a record without "trial" gets
    the next trial of its label, a record of a world family the trial of its world
    (_place_in_worlds); the time is the first record's time_limit (else 1.0)."""
    descriptor = copy.deepcopy(descriptor) if descriptor else {}
    records = [dict(record) for record in records]
    configs = []
    for record in records:
        if record.get("label") not in [label for label, _ in configs]:
            configs.append((record.get("label"), record.get("planner", "bitstar")))
    # Records that state their ordinals fix the order of the configurations.
    first = {}
    for record in records:
        if isinstance(record.get("ordinal"), int):
            first[record.get("label")] = min(first.get(record.get("label"), record["ordinal"]),
                                             record["ordinal"])
    if first:
        configs.sort(key=lambda config: first.get(config[0], float("inf")))
    _place_in_worlds(records, descriptor)
    time_limit = next((r["time_limit"] for r in records
                       if isinstance(r.get("time_limit"), (int, float))),
                      descriptor.get("time", 1.0))
    counts = {}
    for record in records:
        label = record.get("label")
        if "trial" not in record:
            record["trial"] = counts.get(label, 0)
        counts[label] = max(counts.get(label, 0), record["trial"] + 1
                            if isinstance(record["trial"], int) else 0)
    descriptor.setdefault("planners", [{"label": label, "planner": planner, "parameters": {},
                                        "adapter": {}} for label, planner in configs])
    descriptor.setdefault("trials", max([1] + list(counts.values())))
    descriptor.setdefault("time", time_limit)
    descriptor.setdefault("seed", SEED)
    index = {c["label"]: k for k, c in enumerate(descriptor["planners"])}
    for record in records:
        label = record.get("label")
        for key, value in _defaults(descriptor["time"]).items():
            record.setdefault(key, copy.deepcopy(value))
            if key in ("overhead", "counters") and isinstance(record[key], dict):
                for inner, default in value.items():
                    record[key].setdefault(inner, default)
        if label in index:
            record.setdefault("planner", descriptor["planners"][index[label]]["planner"])
            if isinstance(record["trial"], int):
                record.setdefault("ordinal", record["trial"] * len(index) + index[label])
                record.setdefault("seed", trial_records.derive_seed(descriptor["seed"], label,
                                                                    record["trial"]))
        record.setdefault("time_limit", descriptor["time"])
        if record["status"] == "solved" and not record["improvements"] and \
                record.get("first_solution"):
            record["improvements"] = [dict(record["first_solution"])]
    return descriptor, records


def write_results(directory, records, descriptor=None, packed=False, raw_lines=()):
    """Writes descriptor.json and trials.jsonl (trials.jsonl.gz when packed) of complete()'s
    records into directory; raw_lines are appended as they are (bad input). Returns the
    descriptor."""
    descriptor, records = complete(records, descriptor)
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "descriptor.json"), "w", encoding="utf-8") as stream:
        json.dump(descriptor, stream, indent=1)
    lines = [json.dumps(record) + "\n" for record in records] + [line for line in raw_lines]
    if packed:
        with gzip.open(os.path.join(directory, "trials.jsonl.gz"), "wt", encoding="utf-8") as f:
            f.writelines(lines)
    else:
        with open(os.path.join(directory, "trials.jsonl"), "w", encoding="utf-8") as f:
            f.writelines(lines)
    return descriptor
