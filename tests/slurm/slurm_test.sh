#!/usr/bin/env bash
# The cluster path against a real Slurm (CTest label `slurm`): installs btit into a scratch
# prefix, starts a single-node cluster there with the installed scripts/slurm-local.sh (own
# directory, own ports: two runs at once do not meet), and through the installed
# scripts/slurm.sh
#   1. submits tests/slurm/data/array.json as a 4-task array, waits, and checks that the merged
#      trial set equals a serial run's (labels, trials, seeds; the costs of the batch-limited
#      configurations), that each shard ran in its own Slurm task with the installed binary,
#      and that the dependent report job wrote the report;
#   2. submits it again into another root, cancels task 2 while its fourth trial runs (the
#      runner's fault hook holds that trial), checks that shard 2 is listed as failed and that
#      the cut-off trial was not recorded, resubmits, and checks that only shard 2 ran again and
#      the set is complete without duplicates; a further submission of the complete experiment
#      submits no job and leaves its results alone, and one after a shard changed merges again;
#   3. holds the pending jobs of a third submission, checks that none starts when the machine
#      goes idle, releases them and checks they keep their submission order and complete;
#   3b. holds a fourth submission, cancels its held task 4 (it leaves the queue) and submits
#      again: the held merge of the first submission is cancelled (it would merge without shard
#      4, or stay held and block the new merge), only shard 4 is submitted, and after the
#      release the set is complete;
#   4. a machine stop: kills every process of the cluster outright (its daemons and the two
#      running tasks, SIGKILL, as the end of a session does) and starts the cluster again on the
#      same directory: the start succeeds although the recovered node is busy, cancels nothing,
#      the tasks that were pending run, and a resubmission completes the trial set;
#   5. stops the daemons by their recorded PIDs and checks that they are gone.
# Fails, with the reason, when Slurm cannot start. An EXIT trap (and the cluster's watchdog, if
# this script is killed outright) stops the daemons.
#
#   tests/slurm/slurm_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir="$(cd "${1:?SOURCE_DIR}" && pwd)"
build_dir="$(cd "${2:?BUILD_DIR}" && pwd)"
py=/usr/bin/python3
scratch="$(mktemp -d /tmp/btit-slurm-test-XXXXXX)"
chmod 755 "$scratch"  # munged, running as user munge, reaches its socket and key below it
cluster="$scratch/cluster"
started="$(date +%s.%N)"
local_sh=""

fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "== $* ($(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s)"; }
cleanup() {
  local status=$?
  if [ -n "$local_sh" ]; then "$local_sh" stop --dir "$cluster" || true; fi
  if [ "$status" != 0 ]; then
    for log in "$cluster"/log/*.log; do
      [ -s "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done >&2 || true
  fi
  [ -n "${BTIT_KEEP_SCRATCH:-}" ] || rm -rf "$scratch"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Waits up to $1 seconds for the queue to empty; fails, naming what came before ($2), if not.
wait_queue_empty() {
  local i
  for ((i = 0; i < $1 * 10; i++)); do
    [ -z "$(squeue -h -o %i)" ] && return 0
    sleep 0.1
  done
  fail "jobs still queued $1 s after $2: $(squeue)"
}

# Waits up to 30 s for two tasks to run (tasks 1 and 2 of an array just submitted: the
# scheduler starts them within a second or so).
wait_two_running() {
  local i
  for ((i = 0; i < 300; i++)); do
    [ "$(squeue -h -t R -o %i | wc -l)" = 2 ] && return 0
    sleep 0.1
  done
  fail "tasks 1 and 2 did not start: $(squeue)"
}

step "install into $scratch/prefix"
cmake --install "$build_dir" --prefix "$scratch/prefix" > "$scratch/install.log" \
  || fail "cmake --install failed: $(tail -n 5 "$scratch/install.log")"
btit="$scratch/prefix/bin/btit"
share="$scratch/prefix/share/btit"
slurm="$share/scripts/slurm.sh"
local_sh="$share/scripts/slurm-local.sh"
for file in "$btit" "$slurm" "$local_sh"; do [ -x "$file" ] || fail "not installed: $file"; done
descriptor="$source_dir/tests/slurm/data/array.json"

step "start a single-node cluster"
environment="$("$local_sh" start --dir "$cluster" --owner $$)" \
  || fail "Slurm did not start on this machine (the reason is above); the Slurm test cannot pass without it"
eval "$environment"
[ "$(sinfo -h -o %T)" = idle ] || fail "the node is not idle: $(sinfo)"

step "serial run"
"$btit" run "$descriptor" --out "$scratch/serial" --jobs 2 --progress lines 2> "$scratch/serial.log" \
  || fail "the serial run failed: $(tail -n 5 "$scratch/serial.log")"

# Compares two results directories' trial sets: (label, trial, seed) of every trial, and the
# first and final costs of the batch-limited configurations (max_batches set), which stop
# after the same iterations whatever the process, shard and machine load. With a third
# argument `seeds`, the trial sets alone (a run whose faults hung some trials).
same_trials() {
  "$py" - "$1" "$2" "${3:-costs}" <<'EOF'
import json, sys
def read(directory):
    records = [json.loads(line) for line in open(directory + "/trials.jsonl")]
    keys = [(r["label"], r["trial"]) for r in records]
    if len(keys) != len(set(keys)):
        sys.exit(f"{directory}: trials recorded twice")
    return {(r["label"], r["trial"]): r for r in records}
a, b = read(sys.argv[1]), read(sys.argv[2])
if {k: r["seed"] for k, r in a.items()} != {k: r["seed"] for k, r in b.items()}:
    sys.exit(f"different trials or seeds: {sorted(set(a) ^ set(b))}")
if sys.argv[3] == "seeds":
    if len(a) != 24:
        sys.exit(f"{len(a)} trials, expected 24")
    print(f"{len(a)} trials, the same labels, trials and seeds")
    sys.exit(0)
limited = 0
for key, record in a.items():
    if int(record["parameters"].get("max_batches") or 0) == 0:
        continue
    limited += 1
    costs = [(r["first_solution"] or {}).get("cost") for r in (record, b[key])]
    finals = [r["final_cost"] for r in (record, b[key])]
    if costs[0] != costs[1] or finals[0] != finals[1] or finals[0] is None:
        sys.exit(f"{key}: first and final costs {costs[0]}, {finals[0]} here, "
                 f"{costs[1]}, {finals[1]} there")
bad = [k for k, r in a.items() if r["status"] in ("crashed", "overran")]
if limited < 16 or bad:
    sys.exit(f"{limited} batch-limited trials compared (expected 16), failed trials {bad}")
print(f"{len(a)} trials, the same; {limited} batch-limited costs equal")
EOF
}

step "1. a 4-task array through slurm.sh, the merge and the report"
"$slurm" submit "$descriptor" --out "$scratch/out" --shards 4 --wait > "$scratch/submit.log" 2>&1 \
  || fail "slurm.sh submit --wait failed: $(cat "$scratch/submit.log")"
merged="$scratch/out/slurm-array"
same_trials "$merged" "$scratch/serial" || fail "the merged trial set differs from the serial run's"
"$py" - "$merged/machine.json" "$btit" <<'EOF' || fail "machine.json does not record the 4 Slurm tasks"
import json, os, sys
machine = json.load(open(sys.argv[1]))
runs = machine["runs"]
tasks = sorted(int(r["slurm"]["array_task"]) for r in runs if r.get("slurm"))
assert tasks == [1, 2, 3, 4], tasks
assert {r["shard"] for r in runs} == {"1/4", "2/4", "3/4", "4/4"}, runs
assert all(r["binary"]["path"] == os.path.realpath(sys.argv[2]) for r in runs), runs
assert all(r["jobs"] == 1 and r["ran"] == 6 for r in runs), runs
assert machine["merged"] and sum(m["trials"] for m in machine["machines"]) == 24, machine
EOF
grep -q "slurm-array" "$scratch/out/README.md" && grep -q "Ran on" "$scratch/out/README.md" \
  || fail "the report job did not write $scratch/out/README.md naming the experiment and machine"
"$btit" status "$merged" > /dev/null || fail "btit status: the merged directory is incomplete"

step "2. cancel task 2 mid-run, resubmit"
# A dry run first: it prints what it would submit and records no job, so the real submission and
# its resubmission below see only Slurm's ids (a recorded made-up id once hid every queued job).
"$slurm" submit "$descriptor" --out "$scratch/out2" --shards 4 --no-report --dry-run \
  > "$scratch/dry.log" 2>&1 || fail "slurm.sh submit --dry-run failed: $(cat "$scratch/dry.log")"
# EIT* trial 4 (ordinal 13: shard 2's fourth trial) hangs until its deadline, 6 s after it starts.
BTIT_RUNNER_FAULT='hang:EIT*:4' "$slurm" submit "$descriptor" --out "$scratch/out2" --shards 4 \
  --no-report > "$scratch/submit2.log" 2>&1 || fail "slurm.sh submit failed: $(cat "$scratch/submit2.log")"
work="$scratch/out2.slurm/slurm-array"
array="$(head -n 1 "$work/jobs")"
[[ "$array" =~ ^[0-9]+$ ]] || fail "the jobs file's first line is not a Slurm job id: $(cat "$work/jobs")"
shard2="$work/shard-2/trials.jsonl"
for ((i = 0; i < 600; i++)); do
  [ "$(cat "$shard2" 2> /dev/null | wc -l)" -ge 3 ] && break
  sleep 0.1
done
[ "$(wc -l < "$shard2")" = 3 ] || fail "shard 2 did not reach its held trial in 60 s: $(cat "$shard2" 2>&1)"
scancel "${array}_2"
wait_queue_empty 60 "the cancel"
[ "$(wc -l < "$shard2")" = 3 ] || fail "the cancelled task recorded its cut-off trial: $(tail -n 1 "$shard2")"
grep -q "failed task: shard 2/4" "$work/collect.status" \
  || fail "the merge job does not list shard 2 as failed: $(cat "$work/collect.status")"
if "$slurm" status --out "$scratch/out2" > "$scratch/status.log" 2>&1; then
  fail "slurm.sh status calls the cancelled study complete: $(cat "$scratch/status.log")"
fi
grep -q "shard 2/4 incomplete" "$scratch/status.log" && grep -q "core-hours" "$scratch/status.log" \
  || fail "slurm.sh status: $(cat "$scratch/status.log")"
"$slurm" submit "$descriptor" --out "$scratch/out2" --no-report --wait > "$scratch/resubmit.log" 2>&1 \
  || fail "the resubmission failed: $(cat "$scratch/resubmit.log")"
grep -q "shards 2 of 4 submitted" "$scratch/resubmit.log" \
  || fail "the resubmission did not run shard 2 alone: $(cat "$scratch/resubmit.log")"
same_trials "$scratch/out2/slurm-array" "$scratch/serial" \
  || fail "after the resubmission the trial set differs from the serial run's"
grep -q "^complete" "$work/collect.status" || fail "collect.status: $(cat "$work/collect.status")"
# Submitting the complete, merged experiment again submits nothing and leaves its results alone
# (a merge job queued for it would rewrite them, and start the moment a cancel frees a CPU).
jobs_before="$(cat "$work/jobs")"
version_before="$(stat -c %Y.%i "$scratch/out2/slurm-array/version.json")"
"$slurm" submit "$descriptor" --out "$scratch/out2" --no-report --wait > "$scratch/again.log" 2>&1 \
  || fail "submitting the complete experiment again failed: $(cat "$scratch/again.log")"
grep -q "not merged again" "$scratch/again.log" && ! grep -q "submitted" "$scratch/again.log" \
  || fail "a complete, merged experiment was submitted again: $(cat "$scratch/again.log")"
[ "$(cat "$work/jobs")" = "$jobs_before" ] || fail "the jobs file grew: $(cat "$work/jobs")"
[ "$(stat -c %Y.%i "$scratch/out2/slurm-array/version.json")" = "$version_before" ] \
  || fail "the merged results were rewritten by a submission that had nothing to do"
# A shard written after the merge (here: touched) is merged again.
touch "$work/shard-1/trials.jsonl"
"$slurm" submit "$descriptor" --out "$scratch/out2" --no-report --wait > "$scratch/remerge.log" 2>&1 \
  || fail "the re-merge failed: $(cat "$scratch/remerge.log")"
[ "$(wc -l < "$work/jobs")" = "$(($(wc -l <<< "$jobs_before") + 1))" ] \
  || fail "a shard newer than the merge did not get a merge job: $(cat "$scratch/remerge.log")"
same_trials "$scratch/out2/slurm-array" "$scratch/serial" || fail "the re-merged trial set differs"

step "3. hold the pending jobs, let the machine go idle, release them in submission order"
# Shard 1's second and shard 2's first trial hang until their deadline (6 s), so tasks 3 and 4
# (and the merge, waiting on the array) are still pending when the hold comes.
BTIT_RUNNER_FAULT='hang:EIT*:0,hang:EIT*:1' "$slurm" submit "$descriptor" --out "$scratch/out3" \
  --shards 4 > "$scratch/submit3.log" 2>&1 || fail "slurm.sh submit failed: $(cat "$scratch/submit3.log")"
wait_two_running
"$slurm" hold --out "$scratch/out3" > "$scratch/hold.log" 2>&1 \
  || fail "slurm.sh hold failed: $(cat "$scratch/hold.log")"
work3="$scratch/out3.slurm/slurm-array"
array3="$(sed -n 1p "$work3/jobs")"
merge3="$(sed -n 2p "$work3/jobs")"
report3="$(cat "$scratch/out3.slurm/.report/jobs")"
grep -qx "hold: 4 jobs and array tasks (${array3}_3 ${array3}_4 $merge3 $report3)" "$scratch/hold.log" \
  || fail "hold did not take tasks 3, 4 of $array3, its merge $merge3 and the report $report3: $(cat "$scratch/hold.log")"
for ((i = 0; i < 300; i++)); do
  [ -z "$(squeue -h -t R -o %i)" ] && break
  sleep 0.1
done
[ -z "$(squeue -h -t R -o %i)" ] || fail "tasks 1 and 2 still run 30 s after the hold: $(squeue)"
sleep 2  # the CPUs are free: a job that was not held would start now
[ ! -e "$work3/shard-3" ] && [ ! -e "$work3/shard-4" ] || fail "a held task ran"
[ "$(squeue -h -r -o %r | grep -c '^JobHeld')" = 4 ] \
  || fail "tasks 3 and 4, the merge and the report are not all held: $(squeue -r -o '%i %T %r')"
"$slurm" release --out "$scratch/out3" > "$scratch/release.log" 2>&1 \
  || fail "slurm.sh release failed: $(cat "$scratch/release.log")"
grep -qx "release: 4 jobs and array tasks (${array3}_3 ${array3}_4 $merge3 $report3)" "$scratch/release.log" \
  || fail "release: $(cat "$scratch/release.log")"
# One by one in submission order: each released job gets the next (lower) priority, so the
# array's tasks keep a higher priority than the merge submitted after them.
priority() { scontrol -o show job "$1" | grep -o 'Priority=[0-9]*' | head -n 1 | cut -d= -f2; }
task_priority="$(priority "${array3}_3")"
merge_priority="$(priority "$merge3")"
[ -n "$task_priority" ] && [ -n "$merge_priority" ] && [ "$task_priority" -gt "$merge_priority" ] \
  || fail "after release task 3 has priority '$task_priority', its merge '$merge_priority'"
wait_queue_empty 60 "the release"
"$slurm" status --out "$scratch/out3" > "$scratch/status3.log" 2>&1 \
  || fail "the released study did not complete (report included): $(cat "$scratch/status3.log")"

step "3b. a held task cancelled, submitted again: the held merge is replaced"
BTIT_RUNNER_FAULT='hang:EIT*:0,hang:EIT*:1' "$slurm" submit "$descriptor" --out "$scratch/out5" \
  --shards 4 --no-report > "$scratch/submit5.log" 2>&1 || fail "slurm.sh submit failed: $(cat "$scratch/submit5.log")"
work5="$scratch/out5.slurm/slurm-array"
array5="$(sed -n 1p "$work5/jobs")"
merge5="$(sed -n 2p "$work5/jobs")"
wait_two_running
"$slurm" hold --out "$scratch/out5" > "$scratch/hold5.log" 2>&1 \
  || fail "slurm.sh hold failed: $(cat "$scratch/hold5.log")"
scancel "${array5}_4"
for ((i = 0; i < 100; i++)); do
  squeue -h -r -o %i | grep -qx "${array5}_4" || break
  sleep 0.1
done
! squeue -h -r -o %i | grep -qx "${array5}_4" || fail "task 4 is still queued after its scancel: $(squeue -r)"
"$slurm" submit "$descriptor" --out "$scratch/out5" --no-report > "$scratch/resubmit5.log" 2>&1 \
  || fail "the resubmission failed: $(cat "$scratch/resubmit5.log")"
grep -q "merge job $merge5 of an earlier submission cancelled" "$scratch/resubmit5.log" \
  && grep -q "shards 4 of 4 submitted" "$scratch/resubmit5.log" \
  || fail "the resubmission did not replace merge $merge5 and submit shard 4 alone: $(cat "$scratch/resubmit5.log")"
[ "$(squeue -h -t all -j "$merge5" -o %T)" = CANCELLED ] \
  || fail "the superseded merge $merge5 is '$(squeue -h -t all -j "$merge5" -o %T)', not cancelled"
"$slurm" release --out "$scratch/out5" > "$scratch/release5.log" 2>&1 \
  || fail "slurm.sh release failed: $(cat "$scratch/release5.log")"
wait_queue_empty 60 "the release"
grep -q "^complete" "$work5/collect.status" || fail "collect.status: $(cat "$work5/collect.status")"
# The faults hung two trials (they ran out their deadline unsolved): the trial set, not costs.
same_trials "$scratch/out5/slurm-array" "$scratch/serial" seeds \
  || fail "after the replaced merge the trial set differs from the serial run's"

step "4. a machine stop, then start again on the same directory"
# A 20 s budget (another experiment, hence another root): the hung trials hold tasks 1 and 2
# for 21 s, long enough for slurmctld to save its state with them running. One minute per
# task: a task killed with the machine stays "running" in the recovered queue until Slurm
# gives up on it, at the latest at its time limit.
BTIT_RUNNER_FAULT='hang:EIT*:0,hang:EIT*:1' "$slurm" submit "$descriptor" --out "$scratch/out4" \
  --shards 4 --time 20 --time-limit 1 --no-report > "$scratch/submit4.log" 2>&1 \
  || fail "slurm.sh submit failed: $(cat "$scratch/submit4.log")"
work4="$scratch/out4.slurm/slurm-array"
array4="$(sed -n 1p "$work4/jobs")"
merge4="$(sed -n 2p "$work4/jobs")"
wait_two_running
# slurmctld saves its state a few seconds after a change (a submission in the last seconds
# before a machine stop is lost, and submitting again puts it back): wait for a save made
# after both tasks were running.
running_since="$(date +%s.%N)"
for ((i = 0; i < 150; i++)); do
  "$py" -c 'import os, sys; sys.exit(os.stat(sys.argv[1]).st_mtime <= float(sys.argv[2]))' \
    "$cluster/state/job_state" "$running_since" 2> /dev/null && break
  sleep 0.1
done
[ "$(squeue -h -t R -o %i | wc -l)" = 2 ] || fail "tasks 1 and 2 ended before slurmctld saved its state: $(squeue)"
pending4="$(squeue -h -r -t PD -o %i | sort | tr '\n' ' ')"
[ "$pending4" = "$(printf '%s\n' "${array4}_3" "${array4}_4" "$merge4" | sort | tr '\n' ' ')" ] \
  || fail "expected tasks 3, 4 and the merge pending, got '$pending4'"
# Everything the cluster runs: the jobs' processes (their environment names this cluster), the
# slurmstepd above each, the daemons and the watchdog.
victims="$(awk '{print $2}' "$cluster/pids")"
for pid in $(grep -lzxF "SLURM_CONF=$SLURM_CONF" /proc/[0-9]*/environ 2> /dev/null | cut -d/ -f3); do
  [ "$pid" != $$ ] && [ "$pid" != "$BASHPID" ] || continue
  grep -qz '^SLURM_JOB_ID=' "/proc/$pid/environ" 2> /dev/null || continue
  victims+=" $pid $(awk '{print $4}' "/proc/$pid/stat" 2> /dev/null || true)"
done
for pid in $victims; do
  case "$(cat "/proc/$pid/comm" 2> /dev/null || true)" in
    munged|slurmctld|slurmd|slurmstepd|bash|btit|slurm-local.sh) kill -KILL "$pid" 2> /dev/null || true ;;
  esac
done
for ((i = 0; i < 100; i++)); do
  left=""
  for pid in $victims; do
    state="$(sed 's/.*) //' "/proc/$pid/stat" 2> /dev/null | cut -d' ' -f1 || true)"
    [ -z "$state" ] || [ "$state" = Z ] || left+=" $pid"
  done
  [ -z "$left" ] && break
  sleep 0.1
done
[ -z "$left" ] || fail "processes$left outlived SIGKILL"
environment="$("$local_sh" start --dir "$cluster" --owner $$ 2> "$scratch/restart.log")" \
  || fail "start after a machine stop failed: $(cat "$scratch/restart.log")"
eval "$environment"
# Nothing cancelled: the tasks that were pending are queued, running or done, not cancelled.
for id in ${array4}_3 ${array4}_4 $merge4; do
  state="$(squeue -h -t all -j "$id" -o %T 2> /dev/null | head -n 1 || true)"
  case "$state" in
    PENDING|RUNNING|COMPLETING|COMPLETED|FAILED) ;;  # FAILED: the merge of an incomplete array
    *) fail "job $id is '${state:-gone}' after the restart: $(cat "$scratch/restart.log")" ;;
  esac
done
wait_queue_empty 180 "the restart"
for i in 3 4; do
  "$btit" status "$work4/shard-$i" --shard "$i/4" > /dev/null 2>&1 \
    || fail "shard $i, pending at the machine stop, did not complete after the restart"
done
"$slurm" submit "$descriptor" --out "$scratch/out4" --time 20 --no-report --wait > "$scratch/resubmit4.log" 2>&1 \
  || fail "the resubmission after the restart failed: $(cat "$scratch/resubmit4.log")"
# Shards 3 and 4 are complete: only the killed ones may run again (Slurm may have requeued
# them itself after the restart, then none).
! grep -qE "shards [0-9,]*[34][0-9,]* of 4 submitted" "$scratch/resubmit4.log" \
  || fail "the resubmission ran a complete shard again: $(cat "$scratch/resubmit4.log")"
# A task Slurm requeued itself runs with its faults again: the trial set, not the costs.
same_trials "$scratch/out4/slurm-array" "$scratch/serial" seeds \
  || fail "after the machine stop and the resubmission the trial set differs from the serial run's"

step "5. stop the daemons by their PIDs"
pids="$(awk '{print $2}' "$cluster/pids")"
[ "$(echo "$pids" | wc -w)" = 4 ] || fail "expected munged, slurmctld, slurmd and the watchdog in $cluster/pids: $pids"
"$local_sh" stop --dir "$cluster"
for pid in $pids; do
  state="$(sed 's/.*) //' "/proc/$pid/stat" 2> /dev/null | cut -d' ' -f1 || true)"
  [ -z "$state" ] || [ "$state" = Z ] || fail "process $pid of the cluster still runs after stop"
done
local_sh=""
step "passed"
