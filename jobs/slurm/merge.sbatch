#!/bin/bash
# Merge the shard fragments of a store and publish its complete slots (after the array).
#SBATCH --job-name=canyon-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=canyon-merge-%j.log
# Usage: sbatch --dependency=afterok:ARRAY_JOB_ID jobs/slurm/merge.sbatch CANYON STORE
set -euo pipefail
exec "$1" store merge "$2"
