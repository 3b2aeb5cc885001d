#!/usr/bin/env bash
# Shows that two btit binaries plan alike: runs the same fixed-seed, batch-limited `btit plan`
# (BTIT* in two modes and EIT*, on the DI and the quadrotor lab) with each and compares the
# solution files field by field, leaving out only what the clock measured (planning_time and
# the times of the improvements). Used to show that a refactoring changed no decision:
#   scripts/same_plans.sh OLD/bin/btit build/bin/btit
# Every batch size is given (100 on lab_dir, 300 on lab_lq: the plans these comparisons were
# first made with), so binaries from before and after btit's default became the paper's 200
# compare alike. Exit status 0 when every solution file is the same, 1 otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -eq 2 ] || { echo "usage: scripts/same_plans.sh OLD_BTIT NEW_BTIT" >&2; exit 2; }
old="$1"
new="$2"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
plans=(
  "lab_dir_btitstar|environments/worlds/lab_dir.problem.json --planner btitstar --seed 7 --set max_batches=10 --set samples_per_batch=100"
  "lab_dir_btitstar_lazy|environments/worlds/lab_dir.problem.json --planner btitstar --seed 7 --set max_batches=10 --set samples_per_batch=100 --set edge_evaluation=lazy --set tree_reuse=restart --set connection=k-nearest --set termination=mm"
  "lab_dir_eitstar|environments/worlds/lab_dir.problem.json --planner eitstar --seed 7 --set max_batches=10 --set batch_size=100"
  "lab_lq_btitstar|environments/worlds/lab_lq.problem.json --planner btitstar --seed 3 --set max_batches=4 --set samples_per_batch=300"
)
status=0
cd "$root"
for entry in "${plans[@]}"; do
  name="${entry%%|*}"
  args="${entry#*|}"
  for side in old new; do
    binary="$old"
    [ "$side" = new ] && binary="$new"
    # shellcheck disable=SC2086
    "$binary" plan $args --time 60 --out "$scratch/$name.$side.json" >/dev/null
  done
  if /usr/bin/python3 - "$scratch/$name.old.json" "$scratch/$name.new.json" <<'PY'
import json, sys
def computed(path):
    solution = json.load(open(path))
    solution.pop("planning_time")
    for improvement in solution["improvements"]:
        improvement.pop("t")
    return solution
a, b = (computed(p) for p in sys.argv[1:3])
differing = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
if differing:
    print("differ in: " + ", ".join(differing))
    sys.exit(1)
print("same: cost %r, %d waypoints, %d trajectory states" %
      (a["cost"], len(a["waypoints"]), len(a["trajectory"])))
PY
  then echo "$name: identical"; else echo "$name: DIFFERENT"; status=1; fi
done
exit $status
