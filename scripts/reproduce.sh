#!/usr/bin/env bash
# The whole study in one command: every experiment descriptor under experiments/ (paper,
# headline, components, ablations, baselines) run into raw results, then the report written
# from those results and nothing else (analysis/report.py).
#
#   scripts/reproduce.sh           each descriptor at its own trials and budget, into
#                                  paper/results/NAME/ (trials.jsonl.gz, descriptor.json,
#                                  version.json, machine.json), then paper/README.md and
#                                  paper/figures/. About 13.3 h of trials at --jobs 1 (the sum of
#                                  trials x budget, 47,895 s, plus about 2% process overhead).
#   scripts/reproduce.sh --quick   2 trials of each at a short budget (0.5 s, 2 s for the
#                                  quadrotor's 10 s experiments) into results/quick/, and the
#                                  report results/quick/README.md: a few minutes.
#
# Options: --jobs N (default 1: times are the measurement; two trials on two cores share a
# machine), --only REGEX (descriptor paths matching it), --report-only (no trials, only the
# report from what is there), --out DIR. A run resumes: the finished trials of each experiment
# are kept (a committed trials.jsonl.gz is unpacked first and packed again afterwards).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=/usr/bin/python3
quick=0
jobs=1
only=""
report_only=0
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift ;;
    --only) only="${2:?--only needs a regular expression}"; shift ;;
    --report-only) report_only=1 ;;
    --out) out="${2:?--out needs a directory}"; shift ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$jobs" in ''|*[!0-9]*|0) echo "reproduce.sh: error: --jobs: expected a positive integer, got '$jobs'" >&2; exit 2 ;; esac

if [ "$quick" = 1 ]; then
  out="${out:-results/quick}"
  report="$out/README.md"
  figures="$out/figures"
else
  out="${out:-paper/results}"
  report="paper/README.md"
  figures="paper/figures"
fi
btit="${BTIT_BUILD_DIR:-$root/build}/bin"
if [ ! -x "$btit/btit" ]; then
  "$root/scripts/build.sh"
fi
mkdir -p "$out"
cd "$root"

# The study's folders of experiments/, as analysis/report.py lists them (report.STUDY).
groups="$("$py" -c 'import sys; sys.path.insert(0, "analysis"); import report; print(" ".join(report.STUDY))')"
descriptors=()
for group in $groups; do
  for file in experiments/$group/*.json; do
    if [ -n "$only" ] && ! [[ "$file" =~ $only ]]; then continue; fi
    descriptors+=("$file")
  done
done

if [ "$report_only" = 0 ]; then
  for file in "${descriptors[@]}"; do
    name="$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$file")"
    dir="$out/$name"
    overrides=()
    if [ "$quick" = 1 ]; then
      budget="$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1])).get("time", 2.0))' "$file")"
      short=0.5
      if "$py" -c 'import sys; sys.exit(0 if float(sys.argv[1]) >= 10 else 1)' "$budget"; then short=2; fi
      overrides=(--trials 2 --time "$short")
    fi
    echo "== $file -> $dir ${overrides[*]}"
    if [ -f "$dir/trials.jsonl.gz" ] && [ ! -f "$dir/trials.jsonl" ]; then
      gzip -dkc "$dir/trials.jsonl.gz" > "$dir/trials.jsonl"
    fi
    "$btit/btit" run "$file" --out "$dir" --jobs "$jobs" --progress lines "${overrides[@]}"
    # Packed without a name or a time stamp, so that the same trials give the same bytes.
    gzip -9nf "$dir/trials.jsonl"
  done
  echo "== btit_theorem1"
  if [ "$quick" = 1 ]; then
    "$btit/btit_theorem1" --instances 100 --json "$out/theorem1.json" > "$out/theorem1.md"
  else
    "$btit/btit_theorem1" --json "$out/theorem1.json" > "$out/theorem1.md"
  fi
fi

echo "== report -> $report"
"$py" analysis/report.py "$out" -o "$report" --figures "$figures" \
  --theorem1 "$out/theorem1.json" --bench experiments/bench/README.md \
  --setup paper/setup.md --descriptors experiments
