#!/usr/bin/env bash
# Where a planning run's time goes, by the frames of each perf sample's stack (cpu-clock, dwarf):
#   steering    in btit::dynamics below SteeringModel::solve (a steering problem being solved,
#               whoever asked), or in btit::dynamics outside the checks;
#   checks      inside MotionChecks::check or the adapter's motion or state validity checks
#               (collision and bounds of an edge's trajectory states, and of samples; building
#               the trajectory), minus any solve they ask for;
#   cache       in SteeringModel::solve itself: hashing, looking up, storing, counting;
#   other       the rest (search, graph, neighbour queries, sampling, allocation, ...).
# "together" is steering + checks: the work the target of #11 ("steering and collision
# checking take at least 80% of BTIT*'s time") counts.
# usage: experiments/bench/perf_share.sh BINARY PROBLEM SECONDS [plan options ...]
#        (the planner is btitstar unless the options name one with --planner)
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 BINARY PROBLEM SECONDS [plan options ...]" >&2
  exit 2
fi
B="$1"; P="$2"; T="$3"; shift 3
planner=(--planner btitstar)
for a in "$@"; do [ "$a" = "--planner" ] && planner=(); done
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
if ! perf record -q -F 1000 --call-graph dwarf,16384 -o "$D/p.data" "$B" plan "$P" "${planner[@]}" \
    --seed 1 --time "$T" --out "$D/plan.json" "$@" > "$D/plan.log" 2>&1; then
  echo "$0: the run failed:" >&2
  cat "$D/plan.log" >&2
  exit 1
fi
perf script -i "$D/p.data" 2>/dev/null | /usr/bin/python3 -c '
import sys, json
counts = {"steering": 0, "checks": 0, "cache": 0, "other": 0}
stack = []
CHECKS = ("MotionChecks::check", "TrajectoryMotionValidator", "ValidityChecker", "CollisionChecker")
def category(frames):
    # frames: leaf first. A solve is steering wherever it is asked from; SteeringModel::solve
    # without a dynamics frame below it is the cache (hash, lookup, store, counters).
    for k, f in enumerate(frames):
        if "SteeringModel::solve" in f:
            return "steering" if any("btit::dynamics::" in g for g in frames[:k]) else "cache"
    if any(c in f for f in frames for c in CHECKS):
        return "checks"
    if any("btit::dynamics::" in f for f in frames):
        return "steering"
    return "other"
def flush():
    if stack:
        counts[category(stack)] += 1
for line in sys.stdin:
    if not line.strip():
        flush(); stack.clear(); continue
    if line.startswith((" ", "\t")):
        stack.append(line.strip())
flush()
n = sum(counts.values())
d = json.load(open(sys.argv[1]))
share = {k: 100.0 * v / n for k, v in counts.items()}
print("samples %d: steering %.1f%%, checks %.1f%%, together %.1f%%; steering cache %.1f%%, "
      "other %.1f%%; steering solves %d, cost %.2f" % (
          n, share["steering"], share["checks"], share["steering"] + share["checks"],
          share["cache"], share["other"], d["counters"]["steering_solves"], d.get("cost", float("inf"))))
' "$D/plan.json"
