#!/usr/bin/env bash
# Map-stage benchmark: jobs/demo.toml (~0.9 x 0.8 km of the Upper East Side, 10 heights, one 1-h
# slot of 4 epochs, every satellite of the multi-GNSS nav above 10 deg) at 2 m and at 1 m, from
# an empty store, then the no-op re-run of the 1 m store, all in one run of this script.
# Usage: bench/map_bench.sh [build/release/canyon]   (from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's/^resolution_m = .*/resolution_m = 1.0/' jobs/demo.toml >jobs/.bench-1m.toml
trap 'rm -rf "$tmp" jobs/.bench-1m.toml' EXIT
run() {  # run LABEL JOB STORE
  local t0 t1
  t0=$(date +%s.%N)
  "$canyon" map "$2" --store "$3" --no-progress >"$tmp/out" 2>"$tmp/err"
  t1=$(date +%s.%N)
  printf '%-22s wall %7.1f s  %s\n' "$1" "$(echo "$t1 - $t0" | bc)" \
    "$(grep -E '^(units|computed) ' "$tmp/out" | tr -s ' ' | paste -sd ';')"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
run "2 m, 10 heights" jobs/demo.toml "$tmp/s2"
run "1 m, 10 heights" jobs/.bench-1m.toml "$tmp/s1"
run "1 m re-run (no-op)" jobs/.bench-1m.toml "$tmp/s1"
