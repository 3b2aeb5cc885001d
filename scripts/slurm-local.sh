#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for running studies through scripts/slurm.sh
# without a site cluster and for the Slurm test (tests/slurm/). Debian 12's slurm-wlm and munge
# (scripts/install-deps.sh); as root, without systemd: everything (munge key and socket, Slurm's
# configuration, state, spool, logs, PID files) lives in one directory, on its own TCP ports, so
# two clusters (two test runs) on one machine do not meet. docs/SLURM.md has the facts.
#
#   scripts/slurm-local.sh start  [--dir DIR] [--ports P] [--owner PID]
#   scripts/slurm-local.sh stop   [--dir DIR]
#   scripts/slurm-local.sh status [--dir DIR]
#   scripts/slurm-local.sh env    [--dir DIR]     # prints: export SLURM_CONF=DIR/slurm.conf
#
# start: munged (as user munge, on DIR's key and socket), slurmctld, slurmd, then waits until
# the node is up (at most 30 s: idle, or already running jobs of a queue found in DIR's state)
# and prints the line to eval (`eval "$(... env)"`). --ports P: slurmctld on P, slurmd on P + 1
# (default: DIR's earlier ports when both are free, else two free ports). --owner PID: a
# watchdog stops the cluster as soon as process PID is gone (a test killed by a timeout leaves
# no daemons). start never cancels a job: after a machine stop (daemons gone without `stop`) it
# resumes the queue saved in DIR, and when the cluster does not come up it stops only the
# daemons it started, so the queue is there for the next start. Exit 1, with the reason and
# the daemons' log tails, when the cluster does not come up.
# stop: cancels every job, waits for their processes, then SIGTERM to slurmd, slurmctld and
# munged by their recorded PIDs (SIGKILL after 10 s), and the watchdog. DIR is kept; remove it
# yourself. status: the daemons' PIDs, sinfo and squeue.
# DIR defaults to $BTIT_SLURM_DIR or /tmp/btit-slurm.
set -euo pipefail

command="${1:-}"
[ $# -gt 0 ] && shift
dir="${BTIT_SLURM_DIR:-/tmp/btit-slurm}"
ports=""
owner=""
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir="${2:?--dir needs a directory}"; shift ;;
    --ports) ports="${2:?--ports needs a port number}"; shift ;;
    --owner) owner="${2:?--owner needs a PID}"; shift ;;
    -h|--help) sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "slurm-local.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$command" in
  start|stop|status|env) ;;
  -h|--help) sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  *) echo "slurm-local.sh: error: expected start, stop, status or env, got '$command' (see --help)" >&2
     exit 2 ;;
esac
case "$ports" in ''|[1-9]*) ;; *) echo "slurm-local.sh: error: --ports: expected a port number, got '$ports'" >&2; exit 2 ;; esac
case "$owner" in ''|[1-9]*) ;; *) echo "slurm-local.sh: error: --owner: expected a PID, got '$owner'" >&2; exit 2 ;; esac
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
conf="$dir/slurm.conf"
self="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
pids="$dir/pids"          # "NAME PID" per daemon started here (and the watchdog)
export SLURM_CONF="$conf"

starting=0
fail() {
  echo "slurm-local.sh: error: $*" >&2
  for log in "$dir/log/munged.log" "$dir/log/slurmctld.log" "$dir/log/slurmd.log"; do
    if [ -s "$log" ]; then echo "--- last lines of $log" >&2; tail -n 8 "$log" >&2; fi
  done
  # A cluster that did not come up is not left half running; its queue is kept (no scancel).
  if [ "$starting" = 1 ]; then stop_daemons; fi
  exit 1
}

# A recorded daemon's PID when that process still runs that program (not a zombie, not a reused
# PID), else nothing.
live_pid() {
  local name="$1" pid
  pid="$(awk -v n="$name" '$1 == n {print $2}' "$pids" 2>/dev/null | tail -n 1)"
  [ -n "$pid" ] || return 0
  [ -r "/proc/$pid/stat" ] || return 0
  local state comm
  state="$(sed 's/.*) //' "/proc/$pid/stat" | cut -d' ' -f1)"
  comm="$(cat "/proc/$pid/comm" 2>/dev/null || true)"
  [ "$state" != Z ] || return 0
  case "$name" in
    watchdog) [ "$comm" = bash ] || [ "$comm" = slurm-local.sh ] || return 0 ;;
    *) [ "$comm" = "$name" ] || return 0 ;;
  esac
  echo "$pid"
}

# Waits up to $2 tenths of a second for process $1 to end (a zombie has ended).
wait_gone() {
  local pid="$1" tenths="$2" state
  while [ "$tenths" -gt 0 ]; do
    [ -r "/proc/$pid/stat" ] || return 0
    state="$(sed 's/.*) //' "/proc/$pid/stat" 2>/dev/null | cut -d' ' -f1)"
    [ -n "$state" ] && [ "$state" != Z ] || return 0
    sleep 0.1
    tenths=$((tenths - 1))
  done
  return 1
}

stop_daemon() {
  local name="$1" pid
  pid="$(live_pid "$name")"
  [ -n "$pid" ] || return 0
  kill -TERM "$pid" 2>/dev/null || true
  if ! wait_gone "$pid" 100; then
    echo "slurm-local.sh: $name ($pid) ignored SIGTERM for 10 s: SIGKILL" >&2
    kill -KILL "$pid" 2>/dev/null || true
    wait_gone "$pid" 50 || true
  fi
}

# The processes of this cluster's jobs: their environment names this cluster's configuration
# and a job; with them, the slurmstepd above each (its environment is empty).
job_processes() {
  local pid parent
  for pid in $(grep -lzxF "SLURM_CONF=$conf" /proc/[0-9]*/environ 2>/dev/null \
                 | xargs -r grep -lz '^SLURM_JOB_ID=' 2>/dev/null | cut -d/ -f3); do
    [ "$pid" != $$ ] || continue
    echo "$pid"
    parent="$pid"
    while parent="$(awk '{print $4}' "/proc/$parent/stat" 2>/dev/null)" && [ "${parent:-1}" -gt 1 ]; do
      if [ "$(cat "/proc/$parent/comm" 2>/dev/null)" = slurmstepd ]; then echo "$parent"; break; fi
    done
  done | sort -u
}

# The watchdog and the daemons, by their recorded PIDs; jobs and their processes are left alone
# (slurmctld saves the queue in DIR/state; a later start resumes it).
stop_daemons() {
  local watchdog
  watchdog="$(live_pid watchdog)"
  if [ -n "$watchdog" ] && [ "$watchdog" != "${BTIT_SLURM_WATCHDOG:-}" ]; then
    kill -TERM "$watchdog" 2>/dev/null || true
  fi
  stop_daemon slurmd
  stop_daemon slurmctld
  stop_daemon munged
}

do_stop() {
  if [ -n "$(live_pid slurmctld)" ]; then
    # Jobs first: their processes outlive scancel by a few seconds under proctrack/linuxproc.
    local jobs
    jobs="$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')"
    if [ -n "${jobs// /}" ]; then
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null || true
      local tenths=300
      while [ "$tenths" -gt 0 ] && [ -n "$(squeue -h -o %A 2>/dev/null)" ]; do
        sleep 0.1; tenths=$((tenths - 1))
      done
    fi
  fi
  local tenths=150 pid
  while [ "$tenths" -gt 0 ] && [ -n "$(job_processes)" ]; do
    sleep 0.1; tenths=$((tenths - 1))
  done
  # What is left of a job after 15 s (its slurmstepd included) is killed.
  for pid in $(job_processes); do
    kill -KILL "$pid" 2>/dev/null || true
  done
  stop_daemons
}

# A daemon's PID from the file it writes once it has forked (at most 10 s later).
record_pid() {
  local name="$1" file="$2" tenths=100 pid=""
  while [ "$tenths" -gt 0 ]; do
    pid="$(cat "$file" 2>/dev/null || true)"
    [ -n "$pid" ] && break
    sleep 0.1; tenths=$((tenths - 1))
  done
  [ -n "$pid" ] || fail "$name wrote no PID file ($file)"
  echo "$name $pid" >> "$pids"
}

# Two consecutive free ports, slurmctld's and slurmd's: $1 and $1 + 1 when both are free (the
# ports of DIR's earlier cluster, so the jobs it left running still reach it), else any two.
free_ports() {
  /usr/bin/python3 - "${1:-}" <<'EOF'
import socket, sys
sockets = []
def free(port):
    s = socket.socket()
    # As the daemons bind: a port whose last connections linger in TIME_WAIT is free.
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        s.bind(("127.0.0.1", port))
    except OSError:
        return False
    finally:
        s.close()
    return True
if sys.argv[1] and 1024 <= int(sys.argv[1]) < 65535 and all(free(int(sys.argv[1]) + i) for i in (0, 1)):
    print(sys.argv[1])
    sys.exit(0)
for _ in range(200):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    t = socket.socket()
    try:
        t.bind(("127.0.0.1", port + 1))
    except OSError:
        sockets.append(s)
        continue
    print(port)
    break
EOF
}

do_start() {
  [ "$(id -u)" = 0 ] || fail "must run as root (slurmd starts jobs as their users; munged runs as user munge)"
  local program
  for program in munged mungekey munge unmunge slurmctld slurmd sinfo sbatch squeue scancel scontrol; do
    command -v "$program" > /dev/null || fail "$program not found: install slurm-wlm and munge (scripts/install-deps.sh)"
  done
  id munge > /dev/null 2>&1 || fail "no user munge: install munge (scripts/install-deps.sh)"
  if [ -n "$(live_pid slurmctld)" ] && [ -n "$(live_pid slurmd)" ] && [ -n "$(live_pid munged)" ]; then
    echo "slurm-local.sh: already running in $dir" >&2
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  # Whatever daemons of an earlier cluster in DIR are left; not its jobs (a partial cluster's
  # queue, and the processes of jobs still running under a slurmstepd, are what start resumes).
  stop_daemons
  : > "$pids"
  rm -f "$dir/run/munged.pid" "$dir/run/slurmctld.pid" "$dir/run/slurmd.pid"
  starting=1
  # munged checks its directories: the key's readable by munge only, the socket's reachable by all.
  chmod 755 "$dir"
  runuser -u munge -- test -x "$dir" \
    || fail "user munge cannot reach $dir: every directory above it must be searchable by others (chmod o+x)"
  install -d -o munge -g munge -m 700 "$dir/munge"
  install -d -o munge -g munge -m 755 "$dir/run"
  install -d -m 755 "$dir/log" "$dir/state" "$dir/spool"
  chown munge:munge "$dir/log"
  if [ ! -s "$dir/munge/munge.key" ]; then
    runuser -u munge -- mungekey --create --keyfile="$dir/munge/munge.key" \
      || fail "mungekey could not create $dir/munge/munge.key"
  fi
  runuser -u munge -- munged --socket="$dir/run/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" || fail "munged did not start"
  record_pid munged "$dir/run/munged.pid"
  munge -S "$dir/run/munge.socket" -n | unmunge -S "$dir/run/munge.socket" > /dev/null \
    || fail "munge credentials do not round-trip through $dir/run/munge.socket"

  if [ -z "$ports" ]; then
    ports="$(free_ports "$(sed -n 's/^SlurmctldPort=\([0-9][0-9]*\)$/\1/p' "$conf" 2>/dev/null | head -n 1)")"
    [ -n "$ports" ] || fail "no two consecutive free TCP ports found"
  fi
  local host node memory
  host="$(hostname -s)"
  # The node as slurmd sees it (CPUs, boards, sockets, cores, threads), memory a little below.
  node="$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]* //' -e 's/ RealMemory=[0-9]*//')"
  memory="$(slurmd -C | head -n 1 | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')"
  [ -n "$node" ] && [ -n "$memory" ] || fail "slurmd -C did not describe this node"
  cat > "$conf" <<EOF
# A single-node cluster written by scripts/slurm-local.sh (docs/SLURM.md).
ClusterName=btit
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/run/munge.socket
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
MailProg=/bin/true
MinJobAge=600
KillWait=5
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 $node RealMemory=$((memory * 95 / 100))
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld || fail "slurmctld did not start"
  record_pid slurmctld "$dir/run/slurmctld.pid"
  slurmd || fail "slurmd did not start"
  record_pid slurmd "$dir/run/slurmd.pid"
  # Up: idle, or (a queue recovered from DIR/state starts at once) running jobs. A trailing
  # '*' (not responding), down, drained or unknown is not up.
  local tenths=300 state="" up=0
  while [ "$tenths" -gt 0 ]; do
    state="$(sinfo -h -o %T 2>/dev/null || true)"
    case "$state" in idle|mixed|allocated|completing) up=1; break ;; esac
    sleep 0.1; tenths=$((tenths - 1))
  done
  [ "$up" = 1 ] || fail "the node did not come up in 30 s (sinfo: '${state:-no answer}')"
  if [ -n "$owner" ]; then
    # The watchdog: stops the cluster once the owner is gone; ends when slurmctld has ended.
    setsid bash -c '
      while kill -0 "$1" 2>/dev/null; do
        kill -0 "$4" 2>/dev/null || exit 0
        sleep 1
      done
      BTIT_SLURM_WATCHDOG=$$ "$2" stop --dir "$3"' watchdog "$owner" "$self" "$dir" \
      "$(live_pid slurmctld)" < /dev/null > "$dir/log/watchdog.log" 2>&1 &
    echo "watchdog $!" >> "$pids"
  fi
  starting=0
  echo "slurm-local.sh: cluster up in $dir (slurmctld port $ports, slurmd $((ports + 1)))" >&2
  echo "export SLURM_CONF=$conf"
}

case "$command" in
  start) do_start ;;
  stop) do_stop ;;
  env) echo "export SLURM_CONF=$conf" ;;
  status)
    for name in munged slurmctld slurmd watchdog; do
      pid="$(live_pid "$name")"
      echo "$name: ${pid:-not running}"
    done
    if [ -n "$(live_pid slurmctld)" ]; then
      sinfo
      squeue
    fi ;;
esac
