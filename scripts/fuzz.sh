#!/usr/bin/env bash
# Builds btit's libFuzzer targets (tests/fuzz/, clang++-14, CMake option BTIT_FUZZ, into
# build-fuzz/) and runs each, one after the other, on its committed corpus
# (tests/fuzz/corpus/TARGET/) and regressions (tests/fuzz/regressions/TARGET/).
#
#   scripts/fuzz.sh [--time S] [--merge] [TARGET...]
#
# --time S   seconds per target (default 600); TARGETs default to all of them:
#            steering world problem descriptor cli records merge.
# --merge    afterwards minimise the committed corpus with what the run found (-merge=1, by
#            coverage edges).
#
# New inputs go to build-fuzz/corpus/TARGET/, findings (crash-*, timeout-*, oom-*, leak-*)
# to build-fuzz/findings/TARGET/, libFuzzer's log to build-fuzz/logs/TARGET.log. The script
# exits 1 when any target had a finding; a finding becomes a regression as tests/fuzz/README.md
# says. It installs what it needs first (scripts/install-deps.sh). BTIT_FUZZ_BUILD_DIR
# overrides build-fuzz/, BTIT_JOBS the build's parallelism.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all_targets=(steering world problem descriptor cli records merge)
seconds=600
merge=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time)
      seconds="${2:?--time needs a number of seconds}"
      [[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: error: --time expects whole seconds > 0, got '$seconds'" >&2; exit 2; }
      shift 2 ;;
    --merge) merge=1; shift ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: error: unknown option '$1'" >&2; exit 2 ;;
    *)
      if [[ " ${all_targets[*]} " != *" $1 "* ]]; then
        echo "fuzz.sh: error: unknown target '$1' (one of: ${all_targets[*]})" >&2; exit 2
      fi
      targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

build="${BTIT_FUZZ_BUILD_DIR:-$root/build-fuzz}"
"$root/scripts/install-deps.sh"
command -v clang++-14 >/dev/null || { echo "fuzz.sh: error: clang++-14 not found (scripts/install-deps.sh installs it)" >&2; exit 2; }
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build/CMakeCache.txt" ]; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 -DBTIT_FUZZ=ON >/dev/null
cmake --build "$build" -j "${BTIT_JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}"

# Every sanitizer report is fatal; leaks are findings too.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:print_summary=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
printf '%-11s %8s %11s %8s %8s %s\n' target seconds executions cov ft findings > "$build/fuzz-summary.txt"
for target in "${targets[@]}"; do
  corpus="$root/tests/fuzz/corpus/$target"
  regressions="$root/tests/fuzz/regressions/$target"
  work="$build/corpus/$target"
  findings="$build/findings/$target"
  log="$build/logs/$target.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  inputs=("$work" "$corpus")
  [ -d "$regressions" ] && inputs+=("$regressions")
  dict=()
  case "$target" in
    world|problem) dict=(-dict="$root/tests/fuzz/world.dict") ;;
    descriptor) dict=(-dict="$root/tests/fuzz/descriptor.dict") ;;
    cli) dict=(-dict="$root/tests/fuzz/cli.dict") ;;
    records|merge) dict=(-dict="$root/tests/fuzz/records.dict") ;;
  esac
  echo "fuzz.sh: $target for $seconds s (log: $log)"
  start=$(date +%s)
  status=0
  # One process, one job: the machines are small. -timeout: an input taking 10 s is a hang;
  # -rss_limit_mb: 2 GB is absurd memory for any input; -close_fd_mask=1 drops stdout (OMPL's
  # messages), sanitizer reports go to stderr.
  "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -close_fd_mask=1 -print_final_stats=1 -artifact_prefix="$findings/" "${dict[@]}" \
    "${inputs[@]}" >"$log" 2>&1 || status=$?
  elapsed=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  found=$(find "$findings" -type f | wc -l)
  printf '%-11s %8s %11s %8s %8s %s\n' "$target" "$elapsed" "${execs:-?}" "${cov:-?}" "${ft:-?}" \
    "$found" | tee -a "$build/fuzz-summary.txt"
  if [ "$status" -ne 0 ] || [ "$found" -ne 0 ]; then
    echo "fuzz.sh: $target: FINDING (exit $status), see $log and $findings/" >&2
    tail -40 "$log" >&2
    failed+=("$target")
    continue
  fi
  if [ "$merge" -eq 1 ]; then
    merged="$build/merged/$target"
    rm -rf "$merged" && mkdir -p "$merged"
    # -use_counters=0: keep the inputs that add coverage edges (not hit-count buckets), which
    # keeps every edge with a third of the files.
    "$build/fuzz/fuzz_$target" -merge=1 -use_counters=0 -close_fd_mask=1 "$merged" "$corpus" "$work" \
      >"$build/logs/$target.merge.log" 2>&1
    rm -rf "$corpus" && cp -r "$merged" "$corpus"
    echo "fuzz.sh: $target: corpus minimised to $(ls "$corpus" | wc -l) files, $(cat "$corpus"/* | wc -c) bytes"
  fi
done
cat "$build/fuzz-summary.txt"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in: ${failed[*]}" >&2
  exit 1
fi
