#!/usr/bin/env bash
# btit's main job on a fresh Debian 12 machine: installs, builds, plans on the paper's DI lab
# with every registered planner (solution files and pictures), then runs the paper's DI
# experiment through the runner and exports it for OMPL's Planner Arena, and ends with a quick
# study's replication of the committed one (scripts/reproduce.sh --quick into
# results/main/quick/: README.md, REPLICATION.md). Outputs go to results/main/. BTIT_TRIALS
# (default 10; the paper: 100) sets the trials per planner, BTIT_LQ=1 adds the LQ lab
# experiment (10 s trials).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
btit="${BTIT_BUILD_DIR:-$root/build}/bin/btit"
out="$root/results/main"
trials="${BTIT_TRIALS:-10}"
mkdir -p "$out"
cd "$root"

echo "== optimal steering (btit steer)"
"$btit" steer --system double_integrator_2d --from 1,1,0,0 --to 13,7,0,0
"$btit" steer --system linearized_quadrotor --from 1.5,1.5,1.5,0,0,0,0,0,0,0 --to 16.5,8.5,6.5,0,0,0,0,0,0,0

problem=environments/worlds/lab_dir.problem.json
for planner in $("$btit" plan --list-planners); do
  echo "== btit plan: $planner on $problem (2 s, seed 1)"
  status=0
  "$btit" plan "$problem" --planner "$planner" --time 2 --seed 1 --out "$out/lab_dir_$planner.json" || status=$?
  if [ "$status" -eq 0 ]; then
    /usr/bin/python3 analysis/render.py "$problem" --solution "$out/lab_dir_$planner.json" -o "$out/lab_dir_$planner.png"
    echo "   rendered $out/lab_dir_$planner.png"
  else
    echo "   no solution (exit $status)"
  fi
done

experiments=(dir)
if [ "${BTIT_LQ:-0}" = 1 ]; then experiments+=(lq); fi
for name in "${experiments[@]}"; do
  echo "== btit run experiments/paper/$name.json ($trials trials per planner, 1 job)"
  "$btit" run "experiments/paper/$name.json" --out "$out/paper_$name" --trials "$trials" --jobs 1
  "$btit" export-ompl "$out/paper_$name" -o "$out/paper_$name.log"
  rm -f "$out/paper_$name.db"
  ompl_benchmark_statistics "$out/paper_$name.log" -d "$out/paper_$name.db" >/dev/null
  echo "   $out/paper_$name/trials.jsonl, Planner Arena database $out/paper_$name.db"
  /usr/bin/python3 analysis/summarize.py "$out/paper_$name" | tee "$out/paper_$name.summary.md"
  /usr/bin/python3 analysis/plot_results.py "$out/paper_$name" -o "$out/paper_$name.png" --log-time
done

# The whole study in miniature: two short trials of every experiment descriptor (0.5 s, 2 s for
# the quadrotor's), Theorem 1 on 100 graphs per system, the report made from those results and
# their replication of the committed study (the full study: scripts/reproduce.sh; the committed
# report: paper/README.md). A new study each time: an earlier run's is main.sh's own output.
quick="$out/quick"
rm -rf "$quick"
echo "== scripts/reproduce.sh --quick (2 short trials of every experiment, a few minutes)"
"$root/scripts/reproduce.sh" --quick --jobs "$(nproc)" --out "$quick" > "$out/reproduce_quick.log"
echo "   $quick/README.md (figures in $quick/figures/); its replication of the committed study,"
echo "   exploratory (2 trials per configuration give no verdicts):"
sed -n '/^## Replication/,/^| claim or hypothesis/p' "$quick/REPLICATION.md" | grep -v '^| claim or hypothesis'
