#!/usr/bin/env bash
# Example: a big sweep as a Slurm array job, one shard per array task, then a
# dependent merge + fit job.
#
#   sbatch --array=0-15 tools/slurm_sweep.sh configs/mit.yaml      # 16 shards
#   sbatch --dependency=afterok:<array job id> \
#          --wrap "build/bin/pullbounds-merge configs/mit.yaml sweeps/mit.shard*.h5 -o sweeps/mit.sweep.h5 && \
#                  build/bin/pullbounds-fit configs/mit.yaml sweeps/mit.sweep.h5 -o tables/mit.h5"
#
# Shards are bit-identical to the matching part of one unsharded run, and the
# merge writes exactly the file a single run writes.
#SBATCH --job-name=pullbounds-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=sweeps/%x-%A_%a.log
set -euo pipefail
config=${1:?usage: sbatch --array=0-(N-1) tools/slurm_sweep.sh CONFIG.yaml}
name=$(basename "$config" .yaml)
n=${SLURM_ARRAY_TASK_COUNT:?run as an array job}
k=${SLURM_ARRAY_TASK_ID:?run as an array job}
mkdir -p sweeps
build/bin/pullbounds-sweep "$config" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  -o "sweeps/$name.shard$(printf %04d "$k").h5"
