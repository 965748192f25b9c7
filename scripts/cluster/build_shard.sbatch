#!/usr/bin/env bash
# One shard of a database build, as a Slurm job-array task.
#   sbatch --array=0-$((N-1)) build_shard.sbatch GRID.yaml OUTDIR
# Task i of N builds entries [i*T/N, (i+1)*T/N) of the grid's T poses into
# OUTDIR/shard-i-of-N.h5. A task that is preempted or requeued resumes from its
# journal (OUTDIR/shard-i-of-N.h5.journal). merge.sbatch joins the shards.
#SBATCH --job-name=handdb-shard
#SBATCH --cpus-per-task=8
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=handdb-shard-%A_%a.log
set -euo pipefail
grid=${1:?usage: build_shard.sbatch GRID.yaml OUTDIR}
outdir=${2:?usage: build_shard.sbatch GRID.yaml OUTDIR}
handdb=${HANDDB:-handdb}
i=${SLURM_ARRAY_TASK_ID:?run as a job array}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
mkdir -p "$outdir"
# Each task renders with its own OSMesa contexts, one per CPU it was given.
exec "$handdb" build --grid "$grid" --out "$outdir/shard-$i-of-$n.h5" --shard "$i/$n" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --resume
