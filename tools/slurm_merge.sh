#!/usr/bin/env bash
# The merge + fit job after tools/slurm_sweep.sh (docs/cluster.md):
#
#   sbatch --dependency=afterok:$jid tools/slurm_merge.sh CONFIG.yaml N TABLE.h5
#
# Takes exactly the N shard files NAME.shard-00000-of-N ... by name (never a
# glob, which would pick up shards of an earlier run with another N), says
# which are missing and how to rerun them, then merges (pullbounds-merge
# refuses a shard of another config, another shard count, or a duplicate) and
# fits. Writes $PULLBOUNDS_SWEEP_DIR/NAME.sweep.h5 and TABLE.h5.
#SBATCH --job-name=pullbounds-merge
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%x-%j.log
set -euo pipefail
usage="usage: sbatch --dependency=afterok:JOB tools/slurm_merge.sh CONFIG.yaml N TABLE.h5"
config=${1:?$usage}; n=${2:?$usage}; table=${3:?$usage}
if ! [[ $n =~ ^[1-9][0-9]{0,4}$ ]]; then echo "slurm_merge: N = '$n': need 1..99999" >&2; exit 2; fi
cd "${SLURM_SUBMIT_DIR:-.}"
bin=${PULLBOUNDS_BIN:-build/bin}
dir=${PULLBOUNDS_SWEEP_DIR:-sweeps}
name=$(basename "$config" .yaml)
shards=(); missing=()
for ((k = 0; k < n; ++k)); do
  f=$(printf '%s/%s.shard-%05d-of-%05d.h5' "$dir" "$name" "$k" "$n")
  [[ -f $f ]] && shards+=("$f") || missing+=("$k")
done
if (( ${#missing[@]} )); then
  list=$(IFS=,; echo "${missing[*]}")
  echo "slurm_merge: ${#missing[@]} of $n shards missing in $dir (tasks $list): rerun them with" \
       "sbatch --array=$list tools/slurm_sweep.sh $config $n" >&2
  exit 1
fi
"$bin/pullbounds-merge" "$config" "${shards[@]}" -o "$dir/$name.sweep.h5"
"$bin/pullbounds-fit" "$config" "$dir/$name.sweep.h5" -o "$table" --threads "${SLURM_CPUS_PER_TASK:-1}"
