#!/usr/bin/env bash
# make cluster-test: tools/slurm_sweep.sh and tools/slurm_merge.sh under a
# real Slurm on this machine, then the result diffed against one process.
#
# Starts a private munged, slurmctld and slurmd (loopback only, free ports,
# its own config, state, sockets and pid files under WORK; nothing under
# /etc, /run or /var is read or written, so a Slurm already running here is
# not touched), submits the array jobs for configs/smoke.yaml (4 shards) and
# for the MIT config at a coarse grid (8 shards) with the dependent merge +
# fit jobs exactly as the scripts' headers document, waits (bounded), diffs
# each table against a single-process run with `pullbounds-diff --tol 0`,
# prints one summary line and stops every daemon it started, also on failure
# or interrupt.
#
# usage: tools/cluster_test.sh BUILD_DIR [TIMEOUT_SECONDS]   (from the repository root; root needed)
set -euo pipefail
build=$(cd "${1:?usage: cluster_test.sh BUILD_DIR [TIMEOUT]}" && pwd)
timeout=${2:-900}
root=$(pwd)
bin=$build/bin
work=$build/cluster-test
t_start=$(date +%s)
die() { echo "cluster-test: FAILED: $*" >&2; exit 1; }
[[ $(id -u) == 0 ]] || die "slurmd must run as root here (it starts jobs as the submitting user): run with sudo"
for p in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$p" > /dev/null || die "$p not found (make cluster-test installs slurm-wlm and munge)"
done
[[ -x $bin/pullbounds-sweep ]] || die "$bin/pullbounds-sweep missing: run make build"

pids=()      # daemons we started (each in its own session: a Ctrl-C, or timeout's signal
             # to the process group, reaches only this script, which then stops them in order)
child=""     # the long foreground step, run as "step LOG CMD..." so a signal is handled at once
# (stderr of CMD appended to LOG; the function's own stderr stays ours, for the traps).
step() {
  local log=$1
  shift
  "$@" 2>> "$log" &
  child=$!
  wait "$child"
  local rc=$?
  child=""
  return "$rc"
}
# Every process of our private cluster: the daemons, the job steps slurmd
# forked (slurmstepd daemonises and ignores SIGTERM without its slurmd) and
# the jobs' processes, found by the SLURM_CONF they inherited (ours, under
# $work) or by files they hold open there.
ours() {  # (called as $(ours): the unset stays in the subshell)
  unset SLURM_CONF
  local pid link
  for pid in /proc/[0-9]*; do
    pid=${pid#/proc/}
    [[ $pid == "$$" || $pid == "$BASHPID" ]] && continue
    if { tr '\0' '\n' < /proc/"$pid"/environ; } 2> /dev/null | grep -qxF "SLURM_CONF=$work/slurm.conf"; then
      echo "$pid"
      continue
    fi
    for link in /proc/"$pid"/fd/*; do
      [[ $(readlink "$link" 2> /dev/null) == "$work"/* ]] && { echo "$pid"; break; }
    done
  done
}
interrupted=0
stop_daemons() {
  local rc=$?
  set +e  # every step of the cleanup runs, whatever fails
  ((interrupted)) && rc=130
  trap - EXIT
  trap "" INT TERM  # a second signal (e.g. timeout signals the group too) must not cut the cleanup short
  [[ -n $child ]] && kill "$child" 2> /dev/null
  if [[ -n ${SLURM_CONF:-} && ${#pids[@]} -gt 1 ]]; then
    scancel --full --quiet --user=root 2> /dev/null || true
    for _ in $(seq 50); do [[ -z $(squeue -h 2> /dev/null) ]] && break; sleep 0.1; done
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  done
  local left round
  for round in 1 2 3 4 5; do
    left=$(ours)
    [[ -z $left ]] && break
    echo "cluster-test: stopping leftover processes" $left >&2
    kill -9 $left 2> /dev/null || true
    sleep 0.5
  done
  [[ -z $left ]] || echo "cluster-test: could not stop processes $left" >&2
  if ((rc != 0)); then
    for log in "$work"/slurmctld.log "$work"/slurmd.log; do
      [[ -f $log ]] && { echo "--- last lines of $log" >&2; tail -n 5 "$log" >&2; }
    done
  fi
  exit "$rc"
}
trap stop_daemons EXIT
trap 'interrupted=1; echo "cluster-test: interrupted" >&2; exit 130' INT TERM

rm -rf "$work"
mkdir -p "$work"/{munge,state,spool,sweeps}
chmod 700 "$work/munge"
# Free TCP ports on the loopback for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mungekey --create --keyfile="$work/munge/munge.key" --bits=1024 > /dev/null 2>&1 \
  || dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
setsid munged --foreground --force --socket="$socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" > /dev/null 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S $socket ]] && break; sleep 0.1; done
[[ -S $socket ]] || die "munged did not start (see $work/munge/munged.log)"

node=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" << EOF
# Written by tools/cluster_test.sh: a private single-node cluster on the loopback.
ClusterName=pullbounds-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=3600
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=pullbounds Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
setsid slurmctld -D -i -f "$SLURM_CONF" > "$work/slurmctld.out" 2>&1 &
pids+=($!)
setsid slurmd -D -N "$node" -f "$SLURM_CONF" > "$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  state=$(sinfo -h -n "$node" -o %T 2> /dev/null || true)
  [[ $state == idle ]] && break
  sleep 0.2
done
[[ $state == idle ]] || die "the node did not come up idle (state '${state:-none}')"

# The MIT config at a coarse grid: 12 mm support grid, 17 rho, 25 mm Peshkin grid.
sed -e 's/grid_spacing: 0.004/grid_spacing: 0.012/' -e 's/count: 201}/count: 17}/' \
    -e 's/grid_spacing: 0.005}/grid_spacing: 0.025}/' -e 's/^name: mit/name: mit_coarse/' \
    -e "s|file: data/|file: $root/configs/data/|" \
    configs/mit.yaml > "$work/mit_coarse.yaml"
grep -q 'count: 17}' "$work/mit_coarse.yaml" || die "could not coarsen configs/mit.yaml (its rho line changed?)"
cp configs/smoke.yaml "$work/smoke.yaml"

submit() {  # CONFIG N -> "array_job merge_job"
  local config=$1 n=$2 name array merge
  name=$(basename "$config" .yaml)
  array=$(PULLBOUNDS_BIN=$bin PULLBOUNDS_SWEEP_DIR=$work/sweeps sbatch --parsable --array=0-$((n - 1)) \
          --cpus-per-task=1 --output="$work/slurm-%x-%A_%a.log" tools/slurm_sweep.sh "$config" "$n")
  merge=$(PULLBOUNDS_BIN=$bin PULLBOUNDS_SWEEP_DIR=$work/sweeps sbatch --parsable --dependency=afterok:"$array" \
          --cpus-per-task=1 --output="$work/slurm-%x-%j.log" tools/slurm_merge.sh "$config" "$n" \
          "$work/$name.cluster.h5")
  echo "$array $merge"
}
read -r smoke_array smoke_merge < <(submit "$work/smoke.yaml" 4)
read -r mit_array mit_merge < <(submit "$work/mit_coarse.yaml" 8)

# Meanwhile, the single-process runs to compare with.
for name in smoke mit_coarse; do
  step "$work/$name.single.log" "$bin/pullbounds-sweep" "$work/$name.yaml" -o "$work/$name.single.sweep.h5" \
    || die "single-process sweep of $name: $(tail -n 1 "$work/$name.single.log")"
  step "$work/$name.single.log" "$bin/pullbounds-fit" "$work/$name.yaml" "$work/$name.single.sweep.h5" \
    -o "$work/$name.single.h5" || die "single-process fit of $name: $(tail -n 1 "$work/$name.single.log")"
done

job_state() { scontrol show job "$1" 2> /dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | cut -d= -f2 | paste -sd,; }
deadline=$(($(date +%s) + timeout))
for job in "$smoke_merge" "$mit_merge"; do
  while :; do
    state=$(job_state "$job")
    case $state in
      COMPLETED) break ;;
      PENDING | RUNNING | CONFIGURING | COMPLETING | "")
        if scontrol show job "$job" 2> /dev/null | grep -q 'Reason=DependencyNeverSatisfied'; then
          die "job $job can never start: a shard failed (logs: $work/slurm-*.log)"
        fi ;;
      *) die "job $job ended $state (logs: $work/slurm-*.log)" ;;
    esac
    (($(date +%s) < deadline)) || die "timeout after $timeout s waiting for job $job (state $state)"
    sleep 1
  done
done
for job in "$smoke_array" "$mit_array"; do
  [[ $(job_state "$job") == COMPLETED ]] || die "array job $job: $(job_state "$job")"
done
for name in smoke mit_coarse; do
  "$bin/pullbounds-diff" "$work/$name.cluster.h5" "$work/$name.single.h5" --tol 0 > "$work/$name.diff" \
    || die "$name: the Slurm table differs from the single-process run ($work/$name.diff)"
done
version=$(sinfo --version)
echo "cluster-test: OK: smoke (4 shards) and mit_coarse (8 shards) swept, merged and fitted under $version;" \
     "both tables bit-identical to single-process runs (pullbounds-diff --tol 0); $(($(date +%s) - t_start)) s"
