#!/usr/bin/env bash
# Store safety, as a hostile or careless operator would try it (docs/reliability.md, "Store
# safety"): canyon deletes only files it wrote and indexed, never follows a path out of the
# store, writes only into a new, empty or canyon folder, lets one writer at a time in, keeps a
# slot's version one job's, serves read-only stores, and bounds what a manifest or a bad
# job can cost. Each trial reproduces a failure seen on the session-6 main (issue 18).
# Usage: store_safety_test.sh CANYON DATASETS DEMO_FIXTURE REPO
set -u
canyon="$(realpath "$1")" data="$(realpath "$2")" fixture="$(realpath "$3")" repo="$(realpath "$4")"
tmp=$(mktemp -d)
cleanup() {
  umount "$tmp/ro" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
. "$(dirname "$0")/../cli/check.sh"

# ~200 x 200 m of the Upper East Side at 4 m, 2 heights, 2 epochs: a few seconds.
job() {  # job NAME STORE [EXTRA [HEIGHTS]]
  cat >"$tmp/$1.toml" <<TOML
[area]
bbox = [-73.9570, 40.7790, -73.9546, 40.7808]
[grid]
resolution_m = 4
tile_size_cells = 16
heights_m = ${4:-[2, 30]}
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T15:00:00Z"
epochs_per_slot = 2
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
[navigation]
files = ["$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"]
[receiver]
attenuation_db = 6
${3:-}
[output]
store = "$2"
TOML
  echo "$tmp/$1.toml"
}
att3() { sed 's/^attenuation_db = 6/attenuation_db = 3/' "$1" >"$2"; echo "$2"; }
tifs() { find -L "$1" -name '*.tif' | wc -l; }
quiet() { "$@" >/dev/null 2>&1; }
slot=20260427T140000Z

# --- 1. A slot folder moved to another disk and linked back keeps everything canyon did not
# write, and the link, through the next publish.
S="$tmp/s1"
small=$(job small "$S")
"$canyon" map "$small" --no-progress >/dev/null 2>&1
mkdir -p "$tmp/big"
mv "$S/rasters/$slot" "$tmp/big/slotdata"
ln -s "$tmp/big/slotdata" "$S/rasters/$slot"
echo "keep me" >"$tmp/big/slotdata/README-keep.txt"
units=$(sqlite3 "$S/index.gpkg" "SELECT count(*) FROM units")
"$canyon" map "$(att3 "$small" "$tmp/small_att3.toml")" --store "$S" --no-progress \
  >"$tmp/1.out" 2>"$tmp/1.err"
check "1 symlinked slot: the new version publishes (exit 0)" test $? -eq 0
check "1 symlinked slot: verify ok" quiet "$canyon" store verify "$S"
check "1 symlinked slot: the operator's file is kept" test -f "$tmp/big/slotdata/README-keep.txt"
check "1 symlinked slot: the link is kept" test -L "$S/rasters/$slot"
check "1 symlinked slot: the superseded version's rasters are gone, the new ones there" \
  test "$(tifs "$tmp/big/slotdata")" -eq $((2 * units))

# --- 2. Other programs' files in the store folder stay; a folder that is not a store is refused.
mkdir -p "$S/Downloads"
echo "half a movie" >"$S/Downloads/bigmovie.mkv.part"
"$canyon" map "$small" --store "$S" --force --no-progress >/dev/null 2>&1
check "2 another program's .part file in the store is kept" test -f "$S/Downloads/bigmovie.mkv.part"
mkdir -p "$tmp/home"
echo "my notes" >"$tmp/home/notes.txt"
"$canyon" map "$small" --store "$tmp/home" --no-progress >/dev/null 2>"$tmp/2.err"
check "2 a non-empty folder that is no store: exit 1" test $? -eq 1
check "2 ... says why" grep -q "not empty and not a canyon store" "$tmp/2.err"
check "2 ... and writes nothing there" test "$(ls -A "$tmp/home")" = "notes.txt"
root_job=$(job rootjob "/")
"$canyon" job check "$root_job" >/dev/null 2>"$tmp/2b.err"
check "2 store = \"/\": job check exit 1" test $? -eq 1
check "2 ... names output.store" grep -q "output.store: /: not empty and not a canyon store" "$tmp/2b.err"

# --- 3. An indexed path leading out of the store is never followed.
mkdir -p "$tmp/outside"
echo "victim" >"$tmp/outside/victim.tif"
sqlite3 "$S/index.gpkg" "INSERT INTO files (path, kind, slot_id, run_id, created_at)
  VALUES ('../outside/victim.tif', 'unit', 'gone-slot', 0, '2026-01-01T00:00:00Z')"
"$canyon" store prune "$S" --older-than 3650d >/dev/null 2>"$tmp/3.err"  # prunes no real slot
check "3 prune with a '..' path in the index: exit 1" test $? -eq 1
check "3 ... names the unsafe path" grep -q "unsafe path '../outside/victim.tif'" "$tmp/3.err"
check "3 ... deletes nothing outside" test -f "$tmp/outside/victim.tif"
sqlite3 "$S/index.gpkg" "DELETE FROM files WHERE path LIKE '../%'"
sqlite3 "$S/index.gpkg" "UPDATE rasters SET path = '../outside/victim.tif'
  WHERE rowid = (SELECT min(rowid) FROM rasters)"
"$canyon" store verify "$S" >/dev/null 2>"$tmp/3b.err"
rc=$?
check "3 verify with a '..' raster path: exit 1" test "$rc" -eq 1
check "3 ... names the unsafe path" grep -q "unsafe path '../outside/victim.tif'" "$tmp/3b.err"

# --- 4. One writer at a time: the second is refused, the first completes.
W="$tmp/s4"
wide=$(job wide "$W" "" "[2, 10, 20, 30, 45, 60, 80, 100]")
"$canyon" map "$wide" --no-progress >"$tmp/4a.out" 2>"$tmp/4a.err" &
first=$!
for _ in $(seq 1 100); do [ -s "$W/.canyon-lock" ] && break; sleep 0.05; done
sleep 0.3
"$canyon" map "$wide" --force --no-progress >/dev/null 2>"$tmp/4b.err"
rc=$?
"$canyon" store info "$W" >/dev/null 2>"$tmp/4c.err"
reader_rc=$?
wait "$first"
first_rc=$?
check "4 a second writer 0.3 s later: exit 1" test "$rc" -eq 1
check "4 ... names the first" grep -q "is being written by another canyon (pid [0-9]* on" "$tmp/4b.err"
check "4 the first writer completes (exit 0)" test "$first_rc" -eq 0
check "4 a reader meanwhile never needs the lock (exit 0)" test "$reader_rc" -eq 0
check "4 the store verifies" quiet "$canyon" store verify "$W"

# --- 5. Height labels: two heights sharing one layer folder are refused.
collide=$(job collide "$tmp/s5" "" "[2.001, 2.002]")
"$canyon" job check "$collide" >/dev/null 2>"$tmp/5.err"
check "5 heights 2.001 and 2.002: exit 1" test $? -eq 1
check "5 ... says they share h002.00m" grep -q "share the layer name h002.00m" "$tmp/5.err"

# --- 6. A store is one job's heights; a new receiver republishes whole slots, never a mix.
other=$(job other "$S" "" "[2, 10]")
"$canyon" map "$other" --no-progress >/dev/null 2>"$tmp/6.err"
check "6 other heights on an existing store: exit 1" test $? -eq 1
check "6 ... names both" grep -q "height layers are \[2, 30\] m, the job's \[2, 10\] m" "$tmp/6.err"
C="$tmp/s6-clean"
"$canyon" map "$tmp/small_att3.toml" --store "$C" --no-progress >/dev/null 2>&1
"$canyon" map "$tmp/small_att3.toml" --store "$S" --no-progress >/dev/null 2>&1
check "6 the republished slot equals a clean run of that job" \
  cmp -s <(store_content "$S" | cut -d'|' -f1-5) <(store_content "$C" | cut -d'|' -f1-5)
check "6 ... and its published files are all that job's units'" test "$(sqlite3 "$S/index.gpkg" \
  "SELECT count(*) FROM published_files WHERE path NOT IN (SELECT path FROM rasters)")" -eq 0

# --- 7. Read-only stores (a read-only mount): every reader works.
mkdir -p "$tmp/ro-src" "$tmp/ro"
cp -a "$C" "$tmp/ro-src/store"
if mount --bind "$tmp/ro-src" "$tmp/ro" 2>/dev/null && mount -o remount,bind,ro "$tmp/ro" 2>/dev/null; then
  R="$tmp/ro/store"
  check "7 read-only: store info" quiet "$canyon" store info "$R"
  check "7 read-only: store verify" quiet "$canyon" store verify "$R"
  printf 'id,lat,lon\np,40.7800,-73.9560\n' >"$tmp/points.csv"
  check "7 read-only: sample" quiet "$canyon" sample --store "$R" --points "$tmp/points.csv"
  printf 'id,start_lat,start_lon,dest_lat,dest_lon,departure\nr1,40.7792,-73.9566,40.7806,-73.9549,2026-04-27T14:10:00Z\n' >"$tmp/m1.csv"
  "$canyon" plan --store "$R" --manifest "$tmp/m1.csv" --out "$tmp/ro-plan" >/dev/null 2>&1
  check "7 read-only: plan (exit 0 or a failed request, not an error)" test $? -le 1 -a -f "$tmp/ro-plan/metrics.csv"
  check "7 read-only: report" quiet "$canyon" report --store "$R" --out "$tmp/ro-report" --no-progress
  "$canyon" map "$tmp/small_att3.toml" --store "$R" --no-progress >/dev/null 2>"$tmp/7.err"
  check "7 read-only: a writer fails cleanly (exit 1)" test $? -eq 1
  umount "$tmp/ro"
else
  echo "SKIP - 7 read-only mount: mount --bind is not permitted here"
fi

# --- 8. A killed --force rewrite: verify checks what readers use; the dead run is marked.
K="$tmp/s8"
"$canyon" map "$wide" --store "$K" --no-progress >/dev/null 2>&1
"$canyon" map "$wide" --store "$K" --force --no-progress >/dev/null 2>&1 &
victim=$!
for _ in $(seq 1 200); do
  [ "$(sqlite3 "$K/index.gpkg" "SELECT count(*) FROM runs WHERE status = 'running'" 2>/dev/null)" = 1 ] && break
  sleep 0.05
done
sleep 0.5
kill -9 "$victim"
wait "$victim" 2>/dev/null
"$canyon" store verify "$K" >"$tmp/8.out"
check "8 after a killed --force: verify ok" test $? -eq 0
check "8 ... and it checked the published rasters" grep -qE "rasters checked  [1-9]" "$tmp/8.out"
"$canyon" map "$wide" --store "$K" --no-progress >/dev/null 2>"$tmp/8.err"
check "8 the next run says a run died, and completes" bash -c "test $? -eq 0 && grep -q 'ended without finishing' '$tmp/8.err'"
check "8 the dead run's row says died" test "$(sqlite3 "$K/index.gpkg" "SELECT count(*) FROM runs WHERE status = 'died'")" -eq 1

# --- 9. A manifest of thousands of rows plans in bounded memory; CSV ids of any text.
python3 - "$repo/jobs/demo-manifest.csv" "$tmp/big.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(rows[0].keys())
    for i in range(3000):
        r = dict(rows[i % len(rows)])
        r["id"] = ["Q%05d" % i, 'quote "%d", comma' % i, "two\nlines %d" % i, "=cmd|' /C calc'!A%d" % i][i % 4]
        w.writerow(r.values())
PY
(ulimit -v 2500000; /usr/bin/time -f "%M" "$canyon" plan --store "$fixture/store" \
  --manifest "$tmp/big.csv" --out "$tmp/big-plan" --max-memory-mb 600 >/dev/null 2>"$tmp/9.err")
rc=$?
check "9 3,000 requests under ulimit -v 2.5 GB, --max-memory-mb 600: exit 0 (got $rc)" test "$rc" -eq 0
peak=$(tail -1 "$tmp/9.err")
check "9 ... peak resident $((peak / 1024)) MB <= 900 MB" test "$peak" -le 921600
check "9 metrics.csv reads back: every id, formulas defused" python3 - "$tmp/big.csv" "$tmp/big-plan/metrics.csv" <<'PY'
import csv, sys
ids = [r["id"] for r in csv.DictReader(open(sys.argv[1], newline=""))]
rows = list(csv.DictReader(open(sys.argv[2], newline="")))
assert len(rows) == 3000 * 30, len(rows)
seen = {r["id"] for r in rows}
for i in ids:
    want = "'" + i if i.startswith("=") else i
    assert want in seen, (i, want)
print("  %d rows, %d distinct ids (quotes, commas, line breaks, '=' formulas)" % (len(rows), len(seen)))
PY
"$canyon" report --store "$fixture/store" --plan "$tmp/big-plan" --out "$tmp/big-report" --no-progress >/dev/null 2>"$tmp/9r.err"
check "9 the report reads that metrics.csv" test $? -eq 0

finish "store safety"
