#!/usr/bin/env bash
# Epochs-per-slot benchmark (Issue 23): jobs/demo.toml at 1 m (10 heights, one 1-h slot) with
# 4, 15, 60 and 120 epochs per slot, each from an empty store, in one run of this script (so the
# 4-epoch run is the baseline of the same build and machine state). Prints wall, CPU and peak RSS
# per run and the ratio of its CPU seconds (user + sys) to the 4-epoch run's, and the map's split
# of its time (ray tracing, per-cell prediction and fix, the rest). PROFILE=<name> maps with that
# receiver profile instead of the demo's receiver (e.g. PROFILE=smartphone-l1l5); EPOCHS="4 60"
# picks the runs; RES=2 maps at 2 m instead of 1 m (Issue 41's targets are on the 2 m demo).
# Usage: bench/epochs_bench.sh [build/release/canyon]   (from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
epochs="${EPOCHS:-4 15 60 120}"
res="${RES:-1}"
tmp=$(mktemp -d)
jobs_tmp=()
trap 'rm -rf "$tmp" "${jobs_tmp[@]}"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
base=""
for n in $epochs; do
  job="jobs/.bench-epochs-$n.toml" # beside demo.toml: its relative paths stay valid
  jobs_tmp+=("$job")
  sed -e "s/^resolution_m = .*/resolution_m = $res/" -e "s/^epochs_per_slot = .*/epochs_per_slot = $n/" \
    jobs/demo.toml >"$job"
  if [[ -n "${PROFILE:-}" ]]; then
    # The profile alone: drop the demo's receiver keys (they would override it).
    awk -v p="$PROFILE" '/^\[receiver\]/{print; print "profile = \"" p "\""; skip=1; next}
      /^\[/{skip=0} !skip' "$job" >"$job.tmp" && mv "$job.tmp" "$job"
  fi
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$canyon" map "$job" --store "$tmp/s$n" \
    --no-progress >"$tmp/out" 2>"$tmp/err"
  read -r wall user sys rss <"$tmp/time"
  # CPU seconds (user + sys, every thread) are what runs on a shared machine are compared by.
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')
  [[ -z "$base" ]] && base=$cpu
  printf '%4d epochs  wall %7.1f s  cpu %7.1f s  peak RSS %4d MB  CPU ratio to the first %5.2f\n' \
    "$n" "$wall" "$cpu" $((rss / 1024)) "$(awk -v a="$cpu" -v b="$base" 'BEGIN { print a / b }')"
  # canyon map's own split of its computing time (tracing, per-cell prediction and fix, rest).
  sed -n 's/^time  */            /p' "$tmp/out"
  rm -rf "$tmp/s$n"
done
