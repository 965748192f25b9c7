#!/usr/bin/env bash
# Submits a sharded database build and its merge to Slurm.
#   scripts/cluster/submit.sh GRID.yaml N OUTDIR DB.h5
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
grid=${1:?usage: submit.sh GRID.yaml N OUTDIR DB.h5}
n=${2:?usage: submit.sh GRID.yaml N OUTDIR DB.h5}
outdir=${3:?usage: submit.sh GRID.yaml N OUTDIR DB.h5}
out=${4:?usage: submit.sh GRID.yaml N OUTDIR DB.h5}
array=$(sbatch --parsable --array=0-$((n - 1)) "$here/build_shard.sbatch" "$grid" "$outdir")
merge=$(sbatch --parsable --dependency=afterok:"$array" "$here/merge.sbatch" "$outdir" "$out")
echo "submitted shards as job $array and the merge as job $merge"
