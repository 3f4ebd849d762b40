#!/usr/bin/env bash
# Map-stage benchmark: jobs/demo.toml (~0.9 x 0.8 km of the Upper East Side, 10 heights, one 1-h
# slot of 4 epochs, every satellite of the multi-GNSS nav above 10 deg) at 2 m and at 1 m, from
# an empty store, then the no-op re-run of the 1 m store, all in one run of this script. Each run
# prints its wall seconds and canyon's CPU seconds (user + sys, every thread: what to compare on
# a shared machine), and the ratio of its CPU to the first run's.
# With ERROR_MODEL=FILE.toml (canyon errormodel fit, docs/integrity.md) also the 2 m job with
# that model and an [integrity] table (alert_limit_m = 50): the integrity bands' cost.
# Usage: [ERROR_MODEL=FILE] bench/map_bench.sh [build/release/canyon]   (from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
tmp=$(mktemp -d)
sed 's/^resolution_m = .*/resolution_m = 1.0/' jobs/demo.toml >jobs/.bench-1m.toml
trap 'rm -rf "$tmp" jobs/.bench-1m.toml jobs/.bench-int.toml' EXIT
base=""
run() {  # run LABEL JOB STORE
  local t0 t1 cpu
  t0=$(date +%s.%N)
  "$canyon" map "$2" --store "$3" --no-progress >"$tmp/out" 2>"$tmp/err"
  t1=$(date +%s.%N)
  cpu=$(sed -n 's/^cpu  *\([0-9.]*\) s.*/\1/p' "$tmp/out")
  cpu=${cpu:-0}
  [[ -z "$base" ]] && base=$cpu
  printf '%-22s wall %7.1f s  cpu %7.1f s (x %5.2f)  %s\n' "$1" "$(echo "$t1 - $t0" | bc)" \
    "$cpu" "$(awk -v a="$cpu" -v b="$base" 'BEGIN { print (b > 0 ? a / b : 0) }')" \
    "$(grep -E '^(units|computed|integrity) ' "$tmp/out" | tr -s ' ' | paste -sd ';')"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
run "2 m, 10 heights" jobs/demo.toml "$tmp/s2"
if [[ -n "${ERROR_MODEL:-}" ]]; then
  model=$(realpath "$ERROR_MODEL")
  awk -v m="$model" '/^\[receiver\]/{print; print "error_model = \"" m "\""; next} {print}
    END {print "\n[integrity]\nalert_limit_m = 50"}' jobs/demo.toml >jobs/.bench-int.toml
  run "2 m + [integrity]" jobs/.bench-int.toml "$tmp/si"
fi
run "1 m, 10 heights" jobs/.bench-1m.toml "$tmp/s1"
run "1 m re-run (no-op)" jobs/.bench-1m.toml "$tmp/s1"
