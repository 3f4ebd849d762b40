#!/bin/bash
# Map a job as a Slurm job array: each array task computes one shard of the units and writes
# its own index fragment; the merge job (jobs/slurm/submit.sh) publishes the slots.
# canyon reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT itself.
#SBATCH --job-name=canyon-map
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=canyon-map-%A_%a.log
#SBATCH --signal=TERM@120
# Usage: sbatch --array=0-(N-1) jobs/slurm/map_array.sbatch CANYON JOB [STORE]
set -euo pipefail
canyon="$1"
job="$2"
store_args=()
[ $# -ge 3 ] && store_args=(--store "$3")
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-2}"
# SIGTERM (Slurm's time limit) stops after the current unit; a resubmitted task resumes.
exec "$canyon" map "$job" "${store_args[@]}" --no-progress
