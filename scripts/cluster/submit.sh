#!/usr/bin/env bash
# Submits a sharded database build and its merge to Slurm.
#   scripts/cluster/submit.sh GRID.yaml N OUTDIR DB.h5 [SBATCH_OPTION...]
# Options after DB.h5 go to both sbatch calls and override the scripts' #SBATCH
# lines (a partition, an account, fewer CPUs: --partition=long --cpus-per-task=4).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: submit.sh GRID.yaml N OUTDIR DB.h5 [SBATCH_OPTION...]"
grid=${1:?$usage}
n=${2:?$usage}
outdir=${3:?$usage}
out=${4:?$usage}
shift 4
array=$(sbatch --parsable "$@" --array=0-$((n - 1)) "$here/build_shard.sbatch" "$grid" "$outdir")
array=${array%%;*}  # "ID;CLUSTER" on a federation
merge=$(sbatch --parsable "$@" --dependency=afterok:"$array" "$here/merge.sbatch" "$outdir" "$out")
echo "submitted shards as job $array and the merge as job ${merge%%;*}"
