#!/usr/bin/env bash
# btit's main job on a fresh Debian 12 machine: installs, builds, plans on the paper's DI lab
# with each available planner, re-renders the solution, and prints a summary. Outputs go to
# results/main/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
btit="${BTIT_BUILD_DIR:-$root/build}/bin/btit"
out="$root/results/main"
mkdir -p "$out"
cd "$root"

echo "== optimal steering (btit steer)"
"$btit" steer --system double_integrator_2d --from 1,1,0,0 --to 13,7,0,0
"$btit" steer --system linearized_quadrotor --from 1.5,1.5,1.5,0,0,0,0,0,0,0 --to 16.5,8.5,6.5,0,0,0,0,0,0,0

problem=environments/worlds/lab_dir.problem.json
for planner in $("$btit" plan --list-planners); do
  echo "== $planner on $problem (2 s, seed 1)"
  status=0
  "$btit" plan "$problem" --planner "$planner" --time 2 --seed 1 --out "$out/lab_dir_$planner.json" || status=$?
  if [ "$status" -eq 0 ]; then
    /usr/bin/python3 analysis/render.py "$problem" "$out/lab_dir_$planner.json" -o "$out/lab_dir_$planner.png"
    echo "   rendered $out/lab_dir_$planner.png"
  else
    echo "   no solution (exit $status)"
  fi
done
