#!/usr/bin/env bash
# End-to-end checks of `canyon map` and `canyon store`: bad jobs fail before any work, kill -9
# mid-run then re-run gives the same store as a clean run, shards + merge equal a local run,
# Slurm/Kubernetes variables pick the shard, prune removes old slots.
set -u
canyon="$(realpath "$1")"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

# A small patch of the Upper East Side: 6 heights x 9 tiles = 54 units, a few seconds.
job() {  # job NAME STORE [EXTRA_GRID_LINE] [NAV] [START] [BBOX]
  cat >"$tmp/$1.toml" <<TOML
[job]
name = "$1"
[area]
bbox = ${6:-[-73.9556, 40.7795, -73.9546, 40.7802]}
[grid]
resolution_m = 2
tile_size_cells = 16
heights_m = [2, 10, 20, 30, 45, 60]
${3:-}
[time]
start = "${5:-2026-04-27T14:00:00Z}"
end = "${5:-2026-04-27T14:00:00Z}"
slot_minutes = 60
epochs_per_slot = 2
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
[navigation]
files = ["${4:-$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz}"]
[output]
store = "$2"
TOML
  # end = start + 1 h (sed keeps the heredoc readable)
  sed -i "0,/^end = \"\\(.*\\)T14:/s//end = \"\\1T15:/" "$tmp/$1.toml"
  echo "$tmp/$1.toml"
}


# --- bad jobs: exit 1 (bad input), a precise message, nothing written
bad() {  # bad NAME EXPECTED_WORDS  (job file already at $tmp/NAME.toml)
  "$canyon" map "$tmp/$1.toml" >/dev/null 2>"$tmp/$1.err"
  local rc=$?
  check "bad job $1: exit 1" test $rc -eq 1
  check "bad job $1: says '$2'" grep -q -- "$2" "$tmp/$1.err"
  check "bad job $1: no store written" test ! -e "$tmp/$1-store"
}
job unknown "$tmp/unknown-store" "colour = 3" >/dev/null
bad unknown "unknown.toml:9: unknown key 'grid.colour'"
job wrongtype "$tmp/wrongtype-store" >/dev/null
sed -i 's/^resolution_m = 2/resolution_m = "two"/' "$tmp/wrongtype.toml"
bad wrongtype "wrongtype.toml:6: 'grid.resolution_m': expected a number"
job nonav "$tmp/nonav-store" "" "$data/gnss/brdc1170.26n" "2026-05-20T14:00:00Z" >/dev/null
bad nonav "no navigation data for the slot starting 2026-05-20T14:00:00Z"
job outside "$tmp/outside-store" "" "" "" "[-73.90, 40.70, -73.89, 40.71]" >/dev/null
bad outside "does not overlap the buildings' extent"
job heights "$tmp/heights-store" >/dev/null
sed -i 's/^heights_m = .*/heights_m = [2, 30, 10]/' "$tmp/heights.toml"
bad heights "'grid.heights_m': heights must be strictly increasing"

# --- a clean run, a no-op re-run, a verified store
clean=$(job clean "$tmp/clean-store")
"$canyon" map "$clean" --no-progress >"$tmp/clean.out" 2>"$tmp/clean.err"
check "clean run exit 0" test $? -eq 0
check "clean run: 54 units computed" grep -q "54 computed, 0 up to date, 0 failed" "$tmp/clean.out"
check "clean run: says where the store is and how to open it" grep -q "open in QGIS" "$tmp/clean.out"
check "clean run: its CPU seconds, user + sys" python3 - "$tmp/clean.out" <<'PY'
import re, sys
m = re.search(r"^cpu +([0-9.]+) s \(user ([0-9.]+) \+ sys ([0-9.]+),", open(sys.argv[1]).read(), re.M)
assert m, "no cpu line"
total, user, sys_ = map(float, m.groups())
assert total > 0 and abs(total - user - sys_) <= 0.11, m.groups()
PY
check "clean run: where the time went (tracing + prediction + rest = the run's seconds)" python3 - "$tmp/clean.out" <<'PY'
import re, sys
out = open(sys.argv[1]).read()
total = float(re.search(r"^computed +\d+ cells in ([0-9.]+) s", out, re.M).group(1))
t, p, rest = map(float, re.search(
    r"^time +([0-9.]+) s ray tracing, ([0-9.]+) s prediction and fix, ([0-9.]+) s the rest$", out, re.M).groups())
assert t > 0 and p >= 0 and rest >= 0, out  # this small job predicts in under 0.05 s
assert abs(t + p + rest - total) <= 0.15 + 1e-9, (t, p, rest, total)  # each printed to 0.05 s
PY
"$canyon" map "$clean" --no-progress >"$tmp/rerun.out" 2>"$tmp/rerun.err"
check "re-run computes nothing and says so" grep -q "nothing to compute" "$tmp/rerun.err"
check "re-run: 0 computed" grep -q "0 computed, 54 up to date" "$tmp/rerun.out"
"$canyon" store verify "$tmp/clean-store" >"$tmp/verify.out"
check "store verify ok" test $? -eq 0
check "store verify: integrity ok" grep -q "index integrity  ok" "$tmp/verify.out"
store_content "$tmp/clean-store" >"$tmp/clean.content"
check "clean store has 54 x 10 raster rows" test "$(wc -l <"$tmp/clean.content")" -eq 540

# --- a relative --store from another directory; the mosaics still open from anywhere
(cd "$tmp" && "$canyon" map "$clean" --store rel-store --no-progress >/dev/null 2>&1)
check "relative --store: exit 0" test $? -eq 0
store_content "$tmp/rel-store" >"$tmp/rel.content"
check "relative --store: same content as the clean run" cmp -s "$tmp/clean.content" "$tmp/rel.content"
vrt=$(find "$tmp/rel-store/mosaics" -name error_max_m.vrt | head -1)
(cd / && gdalinfo "$vrt" >"$tmp/vrt.info" 2>&1)
check "mosaic VRT opens from another directory" grep -q "Size is 4[0-9], [34][0-9]" "$tmp/vrt.info"
check "mosaic VRT refers to its tiles relatively" grep -q 'relativeToVRT="1"' "$vrt"
check "every mosaic has a QGIS style beside it, valid XML with its classes" python3 - "$tmp/rel-store" <<'PY'
import glob, sys, xml.etree.ElementTree as ET
vrts = glob.glob(sys.argv[1] + "/mosaics/*/*/*.vrt")
assert len(vrts) == 60, len(vrts)  # 6 heights x 10 variables
for v in vrts:
    root = ET.parse(v[:-4] + ".qml").getroot()
    assert root.tag == "qgis", v
    r = root.find("pipe/rasterrenderer")
    assert r is not None and r.get("band") == "1", v
    if v.endswith("mask.vrt"):
        assert r.get("type") == "paletted" and len(r.findall("colorPalette/paletteEntry")) == 4
    else:
        items = r.findall("rastershader/colorrampshader/item")
        assert r.get("type") == "singlebandpseudocolor" and len(items) >= 5, v
        if "error_" in v:
            assert [i.get("value") for i in items] == ["5", "10", "20", "40", "60", "inf"], v
PY

check "the store's QGIS project: valid XML, every layer resolvable, grouped by slot and height" python3 - "$tmp/rel-store" <<'PY'
import os, sys, xml.etree.ElementTree as ET
store = sys.argv[1]
root = ET.parse(store + "/canyon.qgs").getroot()
assert root.tag == "qgis" and root.get("version"), root.attrib
assert root.find("projectCrs/spatialrefsys/wkt").text.strip().startswith(("PROJCRS", "PROJCS"))
assert root.find("properties/Paths/Absolute").text == "false"
layers = {l.find("id").text: l for l in root.findall("projectlayers/maplayer")}
tree = root.find("layer-tree-group")
refs = [n.get("id") for n in tree.iter("layer-tree-layer")]
assert sorted(refs) == sorted(layers), "layer tree and project layers differ"
for lid, l in layers.items():
    for tag in ("datasource", "layername", "provider", "srs/spatialrefsys/wkt"):
        assert l.find(tag) is not None and l.find(tag).text, (lid, tag)
    src = l.find("datasource").text.split("|")[0]
    path = os.path.normpath(os.path.join(store, src))
    assert os.path.exists(path), (lid, path)  # relative to the project file
    if l.get("type") == "raster":
        assert l.find("pipe/rasterrenderer") is not None, lid
names = [l.find("layername").text for l in layers.values()]
assert any(n.startswith("buildings") for n in names) and "tile grid" in names, names
slots = tree.findall("layer-tree-group")
assert len(slots) == 1, len(slots)  # the job has one slot
heights = slots[0].findall("layer-tree-group")
assert len(heights) == 6 and all(len(h.findall("layer-tree-layer")) == 10 for h in heights)
assert sum(1 for n in tree.iter("layer-tree-layer") if n.get("checked") == "Qt::Checked") == 3
PY

# --- kill -9 at several points, then re-run: the store ends identical to the clean run
killed=$(job killed "$tmp/killed-store")
trials=0
survived=0
for delay in 0.3 0.8 1.3 1.8 2.5; do
  "$canyon" map "$killed" --no-progress >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  trials=$((trials + 1))
  if [ -f "$tmp/killed-store/index.gpkg" ]; then
    ok=$(sqlite3 "$tmp/killed-store/index.gpkg" "PRAGMA integrity_check")
    [ "$ok" = "ok" ] && survived=$((survived + 1))
  else
    survived=$((survived + 1))  # killed before the index existed
  fi
done
check "index intact after each of $trials kill -9 ($survived)" test "$survived" -eq "$trials"
"$canyon" map "$killed" --no-progress >"$tmp/resume.out" 2>&1
check "resume after kill -9 exit 0" test $? -eq 0
store_content "$tmp/killed-store" >"$tmp/killed.content"
check "killed + resumed store equals the clean run" cmp -s "$tmp/clean.content" "$tmp/killed.content"
check "no .part files left" test -z "$(find "$tmp/killed-store" -name '*.part')"
"$canyon" store verify "$tmp/killed-store" >/dev/null
check "killed + resumed store verifies" test $? -eq 0

# --- a corrupted raster is detected and recomputed
victim=$(find "$tmp/killed-store/rasters" -name '*_mask.tif' | head -1)
printf 'garbage' | dd of="$victim" bs=1 seek=200 conv=notrunc 2>/dev/null
"$canyon" store verify "$tmp/killed-store" >/dev/null
check "store verify catches a corrupted raster" test $? -eq 1
"$canyon" map "$killed" --no-progress >"$tmp/repair.out" 2>"$tmp/repair.err"
check "corrupted raster recomputed" grep -q "does not match its checksum" "$tmp/repair.err"
check "repair: exactly one unit computed" grep -q " 1 computed, 53 up to date" "$tmp/repair.out"
store_content "$tmp/killed-store" >"$tmp/repaired.content"
check "repaired store equals the clean run" cmp -s "$tmp/clean.content" "$tmp/repaired.content"

# --- shards: two by flag, one more via Slurm's variables on a 3-way split, then merge
sharded=$(job sharded "$tmp/sharded-store")
"$canyon" map "$sharded" --shard 0/2 --no-progress >"$tmp/s0.out" 2>&1
check "shard 0/2 exit 0" test $? -eq 0
check "shard 0/2 computes 27 units" grep -q "27 computed" "$tmp/s0.out"
check "shard writes its own fragment" test -f "$tmp/sharded-store/fragments/shard-0-of-2.gpkg"
SLURM_ARRAY_TASK_ID=11 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_COUNT=2 \
  "$canyon" map "$sharded" --no-progress >"$tmp/s1.out" 2>&1
check "Slurm array task 11 of 10-11 is shard 1/2" test -f "$tmp/sharded-store/fragments/shard-1-of-2.gpkg"
"$canyon" store merge "$tmp/sharded-store" >"$tmp/merge.out"
check "merge exit 0" test $? -eq 0
check "merge publishes the slot" grep -q "published 1 slot" "$tmp/merge.out"
check "fragments removed after merge" test -z "$(ls "$tmp/sharded-store/fragments" 2>/dev/null)"
store_content "$tmp/sharded-store" >"$tmp/sharded.content"
check "sharded + merged store equals the local run" cmp -s "$tmp/clean.content" "$tmp/sharded.content"
JOB_COMPLETION_INDEX=0 "$canyon" map "$sharded" --no-progress >/dev/null 2>"$tmp/k8s.err"
check "Kubernetes index without CANYON_SHARD_COUNT: exit 2" test $? -eq 2
check "... and says what to set" grep -q "CANYON_SHARD_COUNT" "$tmp/k8s.err"
"$canyon" map "$sharded" --shard 2/2 >/dev/null 2>&1
check "--shard 2/2 is exit 2" test $? -eq 2

# --- prune: the 2026-04-27 slot is older than 7 days
# --- resource guard: a job over --max-pairs stops before any work, with its estimate
guard=$(job guard "$tmp/guard-store")
"$canyon" map "$guard" --max-pairs 1000 >/dev/null 2>"$tmp/guard.err"
check "guard: exit 2" test $? -eq 2
check "guard: says the estimate and how to go ahead" \
  grep -q "guard.toml: the job needs .* (cell, satellite) evaluations (.* cells x 6 heights x 1 slots x epochs x satellites), more than --max-pairs 1000 .*run again with --yes" "$tmp/guard.err"
check "guard: nothing written" test ! -e "$tmp/guard-store"

# --- receiver profiles: selected by name; the open-sky floor bounds every error from below
profile=$(job profile "$tmp/profile-store")
printf '[receiver]\nprofile = "ublox-m8t"\n' >>"$profile"
"$canyon" map "$profile" --no-progress >/dev/null 2>"$tmp/profile.err"
check "profile ublox-m8t: exit 0" test $? -eq 0
check "profile ublox-m8t: every error >= its 2.5 m floor, the paper's receiver has lower ones" \
  python3 - "$tmp/profile-store" "$tmp/clean-store" <<'PY'
import glob, json, subprocess, sys
def minimum(vrt):
    info = json.loads(subprocess.check_output(["gdalinfo", "-json", "-stats", vrt], stderr=subprocess.DEVNULL))
    return info["bands"][0]["minimum"]
prof = sorted(glob.glob(sys.argv[1] + "/mosaics/*/*/error_max_m.vrt"))
paper = sorted(glob.glob(sys.argv[2] + "/mosaics/*/*/error_max_m.vrt"))
assert len(prof) == len(paper) == 6, (len(prof), len(paper))
lows = [minimum(v) for v in prof]
assert all(m >= 2.5 - 1e-4 for m in lows), lows  # sqrt(e^2 + 2.5^2) >= 2.5 (float32)
assert min(minimum(v) for v in paper) < 2.5
print("  minimum worst error per height, ublox-m8t: " + ", ".join("%.2f" % m for m in lows))
PY
bad_profile=$(job badprofile "$tmp/badprofile-store")
printf '[receiver]\nprofile = "nope"\n' >>"$bad_profile"
"$canyon" map "$bad_profile" >/dev/null 2>"$tmp/badprofile.err"
check "unknown profile: exit 1" test $? -eq 1
check "unknown profile: names file, line and the known profiles" \
  grep -q "badprofile.toml:2[0-9]: 'receiver.profile': unknown receiver profile 'nope' (known: paper, smartphone, smartphone-l1l5, survey-grade, ublox-f9p, ublox-m8t)" "$tmp/badprofile.err"

"$canyon" store info "$tmp/clean-store" >"$tmp/info.out"
check "store info lists the published slot" grep -q "20260427T140000Z .* 54/54" "$tmp/info.out"
"$canyon" store prune "$tmp/clean-store" --older-than 7d >"$tmp/prune.out"
check "prune exit 0" test $? -eq 0
check "prune removed the slot" grep -q "pruned 1 slot" "$tmp/prune.out"
check "prune removed its files" test ! -e "$tmp/clean-store/rasters/20260427T140000Z"
check "index has no slot left" test "$(sqlite3 "$tmp/clean-store/index.gpkg" 'SELECT count(*) FROM slots')" -eq 0
"$canyon" store prune "$tmp/clean-store" --older-than soon >/dev/null 2>&1
check "prune with a bad age: exit 1" test $? -eq 1
"$canyon" store prune "$tmp/clean-store" --older-than 144115188075855507d >/dev/null 2>"$tmp/age.err"
check "prune with an age that overflows: exit 1, said so" \
  bash -c "test $? -eq 1 && grep -q 'more than a thousand years' '$tmp/age.err'"
many=$(job many "$tmp/many-store")
sed -i 's/^end = .*/end = "2046-04-27T14:00:00Z"/; s/^slot_minutes = 60/slot_minutes = 1/' "$many"
timeout 20 "$canyon" job check "$many" >/dev/null 2>"$tmp/many.err"
check "ten million one-minute slots: refused at once (exit 1)" test $? -eq 1
check "... saying how many" grep -q "slots of 1 min, more than 100000: split the job" "$tmp/many.err"

finish map
