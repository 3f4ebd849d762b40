#!/usr/bin/env bash
# Submit a map job as an N-task Slurm array plus a merge job that runs when all tasks succeed.
# Usage: jobs/slurm/submit.sh CANYON JOB STORE N
# Prints the array and merge job ids. The store must be on a filesystem every node sees.
set -euo pipefail
canyon="$(realpath "$1")"
job="$(realpath "$2")"
store="$(realpath -m "$3")"
n="$4"
here="$(cd "$(dirname "$0")" && pwd)"
array=$(sbatch --parsable --array="0-$((n - 1))" "$here/map_array.sbatch" "$canyon" "$job" "$store")
merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" "$here/merge.sbatch" "$canyon" "$store")
echo "array ${array%%;*} merge ${merge%%;*}"
