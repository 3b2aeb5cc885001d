#!/usr/bin/env bash
# Share of a BTIT* run's samples (perf, cpu-clock, dwarf stacks) in steering solves and in edge
# checks (collision, bounds, trajectory states), by the frames of each sample's stack.
# usage: experiments/bench/perf_share.sh BINARY PROBLEM SECONDS [--set ...]
B="$1"; P="$2"; T="$3"; shift 3
D=$(mktemp -d)
perf record -q -F 1000 --call-graph dwarf,16384 -o $D/p.data "$B" plan "$P" --planner btitstar --seed 1 --time "$T" --out $D/plan.json "$@" > /dev/null 2>&1
perf script -i $D/p.data 2>/dev/null | /usr/bin/python3 -c '
import sys, json
steer = coll = other = 0
stack = []
def flush():
    global steer, coll, other
    if not stack: return
    s = " ".join(stack)
    if "SteeringModel5solve" in s or "SteeringModel::solve" in s: steer += 1
    elif "MotionChecks5check" in s or "MotionChecks::check" in s: coll += 1
    else: other += 1
for line in sys.stdin:
    if not line.strip():
        flush(); stack.clear(); continue
    if line.startswith((" ", "\t")):
        stack.append(line.strip())
flush()
n = steer + coll + other
d = json.load(open(sys.argv[1]))
print("samples %d steering %.1f%% edge-checks %.1f%% together %.1f%% other %.1f%%; steering solves %d, cost %.2f" % (
    n, 100*steer/n, 100*coll/n, 100*(steer+coll)/n, 100*other/n, d["counters"]["steering_solves"], d["cost"]))
' $D/plan.json
rm -rf $D
