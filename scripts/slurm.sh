#!/usr/bin/env bash
# btit studies on a Slurm cluster: one job array per experiment (one task per shard, one CPU per
# task, `btit run --jobs 1 --shard I/N` inside), a dependent job per experiment that merges its
# shards, and a dependent job that writes the report. experiments/README.md, "On a cluster".
#
#   scripts/slurm.sh submit DESCRIPTOR.json... --out ROOT [options]   these experiments
#   scripts/slurm.sh study --out ROOT [options]     every descriptor scripts/reproduce.sh runs,
#                                                   btit_theorem1, and the study's report
#   scripts/slurm.sh status --out ROOT [--work DIR] each experiment: shards done, queued jobs,
#                                                   failed tasks with their logs; the trials,
#                                                   core-hours and wall time so far
#   scripts/slurm.sh cancel --out ROOT [--work DIR] scancel every job submitted for ROOT
#   scripts/slurm.sh hold --out ROOT [--work DIR]   hold every pending job submitted for ROOT
#                                                   (running tasks finish: the machine is freed
#                                                   for other work without losing a trial)
#   scripts/slurm.sh release --out ROOT [--work DIR] release them again, one by one in the order
#                                                   they were submitted (a released job gets the
#                                                   next priority, so the study's order is kept)
#
# ROOT/NAME/ receives each experiment's merged results (descriptor.json, trials.jsonl,
# version.json, machine.json naming the machines), ROOT/README.md and ROOT/figures/ the report.
# The shards, job scripts and logs go to the work directory (--work, default ROOT.slurm/):
# WORK/NAME/shard-I/, WORK/NAME/logs/. Both must be on a file system the nodes share.
#
# Submitting again resumes: only the shards that are not complete (`btit status`) and not
# queued are submitted again, and a task runs only its shard's missing trials, so a failed or
# pre-empted task costs only its own trials. The merge job runs after the array whatever its
# outcome, merges what there is, lists the incomplete shards with their logs, and fails if any;
# the report waits for every merge to succeed.
#
# Options:
#   --partition P, --account A, --qos Q   passed to sbatch
#   --mem MIB            memory per task (default: analysis/sizing.py's, from measured peaks)
#   --time-limit MIN     minutes per task (default: the task's trials x (budget + overhead),
#                        with margin)
#   --shards N           tasks per experiment (default: tasks of about --task-minutes, 30)
#   --trials K, --time S override the descriptors (a different experiment: use another ROOT)
#   --quick              as reproduce.sh --quick: 2 trials, 0.5 s (2 s where the budget is 10 s)
#   --btit PATH          the btit to run (default: bin/btit beside an installed share/btit, else
#                        build/bin/btit of this checkout, else btit on PATH)
#   --python PATH        Python with numpy, scipy, matplotlib for the report (/usr/bin/python3)
#   --setup LINE         a shell line every job runs first (e.g. "module load gcc")
#   --sbatch ARG         one more sbatch argument for every job (repeatable), e.g.
#                        --sbatch=--constraint=skylake, --sbatch=--exclusive
#   --allow-mixed        merge shards that ran on different CPU models
#   --no-report          merge only
#   --wait               wait for every job, print the status, exit 0 only when complete
#   --dry-run            print the sbatch commands, submit nothing
# Exit status: 0 submitted (with --wait: complete), 1 incomplete or a job failed, 2 bad input.
set -euo pipefail

self="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
# Where the descriptors, worlds and analysis scripts are: the checkout, or PREFIX/share/btit.
data="$(cd "$(dirname "$self")/.." && pwd)"
prog="slurm.sh"

die() { echo "$prog: error: $*" >&2; exit 2; }
usage() { awk 'NR > 1 && !/^#/ {exit} NR > 1 {sub(/^# ?/, ""); print}' "$self"; }
q() { printf '%q' "$1"; }

default_program() {
  local name="$1"
  if [ "$(basename "$data")" = btit ] && [ "$(basename "$(dirname "$data")")" = share ] \
     && [ -x "$data/../../bin/$name" ]; then
    (cd "$data/../../bin" && echo "$(pwd)/$name")
  elif [ -x "${BTIT_BUILD_DIR:-$data/build}/bin/$name" ]; then
    echo "${BTIT_BUILD_DIR:-$data/build}/bin/$name"
  elif command -v "$name" > /dev/null; then
    command -v "$name"
  fi
}

json_python() {
  if [ -x /usr/bin/python3 ]; then echo /usr/bin/python3; else command -v python3 || true; fi
}

# --- arguments --------------------------------------------------------------------------------
command="${1:-}"
[ $# -gt 0 ] && shift
case "$command" in
  submit|study|status|cancel|hold|release|collect|report) ;;
  -h|--help|help) usage; exit 0 ;;
  *) die "expected submit, study, status, cancel, hold or release, got '$command' (see --help)" ;;
esac
descriptors=()
out="" work="" partition="" account="" qos="" mem="" time_limit="" shards="" trials="" budget=""
quick=0 btit="" python="" setup="" allow_mixed=0 report=1 wait=0 dry_run=0 task_minutes=30
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a directory}"; shift ;;
    --work) work="${2:?--work needs a directory}"; shift ;;
    --partition) partition="${2:?--partition needs a name}"; shift ;;
    --account) account="${2:?--account needs a name}"; shift ;;
    --qos) qos="${2:?--qos needs a name}"; shift ;;
    --mem) mem="${2:?--mem needs MiB}"; shift ;;
    --time-limit) time_limit="${2:?--time-limit needs minutes}"; shift ;;
    --shards) shards="${2:?--shards needs a number}"; shift ;;
    --task-minutes) task_minutes="${2:?--task-minutes needs minutes}"; shift ;;
    --trials) trials="${2:?--trials needs a number}"; shift ;;
    --time) budget="${2:?--time needs seconds}"; shift ;;
    --quick) quick=1 ;;
    --btit) btit="${2:?--btit needs a path}"; shift ;;
    --python) python="${2:?--python needs a path}"; shift ;;
    --setup) setup="${2:?--setup needs a shell line}"; shift ;;
    --sbatch) extra+=("${2:?--sbatch needs an argument}"); shift ;;
    --sbatch=*) extra+=("${1#--sbatch=}") ;;
    --allow-mixed) allow_mixed=1 ;;
    --no-report) report=0 ;;
    --wait) wait=1 ;;
    --dry-run) dry_run=1 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) descriptors+=("$1") ;;
  esac
  shift
done
positive() { case "$2" in ''|*[!0-9]*|0) die "$1: expected a positive integer, got '$2'" ;; esac; }
[ -z "$mem" ] || positive --mem "$mem"
[ -z "$time_limit" ] || positive --time-limit "$time_limit"
[ -z "$shards" ] || positive --shards "$shards"
[ -z "$trials" ] || positive --trials "$trials"
case "$task_minutes" in ''|*[!0-9.]*) die "--task-minutes: expected minutes, got '$task_minutes'" ;; esac
case "$budget" in ''|[0-9]*) ;; *) die "--time: expected seconds, got '$budget'" ;; esac
[ "$quick" = 0 ] || [ -z "$trials$budget" ] || die "--quick sets --trials and --time itself"

# --- the jobs' side: collect (merge one experiment) and report --------------------------------
if [ "$command" = collect ]; then
  wdir="${descriptors[0]:?collect needs an experiment work directory}"
  # shellcheck disable=SC1091
  . "$wdir/experiment.env"
  incomplete=() dirs=()
  for ((i = 1; i <= shards; i++)); do
    shard="$wdir/shard-$i"
    if [ -f "$shard/descriptor.json" ]; then dirs+=("$shard"); fi
    if [ -f "$shard/descriptor.json" ] && "$btit" status "$shard" --shard "$i/$shards" > /dev/null; then
      continue
    fi
    incomplete+=("$i")
  done
  {
    echo "$name: $((shards - ${#incomplete[@]}))/$shards shards complete"
    for i in "${incomplete[@]}"; do
      recorded="no results"
      if [ -f "$wdir/shard-$i/descriptor.json" ]; then
        recorded="$("$btit" status "$wdir/shard-$i" --shard "$i/$shards" | tail -n 1 || true)"
      fi
      log="$(ls -t "$wdir"/logs/*_"$i".out 2> /dev/null | head -n 1 || true)"
      echo "  failed task: shard $i/$shards: $recorded; log ${log:-none}"
    done
  } > "$wdir/collect.status.tmp"
  if [ "${#dirs[@]}" -gt 0 ]; then
    parent="$(dirname "$results")"
    mkdir -p "$parent"
    merging="$parent/.$(basename "$results").merging"
    rm -rf "$merging"
    mixed=()
    [ "$allow_mixed" = 0 ] || mixed=(--allow-mixed)
    if ! "$btit" merge "${dirs[@]}" --out "$merging" "${mixed[@]}"; then
      echo "  merge failed (see above)" >> "$wdir/collect.status.tmp"
      incomplete+=(merge)
    else
      rm -rf "$results.old"
      if [ -e "$results" ]; then mv "$results" "$results.old"; fi
      mv "$merging" "$results"
      rm -rf "$results.old"
    fi
  fi
  if [ "${#incomplete[@]}" = 0 ]; then echo "complete" >> "$wdir/collect.status.tmp"; fi
  mv "$wdir/collect.status.tmp" "$wdir/collect.status"
  cat "$wdir/collect.status"
  [ "${#incomplete[@]}" = 0 ]
  exit
fi
if [ "$command" = report ]; then
  # shellcheck disable=SC1091
  . "${descriptors[0]:?report needs the work directory}/report.env"
  args=("$results" -o "$results/README.md" --figures "$results/figures")
  [ ! -f "$results/theorem1.json" ] || args+=(--theorem1 "$results/theorem1.json")
  if [ "$study" = 1 ]; then
    args+=(--descriptors "$data/experiments")
    [ ! -f "$data/paper/setup.md" ] || args+=(--setup "$data/paper/setup.md")
    [ ! -f "$data/experiments/bench/README.md" ] || args+=(--bench "$data/experiments/bench/README.md")
  fi
  "$python" "$data/analysis/report.py" "${args[@]}"
  echo "wrote $results/README.md"
  exit
fi

# --- the submitting side ----------------------------------------------------------------------
pyj="$(json_python)"
[ -n "$pyj" ] || die "no python3 found (the script reads JSON with it)"
[ -n "$out" ] || die "--out: required (the results root: one directory per experiment)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
work="${work:-$out.slurm}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
case "$work/" in "$out/"*) die "--work must not lie inside --out (the report reads every directory of $out)" ;; esac

# Recorded array and merge jobs of an experiment that are still pending or running.
active_jobs() {
  local ids
  # Only Slurm's numeric ids: one unknown id makes squeue answer nothing for all of them.
  ids="$( [ ! -f "$1/jobs" ] || grep -E '^[0-9]+$' "$1/jobs" | tr "\n" , | sed "s/,\$//")"
  [ -n "$ids" ] || return 0
  squeue -h -r -j "$ids" -o '%i %T' 2> /dev/null || true
}

if [ "$command" = hold ] || [ "$command" = release ]; then
  # The recorded jobs (every experiment's arrays and merges, theorem1's) that are pending, and
  # for release only those held; in submission order (Slurm's ids grow with it).
  ls "$work"/*/experiment.env > /dev/null 2>&1 || die "$work: no experiments submitted from here"
  pending=()
  for jobs in "$work/jobs" "$work/.report/jobs" "$work"/*/jobs; do
    [ -f "$jobs" ] || continue
    list="$(grep -E '^[0-9]+$' "$jobs" | tr "\n" , | sed "s/,\$//")"
    [ -n "$list" ] || continue
    while read -r id state reason; do
      [ "$state" = PENDING ] || continue
      case "$reason" in JobHeld*) held=1 ;; *) held=0 ;; esac
      if { [ "$command" = hold ] && [ "$held" = 0 ]; } \
         || { [ "$command" = release ] && [ "$held" = 1 ]; }; then
        pending+=("$id")
      fi
    done < <(squeue -h -r -j "$list" -o '%i %T %r' 2> /dev/null || true)
  done
  if [ "${#pending[@]}" = 0 ]; then
    echo "$command: no job to $command"
    exit 0
  fi
  # Array tasks one by one (ID_TASK): the array's id alone also names its finished tasks,
  # which scontrol refuses to release.
  mapfile -t pending < <(printf '%s\n' "${pending[@]}" | sort -t_ -k1,1n -k2,2n -u)
  if [ "$command" = hold ]; then
    scontrol hold "$(IFS=,; echo "${pending[*]}")"
  else
    for id in "${pending[@]}"; do scontrol release "$id"; done
  fi
  echo "$command: ${#pending[@]} jobs and array tasks (${pending[*]})"
  exit
fi

if [ "$command" = status ] || [ "$command" = cancel ]; then
  found=0 complete=1
  for wdir in "$work"/*/; do
    wdir="${wdir%/}"
    [ -f "$wdir/experiment.env" ] || continue
    found=1
    if [ "$command" = cancel ]; then
      ids="$(active_jobs "$wdir" | awk '{sub(/_.*/, "", $1); print $1}' | sort -u | tr '\n' ' ')"
      # shellcheck disable=SC2086
      if [ -n "${ids// /}" ]; then scancel $ids; echo "cancelled $(basename "$wdir"): $ids"; fi
      continue
    fi
    (
      # shellcheck disable=SC1091
      . "$wdir/experiment.env"
      done_shards=0 lines=()
      for ((i = 1; i <= shards; i++)); do
        if [ -f "$wdir/shard-$i/descriptor.json" ] \
           && "$btit" status "$wdir/shard-$i" --shard "$i/$shards" > /dev/null; then
          done_shards=$((done_shards + 1))
        else
          log="$(ls -t "$wdir"/logs/*_"$i".out 2> /dev/null | head -n 1 || true)"
          lines+=("  shard $i/$shards incomplete; log ${log:-none}")
        fi
      done
      echo "$name: $done_shards/$shards shards complete"
      for line in "${lines[@]}"; do echo "$line"; done
      active_jobs "$wdir" | sed 's/^/  queued: /'
      [ "$done_shards" = "$shards" ]
    ) || complete=0
  done
  [ "$found" = 1 ] || die "$work: no experiments submitted from here"
  if [ "$command" = cancel ]; then
    # theorem1's job ($work/jobs) and the report's ($work/.report/jobs).
    for wdir in "$work" "$work/.report"; do
      ids="$(active_jobs "$wdir" | awk '{print $1}' | sort -u | tr '\n' ' ')"
      # shellcheck disable=SC2086
      if [ -n "${ids// /}" ]; then scancel $ids; echo "cancelled $(basename "$wdir"): $ids"; fi
    done
  fi
  if [ "$command" = status ]; then
    "$pyj" "$data/analysis/sizing.py" --spent "$out" 2> /dev/null || true
  fi
  if [ "$command" = status ] && [ -f "$work/report.env" ]; then
    if [ -f "$work/report.done" ]; then echo "report: $out/README.md"
    else echo "report: not written yet (logs: $work/report-*.out)"; complete=0; fi
  fi
  [ "$command" = cancel ] || [ "$complete" = 1 ]
  exit
fi

if [ "$command" = study ]; then
  [ "${#descriptors[@]}" = 0 ] || die "study takes no descriptors (submit does)"
  # The study's folders, as analysis/report.py lists them (read, not imported: no numpy needed).
  groups="$("$pyj" -c '
import ast, sys
tree = ast.parse(open(sys.argv[1]).read())
for node in tree.body:
    if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "STUDY" for t in node.targets):
        print(" ".join(ast.literal_eval(node.value)))' "$data/analysis/report.py")"
  [ -n "$groups" ] || die "$data/analysis/report.py: no STUDY"
  for group in $groups; do
    for file in "$data/experiments/$group"/*.json; do descriptors+=("$file"); done
  done
fi
[ "${#descriptors[@]}" -gt 0 ] || die "no descriptors (submit DESCRIPTOR.json... --out ROOT)"
btit="${btit:-$(default_program btit)}"
[ -n "$btit" ] && [ -x "$btit" ] || die "no btit found: build it, install it, or pass --btit PATH"
btit="$(cd "$(dirname "$btit")" && pwd)/$(basename "$btit")"
python="${python:-${BTIT_PYTHON:-/usr/bin/python3}}"
if [ "$dry_run" = 0 ]; then
  command -v sbatch > /dev/null || die "sbatch not found: no Slurm client here"
  squeue -h -o %i > /dev/null 2>&1 || die "squeue cannot reach a Slurm controller (SLURM_CONF=${SLURM_CONF:-unset})"
fi

sbatch_common=()
[ -z "$partition" ] || sbatch_common+=(--partition "$partition")
[ -z "$account" ] || sbatch_common+=(--account "$account")
[ -z "$qos" ] || sbatch_common+=(--qos "$qos")
sbatch_common+=("${extra[@]}")

dry_id=0
job_id=""
submit_job() {  # sbatch ARGS... SCRIPT; sets job_id
  if [ "$dry_run" = 1 ]; then
    dry_id=$((dry_id + 1))
    job_id="dry$dry_id"
    printf 'sbatch' >&2; printf ' %q' "$@" >&2; echo "   # job $job_id" >&2
    return 0
  fi
  job_id="$(sbatch --parsable "$@")" || die "sbatch refused: sbatch $*"
  job_id="${job_id%%;*}"
}

record_job() {  # ID: the line a jobs file keeps for it (none for a dry run's made-up ids)
  [ "$dry_run" = 1 ] || echo "$1"
}

job_script() {  # PATH BODY: a job script that runs the setup line first
  { echo "#!/usr/bin/env bash"; echo "# Written by scripts/slurm.sh; submitted as a Slurm batch job."
    echo "set -e"; [ -z "$setup" ] || echo "$setup"; echo "$2"; } > "$1.tmp"
  chmod +x "$1.tmp"
  mv "$1.tmp" "$1"
}

# The experiment's last merge job found every shard complete, its results are there, and no
# shard's file is newer than that merge's status (the directory lock aside, which readers take).
merged_current() {  # WDIR RESULTS
  [ -f "$1/collect.status" ] && [ "$(tail -n 1 "$1/collect.status")" = complete ] && [ -d "$2" ] \
    && [ -z "$(find "$1" -path "$1/shard-*" -type f ! -name .btit-lock -newer "$1/collect.status" -print -quit)" ]
}

merges=()
all_jobs=()
for descriptor in "${descriptors[@]}"; do
  [ -f "$descriptor" ] || die "$descriptor: no such descriptor"
  descriptor="$(cd "$(dirname "$descriptor")" && pwd)/$(basename "$descriptor")"
  overrides=()
  if [ "$quick" = 1 ]; then
    short="$("$pyj" -c 'import json,sys; print(2 if float(json.load(open(sys.argv[1])).get("time", 2.0)) >= 10 else 0.5)' "$descriptor")"
    overrides=(--trials 2 --time "$short")
  fi
  [ -z "$trials" ] || overrides+=(--trials "$trials")
  [ -z "$budget" ] || overrides+=(--time "$budget")
  resolved="$("$btit" validate "$descriptor" "${overrides[@]}" 2> "$work/.validate.err")" \
    || { cat "$work/.validate.err" >&2; die "$descriptor: refused by btit validate"; }
  read -r name system exp_time total < <("$pyj" -c '
import json, sys
d = json.load(sys.stdin)
system = d["problem"].get("system", "?") if isinstance(d["problem"], dict) else "?"
# A world-family sweep runs its trials on each of its worlds (experiments/README.md).
worlds = len(d["problem"].get("generated", [])) if isinstance(d["problem"], dict) else 0
print(d["name"], system if isinstance(system, str) and " " not in system else "?", d["time"],
      d["trials"] * len(d["planners"]) * max(1, worlds))' <<< "$resolved")
  case "$name" in ''|.*|*[!A-Za-z0-9._+-]*) die "$descriptor: the experiment name '$name' is not a plain directory name" ;; esac
  wdir="$work/$name"
  results="$out/$name"
  mkdir -p "$wdir/logs"
  if [ -f "$wdir/experiment.env" ]; then
    # A resubmission: the same experiment, split the same way.
    recorded_descriptor="$( . "$wdir/experiment.env"; echo "$descriptor")"
    # experiment.env holds the overrides as one string; unset first, so a file without them
    # reads as none rather than as the first of this submission's.
    # shellcheck disable=SC2128
    recorded_overrides="$( unset overrides; . "$wdir/experiment.env"; echo "${overrides-}")"
    recorded_shards="$( . "$wdir/experiment.env"; echo "$shards")"
    [ "$recorded_descriptor" = "$descriptor" ] \
      || die "$wdir holds $recorded_descriptor, not $descriptor: use another --work"
    [ "$recorded_overrides" = "${overrides[*]}" ] \
      || die "$wdir was submitted with overrides '$recorded_overrides', now '${overrides[*]}': use another --out"
    [ -z "$shards" ] || [ "$shards" = "$recorded_shards" ] \
      || die "$wdir is split into $recorded_shards shards, not $shards (shards would overlap)"
    n="$recorded_shards"
  else
    # Results there that are not this script's merge would be replaced: refused.
    if [ -e "$results" ]; then
      die "$results exists and was not merged from $wdir: move it away or choose another --out"
    fi
    n="$shards"
  fi
  plan=(--task-minutes "$task_minutes")
  [ -z "$n" ] || plan+=(--shards "$n")
  # "shards=N mem=MIB minutes=M": the given or recorded count (capped at the trials), or one
  # giving tasks of about --task-minutes; memory and time limit per task.
  read -r n plan_mem plan_minutes < <("$pyj" "$data/analysis/sizing.py" --plan "$system" \
    "$exp_time" "$total" "${plan[@]}" | sed 's/[a-z_]*=//g')
  [ -n "$plan_minutes" ] || die "analysis/sizing.py --plan failed for $name"
  task_mem="${mem:-$plan_mem}"
  task_minutes_limit="${time_limit:-$plan_minutes}"
  {
    echo "name=$(q "$name")"; echo "descriptor=$(q "$descriptor")"; echo "overrides=$(q "${overrides[*]}")"
    echo "shards=$n"; echo "btit=$(q "$btit")"; echo "results=$(q "$results")"
    echo "allow_mixed=$allow_mixed"
  } > "$wdir/experiment.env"

  # Shards to run: not complete and not queued. (squeue -r lists an array's tasks as ID_TASK;
  # an id without a task is a merge job.)
  active="$(active_jobs "$wdir")"
  queued="$(awk '$1 ~ /_/ {sub(/.*_/, "", $1); print $1}' <<< "$active")"
  todo=()
  for ((i = 1; i <= n; i++)); do
    if [ -f "$wdir/shard-$i/descriptor.json" ] \
       && "$btit" status "$wdir/shard-$i" --shard "$i/$n" > /dev/null 2>&1; then
      continue
    fi
    grep -qx "$i" <<< "$queued" || todo+=("$i")
  done
  if [ "${#todo[@]}" -gt 0 ]; then
    # A merge job still pending from an earlier submission runs when its own array ends, before
    # the shards submitted now are done, and merges an incomplete set (or, held, never runs and
    # keeps the new merge waiting): it is cancelled, the new merge replaces it.
    superseded="$(awk '$1 !~ /_/ && $2 == "PENDING" {print $1}' <<< "$active" | tr '\n' ' ' | sed 's/ $//')"
    if [ -n "$superseded" ]; then
      if [ "$dry_run" = 0 ]; then
        # shellcheck disable=SC2086
        scancel $superseded || die "scancel $superseded failed"
      fi
      echo "$name: merge job $superseded of an earlier submission cancelled (superseded by the new merge)" >&2
      active="$(grep -vxE "($(tr ' ' '|' <<< "$superseded")) .*" <<< "$active" || true)"
    fi
  fi
  waiting_on="$(awk 'NF {sub(/_.*/, "", $1); print $1}' <<< "$active" | sort -u | tr '\n' ':' | sed 's/:$//')"
  job_script "$wdir/task.sh" "exec $(q "$btit") run $(q "$descriptor") --out $(q "$wdir")/shard-\"\$SLURM_ARRAY_TASK_ID\" --jobs 1 --shard \"\$SLURM_ARRAY_TASK_ID/$n\" --progress lines ${overrides[*]}"
  job_script "$wdir/merge.sh" "exec $(q "$self") collect $(q "$wdir")"
  after=()
  if [ "${#todo[@]}" -gt 0 ]; then
    list="$(IFS=,; echo "${todo[*]}")"
    submit_job --job-name "btit:$name" --array "$list" --ntasks 1 --cpus-per-task 1 \
      --mem "${task_mem}M" --time "$task_minutes_limit" --output "$wdir/logs/%A_%a.out" \
      "${sbatch_common[@]}" "$wdir/task.sh"
    array="$job_id"
    record_job "$array" >> "$wdir/jobs"
    all_jobs+=("$array")
    after+=("$array")
    echo "$name: shards ${list} of $n submitted as job $array (${task_mem} MiB, $task_minutes_limit min per task)" >&2
  else
    echo "$name: no shard to submit (${n} complete or queued)" >&2
    # Merged complete and no shard written since: merging again would only rewrite the results
    # (and, were it queued, start the moment a cancel frees a CPU), so no merge job.
    if [ -z "$waiting_on" ] && merged_current "$wdir" "$results"; then
      echo "$name: merged into $results; no shard changed since, not merged again" >&2
      continue
    fi
  fi
  [ -z "$waiting_on" ] || after+=("$waiting_on")
  dependency=()
  if [ "${#after[@]}" -gt 0 ]; then
    dependency=(--dependency "afterany:$(IFS=:; echo "${after[*]}")")
  fi
  submit_job --job-name "btit:$name:merge" "${dependency[@]}" --kill-on-invalid-dep yes \
    --ntasks 1 --cpus-per-task 1 --mem 1024M --time 30 --output "$wdir/logs/merge-%j.out" \
    "${sbatch_common[@]}" "$wdir/merge.sh"
  merge="$job_id"
  record_job "$merge" >> "$wdir/jobs"
  merges+=("$merge")
  all_jobs+=("$merge")
done

last=("${merges[@]}")
if [ "$command" = study ]; then
  theorem1="$(default_program btit_theorem1)"
  [ -n "$theorem1" ] || die "no btit_theorem1 found beside btit"
  instances=()
  [ "$quick" = 0 ] || instances=(--instances 100)
  job_script "$work/theorem1.sh" "$(q "$theorem1") --worlds $(q "$data/environments/worlds") ${instances[*]} --json $(q "$out/theorem1.json") > $(q "$out/theorem1.md")"
  queued_theorem="$(active_jobs "$work" | awk '{print $1}' | head -n 1)"
  if [ -f "$out/theorem1.json" ]; then
    echo "theorem1: $out/theorem1.json is there, not run again" >&2
  elif [ -n "$queued_theorem" ]; then
    echo "theorem1: job $queued_theorem still queued" >&2
    last+=("$queued_theorem")
  else
    submit_job --job-name btit:theorem1 --ntasks 1 --cpus-per-task 1 --mem 1024M --time 120 \
      --output "$work/theorem1-%j.out" "${sbatch_common[@]}" "$work/theorem1.sh"
    theorem="$job_id"
    record_job "$theorem" > "$work/jobs"
    echo "theorem1: job $theorem -> $out/theorem1.json" >&2
    last+=("$theorem")
    all_jobs+=("$theorem")
  fi
fi
if [ "$report" = 1 ]; then
  study=0
  [ "$command" != study ] || study=1
  { echo "results=$(q "$out")"; echo "python=$(q "$python")"; echo "study=$study"; } > "$work/report.env"
  rm -f "$work/report.done"
  job_script "$work/report.sh" "$(q "$self") report $(q "$work") && touch $(q "$work/report.done")"
  # After every merge and theorem1 job submitted now (none when all were merged already).
  dependency=()
  [ "${#last[@]}" = 0 ] || dependency=(--dependency "afterok:$(IFS=:; echo "${last[*]}")")
  submit_job --job-name btit:report "${dependency[@]}" \
    --kill-on-invalid-dep yes --ntasks 1 --cpus-per-task 1 --mem 2048M --time 60 \
    --output "$work/report-%j.out" "${sbatch_common[@]}" "$work/report.sh"
  reportjob="$job_id"
  mkdir -p "$work/.report"
  record_job "$reportjob" > "$work/.report/jobs"  # for hold, release and cancel
  all_jobs+=("$reportjob")
  echo "report: job $reportjob -> $out/README.md" >&2
fi
[ "$dry_run" = 0 ] || exit 0
if [ "$wait" = 1 ]; then
  ids="$(IFS=,; echo "${all_jobs[*]}")"
  while [ -n "$ids" ] && [ -n "$(squeue -h -j "$ids" -o %i 2> /dev/null)" ]; do sleep 1; done
  status=0
  "$self" status --out "$out" --work "$work" || status=1
  if [ "$report" = 1 ] && [ ! -f "$work/report.done" ]; then
    echo "report: not written (a merge failed, or see $work/report-*.out)" >&2
    status=1
  fi
  exit "$status"
fi
