#!/usr/bin/env bash
# Faults during `canyon map`, with figures (docs/reliability.md):
#  1. SIGKILL at random moments (>= 20 trials: half on an empty store, half during a --force
#     rewrite), then a re-run: the store must equal a clean run's (checksums), pass
#     `canyon store verify` (PRAGMA integrity_check + every indexed raster's SHA-256).
#  2. Disk full (a tmpfs smaller than the store): a clear error, a consistent store, and after
#     moving it to a roomy disk a re-run completes it identically.
#  3. Readers during writes: `canyon plan` runs in a loop while a map run rewrites the slot with
#     another receiver; every plan must succeed as on the old or the new version, never a mix.
# Usage: map_faults_test.sh CANYON SHARED_DATASETS [TRIALS] [FIGURES_CSV]
set -u
canyon="$(realpath "$1")"
data="$(realpath "$2")"
trials="${3:-20}"
figures_out="${4:-}"
tmp=$(mktemp -d)
cleanup() {
  mountpoint -q "$tmp/full" 2>/dev/null && umount "$tmp/full"
  rm -rf "$tmp"
}
trap cleanup EXIT
. "$(dirname "$0")/../cli/check.sh"
RANDOM=20261215  # reproducible kill times

job() {  # job NAME STORE [ATTENUATION_DB]
  cat >"$tmp/$1.toml" <<TOML
[job]
name = "$1"
[area]
bbox = [-73.9556, 40.7795, -73.9546, 40.7802]
[grid]
resolution_m = 2
tile_size_cells = 16
heights_m = [2, 20, 45]
halo_m = 150  # not the exact reach: these checks are about the store, not the physics
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T15:00:00Z"
slot_minutes = 60
epochs_per_slot = 2
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
[navigation]
files = ["$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"]
[receiver]
attenuation_db = ${3:-6}
[output]
store = "$2"
TOML
  echo "$tmp/$1.toml"
}
elapsed() { python3 -c "import time; print(time.monotonic())"; }

# --- reference: a clean run
clean=$(job clean "$tmp/clean")
t0=$(elapsed)
"$canyon" map "$clean" --no-progress >/dev/null 2>&1
check "clean run" test $? -eq 0
t1=$(elapsed)
run_s=$(python3 -c "print(max(0.3, $t1 - $t0))")
store_content "$tmp/clean" >"$tmp/clean.content"
units=$(wc -l <"$tmp/clean.content")
echo "  clean run: $run_s s, $((units / 6)) units"

# --- 1. kill -9 at random moments
survived=0
for k in $(seq 1 "$trials"); do
  store="$tmp/kill-$k"
  j=$(job "kill$k" "$store")
  force=""
  if [ $((k % 2)) -eq 0 ]; then  # even trials: kill a --force rewrite of a complete store
    cp -a "$tmp/clean" "$store"
    force="--force"
  fi
  delay=$(python3 -c "print(round(0.02 + ($RANDOM / 32767.0) * $run_s, 3))")
  "$canyon" map "$j" $force --no-progress >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  "$canyon" map "$j" --no-progress >/dev/null 2>&1
  rc=$?
  store_content "$store" >"$tmp/kill.content"
  if [ $rc -eq 0 ] && cmp -s "$tmp/clean.content" "$tmp/kill.content" &&
     "$canyon" store verify "$store" >"$tmp/verify.out" 2>&1; then
    survived=$((survived + 1))
  else
    echo "  trial $k (kill after $delay s${force:+, during --force}): rc $rc"
    tail -3 "$tmp/verify.out"
  fi
  rm -rf "$store"
done
echo "  kill -9 trials: $survived of $trials ended complete, identical and verified"
check "every kill -9 trial recovers to the clean store" test "$survived" -eq "$trials"
echo "kill_trials,$trials,$survived,clean run $run_s s" >"$tmp/figures.csv"

# --- 2. disk full
mkdir -p "$tmp/full"
size_kb=$(du -sk "$tmp/clean" | cut -f1)
small_kb=$((size_kb * 2 / 5))
if mount -t tmpfs -o size=${small_kb}k tmpfs "$tmp/full" 2>/dev/null; then
  j=$(job full "$tmp/full/store")
  "$canyon" map "$j" --no-progress >/dev/null 2>"$tmp/guard.err"
  check "disk full: the size guard refuses first, with its estimate" \
    bash -c "test $? -eq 2 && grep -q 'its store may need up to .* MB, .* MB are free there' '$tmp/guard.err' && test ! -e '$tmp/full/store'"
  "$canyon" map "$j" --yes --no-progress >"$tmp/full.out" 2>"$tmp/full.err"
  rc=$?
  echo "  disk full (${small_kb} KiB tmpfs, the store needs ${size_kb} KiB): exit $rc; $(grep -m1 -iE 'no space|disk is full' "$tmp/full.err" | cut -c1-160)"
  check "disk full: the run fails" test $rc -ne 0
  check "disk full: the error says so" grep -qiE "no space left on device|database or disk is full" "$tmp/full.err"
  "$canyon" store verify "$tmp/full/store" >"$tmp/full.verify" 2>&1
  check "disk full: what was indexed is intact (integrity_check, checksums)" test $? -eq 0
  cp -a "$tmp/full/store" "$tmp/roomy"
  umount "$tmp/full"
  sed -i "s|^store = .*|store = \"$tmp/roomy\"|" "$j"
  "$canyon" map "$j" --no-progress >/dev/null 2>&1
  check "disk full: after moving the store, a re-run completes it" test $? -eq 0
  store_content "$tmp/roomy" >"$tmp/roomy.content"
  check "disk full: ... identical to the clean run" cmp -s "$tmp/clean.content" "$tmp/roomy.content"
  echo "disk_full,${small_kb} KiB tmpfs for a ${size_kb} KiB store,exit $rc,$(grep -m1 -ioE 'no space left on device|database or disk is full' "$tmp/full.err" | head -1)" >>"$tmp/figures.csv"
else
  echo "  SKIPPED disk-full checks: cannot mount a tmpfs here (needs root / CAP_SYS_ADMIN)"
fi

# --- 3. readers during writes
store="$tmp/shared"
a=$(job a "$store" 6)
b=$(job b "$store" 3)
cat >"$tmp/manifest.csv" <<CSV
id,start_lat,start_lon,dest_lat,dest_lon,departure
r1,40.779550,-73.955550,40.780030,-73.954830,2026-04-27T14:30:00Z
r2,40.779950,-73.954710,40.779710,-73.955430,2026-04-27T14:30:00Z
CSV
plan() {  # plan OUT: exit status and metrics of a plan on the shared store
  "$canyon" plan --store "$store" --manifest "$tmp/manifest.csv" --out "$1" >/dev/null 2>"$1.err"
  echo "exit $?" >"$1.status"
  cat "$1.status" "$1/metrics.csv" 2>/dev/null
}
"$canyon" map "$b" --no-progress >/dev/null 2>&1 && plan "$tmp/base-b" >"$tmp/B"
rm -rf "$store"
"$canyon" map "$a" --no-progress >/dev/null 2>&1 && plan "$tmp/base-a" >"$tmp/A"
check "readers: the two versions plan differently (so a mix would show)" bash -c "! cmp -s '$tmp/A' '$tmp/B'"
reads=0 saw_a=0 saw_b=0 bad=0
for flip in "$b" "$a" "$b" "$a"; do
  "$canyon" map "$flip" --no-progress >/dev/null 2>&1 &
  writer=$!
  while kill -0 "$writer" 2>/dev/null; do
    reads=$((reads + 1))
    plan "$tmp/read" >"$tmp/R"
    if cmp -s "$tmp/R" "$tmp/A"; then saw_a=$((saw_a + 1))
    elif cmp -s "$tmp/R" "$tmp/B"; then saw_b=$((saw_b + 1))
    else bad=$((bad + 1)); echo "  read $reads: neither version"; head -3 "$tmp/R"; cat "$tmp/read.err" | head -3
    fi
  done
  wait "$writer"
done
echo "  readers during 4 rewrites (A -> B -> A -> B -> A): $reads plans, $saw_a saw version A, $saw_b version B, $bad anything else"
check "readers: every plan during a rewrite is exactly one complete version" test "$bad" -eq 0
check "readers: enough overlapping reads" test "$reads" -ge 8
echo "readers,$reads,$saw_a,$saw_b,$bad" >>"$tmp/figures.csv"
cat "$tmp/figures.csv"
[ -z "$figures_out" ] || cp "$tmp/figures.csv" "$figures_out"
finish reliability
