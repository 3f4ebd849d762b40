#!/usr/bin/env bash
# Epoch-sampling benchmark (Issue 41, item 3): how well a slot's per-cell p50 and p95 from N
# epochs agree with a 120-epoch reference, for each placement of the N epochs in their strata
# (time.epoch_placement: start, centred, stratified), against the bar of an independent
# 60-epoch sampling. The reference is 120 epochs at the middles of 30-s steps (15 s, 45 s, ...),
# so no sampling below shares an epoch with it except by a stratified draw's chance; the
# 60-epoch bars are epochs at each minute's start (0 s, 60 s, ...) and middle (30 s, 90 s, ...).
# Centred and stratified epochs get the midpoint percentile (type 5), start ones type 7
# (core/percentile.hpp).
# One job (default jobs/demo.toml), one height (default 2 m above the ground), the job's first
# slot; PROFILE (default smartphone-l1l5) replaces the job's receiver. Each run from an empty
# store; each line: epochs, placement, canyon's CPU seconds (user + sys) and the agreement
# (bench/epoch_sampling_compare.py: median |difference|, share of cells > 1 m, Spearman).
# Usage: [JOB=jobs/x.toml] [HEIGHT=2] [EPOCHS="4 8 15 30"] [PLACEMENTS="start centred stratified"]
#        [PROFILE=p] [REF_STORE=DIR] [BARS=0] bench/epoch_sampling.sh [canyon]
# REF_STORE: the reference store is mapped there if it does not exist, and kept (later runs with
# the same job, height and profile reuse it); BARS=0 skips the 60-epoch bars.
set -euo pipefail
canyon="${1:-build/release/canyon}"
job_in="${JOB:-jobs/demo.toml}"
height="${HEIGHT:-2}"
profile="${PROFILE:-smartphone-l1l5}"
epochs="${EPOCHS:-4 8 15 30}"
placements="${PLACEMENTS:-start centred stratified}"
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
jobdir=$(dirname "$job_in")
# The jobs are written beside the given one (their relative paths stay valid), named by this
# run's PID (make_job runs in a subshell: an array could not collect them).
trap 'rm -rf "$tmp" "$jobdir"/.bench-sampling-$$-*.toml' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "job $job_in, height $height m, profile $profile"
# make_job NAME TIME_LINES: the job at one height, its first slot, the given epochs.
make_job() {
  local job="$jobdir/.bench-sampling-$$-$1.toml"
  awk -v h="$height" -v p="$profile" -v t="$2" '
    /^\[receiver\]/ { print; print "profile = \"" p "\""; skip = 1; next }
    /^\[/ { skip = 0 }
    skip { next }
    /^heights_m *=/ { print "heights_m = [" h "]"; next }
    /^(epochs_per_slot|epoch_step_s|epoch_placement) *=/ { next }
    /^slot_minutes *=/ { print; n = split(t, lines, ";"); for (i = 1; i <= n; i++) print lines[i]; next }
    { print }' "$job_in" >"$job"
  # One slot: the window's end moved to the first slot's end.
  python3 - "$job" <<'PY'
import re, sys, datetime
p = sys.argv[1]
s = open(p).read()
start = re.search(r'^start *= *"([^"]+)"', s, re.M).group(1)
minutes = float(re.search(r'^slot_minutes *= *([0-9.]+)', s, re.M).group(1))
t0 = datetime.datetime.fromisoformat(start.replace("Z", "+00:00"))
end = (t0 + datetime.timedelta(minutes=minutes)).strftime("%Y-%m-%dT%H:%M:%SZ")
s = re.sub(r'^end *= *"[^"]+"', f'end = "{end}"', s, flags=re.M)
open(p, "w").write(s)
PY
  echo "$job"
}
run() { # run NAME TIME_LINES: map into $tmp/NAME, print the CPU seconds
  local job
  job=$(make_job "$1" "$2")
  /usr/bin/time -f "%U %S" -o "$tmp/time" "$canyon" map "$job" --store "$tmp/$1" --no-progress \
    >"$tmp/out" 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
  awk '{ printf "%7.1f", $1 + $2 }' "$tmp/time"
}
slot_layer() {
  slot=$(ls "$tmp/ref/mosaics")
  layer=$(ls "$tmp/ref/mosaics/$slot" | head -1)
}
ref_time='epoch_step_s = 30;epoch_placement = "centred"'
if [[ -n "${REF_STORE:-}" ]]; then
  if [[ ! -d "$REF_STORE" ]]; then
    printf '%-28s cpu %s s\n' "reference: 120 centred" "$(run ref "$ref_time")"
    mv "$tmp/ref" "$REF_STORE"
  fi
  ln -s "$(realpath "$REF_STORE")" "$tmp/ref"
else
  printf '%-28s cpu %s s\n' "reference: 120 centred" "$(run ref "$ref_time")"
fi
slot_layer
compare() { /usr/bin/python3 "$here/epoch_sampling_compare.py" "$tmp/ref" "$tmp/$1" "$slot" "$layer"; }
for placement in $([[ "${BARS:-1}" == 0 ]] || echo start centred); do
  cpu=$(run bar "epochs_per_slot = 60;epoch_placement = \"$placement\"")
  printf '%-28s cpu %s s  %s\n' "bar: 60 $placement" "$cpu" "$(compare bar)"
  rm -rf "$tmp/bar"
done
for n in $epochs; do
  for placement in $placements; do
    cpu=$(run "$n-$placement" "epochs_per_slot = $n;epoch_placement = \"$placement\"")
    printf '%-28s cpu %s s  %s\n' "$n $placement" "$cpu" "$(compare "$n-$placement")"
    rm -rf "${tmp:?}/$n-$placement"
  done
done
