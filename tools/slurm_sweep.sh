#!/usr/bin/env bash
# One shard of a big sweep as a Slurm array task (docs/cluster.md). From the repository root, after `make build`, on a file system
# the compute nodes share:
#
#   jid=$(sbatch --parsable --array=0-15 tools/slurm_sweep.sh configs/mit.yaml 16)
#   sbatch --dependency=afterok:$jid tools/slurm_merge.sh configs/mit.yaml 16 tables/mit.h5
#
# Array task k writes $PULLBOUNDS_SWEEP_DIR/NAME.shard-KKKKK-of-NNNNN.h5
# (default sweeps/; written to a temporary and renamed, so a killed task
# leaves no partial shard). The shard count N is an argument, not the array
# size, so that one failed shard can be rerun alone:
#
#   sbatch --array=3 tools/slurm_sweep.sh configs/mit.yaml 16
#
# Shards are bit-identical to the matching part of one unsharded run and the
# merge writes exactly the file a single run writes. The log goes to the
# submission directory (Slurm opens it before this script runs, so it must
# not name a folder that may not exist yet).
#SBATCH --job-name=pullbounds-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%x-%A_%a.log
set -euo pipefail
usage="usage: sbatch --array=0-(N-1) tools/slurm_sweep.sh CONFIG.yaml N"
config=${1:?$usage}
k=${SLURM_ARRAY_TASK_ID:?run as an array job: $usage}
if [[ $# -ge 2 ]]; then
  n=$2
else
  # Without N the array must be exactly 0..COUNT-1.
  n=${SLURM_ARRAY_TASK_COUNT:?run as an array job: $usage}
  if [[ ${SLURM_ARRAY_TASK_MIN:-0} != 0 || ${SLURM_ARRAY_TASK_MAX:-} != $((n - 1)) ]]; then
    echo "slurm_sweep: the array is ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}: give N (the shard count) as the second argument" >&2
    exit 2
  fi
fi
if ! [[ $n =~ ^[1-9][0-9]{0,4}$ && $k =~ ^[0-9]+$ ]] || (( k >= n )); then
  echo "slurm_sweep: array task $k of N = $n: need 0 <= k < N <= 99999" >&2
  exit 2
fi
cd "${SLURM_SUBMIT_DIR:-.}"
bin=${PULLBOUNDS_BIN:-build/bin}
dir=${PULLBOUNDS_SWEEP_DIR:-sweeps}
name=$(basename "$config" .yaml)
mkdir -p "$dir"
out=$(printf '%s/%s.shard-%05d-of-%05d.h5' "$dir" "$name" "$k" "$n")
echo "slurm_sweep: $config shard $k/$n on $(hostname) with ${SLURM_CPUS_PER_TASK:-1} threads -> $out"
"$bin/pullbounds-sweep" "$config" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" -o "$out"
