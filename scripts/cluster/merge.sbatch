#!/usr/bin/env bash
# Joins the shards of build_shard.sbatch into one database.
#   sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch OUTDIR DB.h5
#SBATCH --job-name=handdb-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=handdb-merge-%j.log
set -euo pipefail
outdir=${1:?usage: merge.sbatch OUTDIR DB.h5}
out=${2:?usage: merge.sbatch OUTDIR DB.h5}
handdb=${HANDDB:-handdb}
"$handdb" merge --out "$out" "$outdir"/shard-*-of-*.h5
"$handdb" verify "$out" --sample 200
