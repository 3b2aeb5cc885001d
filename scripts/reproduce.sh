#!/usr/bin/env bash
# A new study in one command: every experiment descriptor of the study's folders of
# experiments/ (paper, headline, components, ablations, baselines) run from this commit into a
# fresh directory, the report written from those results and nothing else, and its replication
# of the committed study (paper/results), claim by claim.
#
#   scripts/reproduce.sh           each descriptor at its own trials and budget into
#                                  results/reproduce/COMMIT/ (COMMIT: git describe of this tree),
#                                  then COMMIT/README.md (the report), COMMIT/REPLICATION.md and
#                                  COMMIT/figures/. About 15 h at --jobs 1 at the descriptors'
#                                  counts (53,100 s: the sum of trials x budget over every
#                                  configuration, plus about 2% process overhead).
#   scripts/reproduce.sh --quick   2 trials of each at a short budget (0.5 s, 2 s for the
#                                  quadrotor's 10 s experiments) into results/reproduce/COMMIT-quick/:
#                                  a few minutes; its report gives no verdicts (too few trials)
#                                  and its replication is headed exploratory.
#
# Nothing tracked is written: the target is a new directory (--out DIR to name it, never under
# paper/), and a non-empty one is refused unless --resume (continue a study that was cut off:
# finished trials are kept). Only --commit-results writes into paper/: it copies the finished
# study's experiments over paper/results/ (the experiments it holds; the others stay, and the
# report marks them stale), writes paper/replication.md (the new study against the committed
# one it replaces) and regenerates paper/README.md and paper/figures/.
#
# Options: --jobs N (default 1: times are the measurement; two trials on two cores share a
# machine), --only REGEX (descriptor paths matching it), --out DIR, --resume, --report-only
# (no trials: only the analysis of what is in the target), --against DIR (the study the
# replication compares with; default paper/results), --commit-results (above; with
# --report-only and no --out: regenerate the committed report from paper/results alone).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py=/usr/bin/python3
quick=0
jobs=1
only=""
report_only=0
out=""
resume=0
commit_results=0
against="paper/results"
command_line="scripts/reproduce.sh $*"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift ;;
    --only) only="${2:?--only needs a regular expression}"; shift ;;
    --report-only) report_only=1 ;;
    --out) out="${2:?--out needs a directory}"; shift ;;
    --resume) resume=1 ;;
    --against) against="${2:?--against needs a results directory}"; shift ;;
    --commit-results) commit_results=1 ;;
    -h|--help) sed -n '2,32p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
fail() { echo "reproduce.sh: error: $*" >&2; exit 2; }
# --out and --against are relative to the caller's directory; the script works from the root.
absolute_path() { case "$1" in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
if [ -n "$out" ]; then out="$(absolute_path "$out")"; fi
if [ "$against" != "paper/results" ]; then against="$(absolute_path "$against")"; fi
case "$jobs" in ''|*[!0-9]*|0) fail "--jobs: expected a positive integer, got '$jobs'" ;; esac
if [ "$quick" = 1 ] && [ "$commit_results" = 1 ]; then
  fail "--quick --commit-results: a quick study is never committed"
fi
cd "$root"

report_args=(--bench experiments/bench/README.md --setup paper/setup.md --descriptors experiments)

# The committed report alone, from the committed results (what tests/analysis regenerates).
commit_report() {
  local replication=()
  if [ -f paper/replication.md ]; then replication=(--replication paper/replication.md); fi
  # The paired effect of two trials at once against one (analysis/concurrency.py).
  if [ -f paper/concurrency.md ]; then replication+=(--concurrency paper/concurrency.md); fi
  "$py" analysis/report.py paper/results -o paper/README.md --figures paper/figures \
    --theorem1 paper/results/theorem1.json "${report_args[@]}" "${replication[@]}"
}
if [ "$commit_results" = 1 ] && [ "$report_only" = 1 ] && [ -z "$out" ]; then
  echo "== report -> paper/README.md (from the committed results)"
  commit_report
  exit 0
fi

describe="$(git -C "$root" describe --always --dirty --tags 2>/dev/null || echo unknown)"
if [ -z "$out" ]; then
  out="results/reproduce/$describe"
  if [ "$quick" = 1 ]; then out="$out-quick"; fi
fi
mkdir -p "$(dirname "$out")"
absolute="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
case "$absolute/" in
  "$root/paper/"*) fail "--out $out: a new study never goes into paper/ (see --commit-results)" ;;
esac
if git -C "$root" ls-files --error-unmatch -- "$absolute" >/dev/null 2>&1; then
  fail "--out $out: tracked by git; a new study goes into a fresh directory"
fi
if [ "$report_only" = 0 ] && [ -d "$out" ] && [ -n "$(ls -A "$out")" ] && [ "$resume" = 0 ]; then
  fail "$out is not empty (an earlier study?): --resume continues it, --out names another"
fi
if [ "$report_only" = 1 ] && [ ! -d "$out" ]; then
  fail "--report-only: $out holds no study"
fi
mkdir -p "$out"

# The binary is this tree's: built (incrementally) unless BTIT_BUILD_DIR names another build.
if [ -z "${BTIT_BUILD_DIR:-}" ] && [ "$report_only" = 0 ]; then
  "$root/scripts/build.sh"
fi
btit="${BTIT_BUILD_DIR:-$root/build}/bin"

# study.json: how the study was run (analysis/study_record.py: the phases start and finish of
# a run, adopt and refresh for trials run some other way).
study_json() {
  local quick_flag=()
  if [ "$quick" = 1 ]; then quick_flag=(--quick); fi
  "$py" analysis/study_record.py "$out" --phase "$1" --command "$command_line" --jobs "$jobs" \
    "${quick_flag[@]}"
}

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
  study_json start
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
  study_json finish
else
  # Trials run some other way (shards on a cluster): study.json says what the results hold now
  # (a study of its own runs, or an assembled one, is left as it is).
  study_json refresh
fi

# Which experiments are what their descriptors describe, and which are stale against the
# study's build (none, for a study run by one build; study.json has no single commit otherwise).
echo "== conformance and provenance of $out"
"$py" analysis/conformance.py "$out" --btit "$btit/btit" >/dev/null
provenance=1
"$py" analysis/provenance.py "$out" >/dev/null || provenance=0
if [ "$provenance" = 0 ]; then
  rm -f "$out/provenance.json"
  echo "   (no provenance marks: the trials of $out come from several builds; study.json lists them)"
fi
replication=()
if [ -d "$against" ] && [ "$(cd "$against" && pwd)" != "$(cd "$out" && pwd)" ]; then
  echo "== replication of $against -> $out/REPLICATION.md"
  exploratory=()
  if [ "$quick" = 1 ]; then exploratory=(--exploratory); fi
  "$py" analysis/replicate.py "$out" --against "$against" -o "$out/REPLICATION.md" "${exploratory[@]}" >/dev/null
  replication=(--replication "$out/REPLICATION.md")
fi
theorem1=()
if [ -f "$out/theorem1.json" ]; then theorem1=(--theorem1 "$out/theorem1.json"); fi
echo "== report -> $out/README.md"
"$py" analysis/report.py "$out" -o "$out/README.md" --figures "$out/figures" "${theorem1[@]}" \
  "${report_args[@]}" "${replication[@]}"

if [ "$commit_results" = 1 ]; then
  echo "== committing $out into paper/results"
  previous="$(mktemp -d)"
  trap 'rm -rf "$previous"' EXIT
  cp -a paper/results "$previous/committed"
  # The experiments, theorem1.json and study.json (an assembled one when paper/results keeps
  # experiments the study does not hold), paths relative to the data directory they were read
  # from.
  "$py" analysis/commit_study.py "$out" --into paper/results
  "$py" analysis/conformance.py paper/results --btit "$btit/btit" >/dev/null
  if ! "$py" analysis/provenance.py paper/results >/dev/null; then
    fail "paper/results/study.json names no single build and no reference: provenance.py needs --against REV"
  fi
  # Named, not by path: a committed file cites no path outside the repository.
  "$py" analysis/replicate.py "$out" --against "$previous/committed" \
    --name "the new study ($(basename "$out"))" \
    --against-name "paper/results at $(git -C "$root" rev-parse --short HEAD)" \
    -o paper/replication.md >/dev/null
  commit_report
  echo "   paper/results, paper/replication.md, paper/README.md: review and commit them"
fi
