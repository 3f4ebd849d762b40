#!/usr/bin/env bash
# `canyon map` with [integrity]: an error model fitted from the shared Tsim Sha Tsui recording
# (canyon validate --obs, canyon errormodel fit), a small Upper East Side job with 4 epochs and
# two layers. Checked: the values files carry the three integrity bands after the nine others
# with their descriptions, and the store's variables table lists them; a job without
# [integrity] on the same store drops them again; bad [integrity] sections are refused naming
# the file and line. And the bands against `canyon probe --error-model` at cell centres, epoch
# by epoch: hpl_max_m is the largest probed HPL, hpl_p95_m the 95th percentile (type 7,
# computed here), availability the share of the 4 epochs within the alert limit.
#
# Tolerance, and why: the map sees the satellites from the area's centre, the probe from its
# point (< 200 m apart: lines of sight turned by < 1e-5 rad, and C/N0 by < 0.01 dB), so an
# HPL agrees to 1e-3 relative; a predicted C/N0 within 0.01 dB of a bin edge can fall in the
# neighbouring bin at one of the two places, so up to 1 cell in 10 may differ, none by a bin
# flip's sign error (those cells are printed).
set -u
canyon="$(realpath "$1")"
data="$(realpath "$2")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
v="$data/validation/hongkong_tst_2020"

"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  --buildings "$data/city/hk_tst_gnssrums.kml" --ground-m 4 --nav "$v"/hksc155c.20? \
  "$v"/hksc155d.20? --receiver-profile ublox-f9p --no-progress --out "$tmp/val" >/dev/null 2>&1
"$canyon" errormodel fit --validation "$tmp/val" --out "$tmp/model.toml" >/dev/null 2>&1
check "an error model fitted from the recording" test -s "$tmp/model.toml"

job() {  # job FILE STORE INTEGRITY-TABLE
  cat >"$1" <<TOML
[area]
bbox = [-73.9565, 40.7800, -73.9540, 40.7818]
[grid]
resolution_m = 2.0
heights_m = [2, 30]
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T15:00:00Z"
epochs_per_slot = 4
epoch_placement = "start"
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
height_attribute = "height"
[navigation]
files = ["$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"]
[receiver]
error_model = "$tmp/model.toml"
[output]
store = "$2"
$3
TOML
}
job "$tmp/int.toml" "$tmp/store" "[integrity]
alert_limit_m = 40"
"$canyon" map "$tmp/int.toml" --no-progress >"$tmp/map.txt" 2>&1
check "map with [integrity] exit 0" test $? -eq 0
check "map prints how many protection levels it computed" grep -q "^integrity  .*protection levels" "$tmp/map.txt"
slot=20260427T140000Z
unit=$(ls "$tmp"/store/rasters/$slot/h002m/*.tif | grep -v _mask | head -1)
check "the unit has 12 bands, the integrity ones last" python3 - "$unit" <<'PY'
import json, subprocess, sys
info = json.loads(subprocess.check_output(["gdalinfo", "-json", sys.argv[1]]))
names = [b.get("description") for b in info["bands"]]
assert len(names) == 12, names
assert names[9:] == ["hpl_p95_m", "hpl_max_m", "availability"], names
PY
check "the index lists the integrity variables" test "$(sqlite3 "$tmp/store/index.gpkg" \
  "SELECT group_concat(name) FROM (SELECT name FROM variables WHERE file='values' ORDER BY band)")" = \
  "error_max_m,error_mean_m,cp,n_sats_used,hdop,ground_m,error_p50_m,error_p95_m,nofix_frac,hpl_p95_m,hpl_max_m,availability"
check "a QGIS style for the availability mosaic" test -s "$tmp/store/mosaics/$slot/h002m/availability.qml"

# Cells: every 97th cell of both layers that is not an obstacle.
echo "id,height,lat,lon" >"$tmp/cells.csv"
for h in 2 30; do
  label=$(printf "h%03dm" "$h")
  vrt="$tmp/store/mosaics/$slot/$label/mask.vrt"
  gdal_translate -q -of XYZ "$vrt" "$tmp/xyz_$h.txt"
  awk -v h="$h" 'NR % 97 == 0 && ($3 == 0 || $3 == 4) {print h "_" NR, h, $1, $2}' "$tmp/xyz_$h.txt" |
    while read -r id hh x y; do
      read -r lon lat _ <<<"$(echo "$x $y" | gdaltransform -s_srs EPSG:32618 -t_srs EPSG:4326 -output_xy)"
      echo "$id,$hh,$lat,$lon" >>"$tmp/cells.csv"
    done
done
n=$(($(wc -l <"$tmp/cells.csv") - 1))
check "cells to compare: $n" test "$n" -ge 30
probe_demo_cells "$canyon" "$data" "$tmp/cells.csv" "$tmp" "14:00:00 14:15:00 14:30:00 14:45:00" \
  --error-model "$tmp/model.toml"
check "every probe ran" test ! -s "$tmp/probe.err"
"$canyon" sample --store "$tmp/store" --points "$tmp/cells.csv" --slot $slot >"$tmp/sample.csv" 2>"$tmp/sample.err"
check "probe equals map: hpl_p95_m, hpl_max_m, availability" python3 - "$tmp" <<'PY'
import csv, glob, json, sys
tmp = sys.argv[1]
sample = {(r["id"], float(r["height_m"]), r["variable"]): r["value"]
          for r in csv.DictReader(open(tmp + "/sample.csv"))}
def pct(v, q):
    v = sorted(v); hh = q * (len(v) - 1); lo = int(hh); hi = min(lo + 1, len(v) - 1)
    return v[lo] + (hh - lo) * (v[hi] - v[lo])
compared, differ, avail_seen = 0, [], set()
for c in csv.DictReader(open(tmp + "/cells.csv")):
    hpl = []
    for f in sorted(glob.glob("%s/p_%s_*.json" % (tmp, c["id"]))):
        p = json.load(open(f))
        if p["fix"]["status"] == "ok" and p["integrity"]["available"]:
            hpl.append(p["integrity"]["hpl_m"])
    got = {v: sample.get((c["id"], float(c["height"]), v), "")
           for v in ("hpl_p95_m", "hpl_max_m", "availability")}
    want_avail = sum(1 for x in hpl if x <= 40) / 4
    ok = abs(float(got["availability"]) - want_avail) < 1e-6
    if hpl:
        for v, want in (("hpl_max_m", max(hpl)), ("hpl_p95_m", pct(hpl, 0.95))):
            ok = ok and got[v] != "" and abs(float(got[v]) - want) <= 1e-3 * want + 1e-3
    else:
        ok = ok and got["hpl_max_m"] == ""
    avail_seen.add(want_avail)
    compared += 1
    if not ok:
        differ.append((c["id"], got, hpl))
print("  %d cells x 4 epochs compared, %d differ; availabilities seen %s" % (compared, len(differ), sorted(avail_seen)))
for d in differ: print("   ", d)
assert compared >= 30 and len(differ) <= compared // 10
PY

# Routes within the alert limit: plan --alert-limit-m 40 --min-availability 0.5 flies only
# cells whose availability at the route's height is at least 0.5 (every vertex of every route
# sampled back from the availability mosaic here), reports mean_availability, and refuses a
# limit the band was not mapped against.
# A and B: two cells of one stretch of air at 30 m with availability >= 0.5 (found in this
# store's band when the test was written); C starts where it is 0 at every height.
cat >"$tmp/manifest.csv" <<CSV
id,start_lat,start_lon,dest_lat,dest_lon,departure
A,40.781759,-73.953994,40.781115,-73.954525,2026-04-27T14:10:00Z
B,40.781115,-73.954525,40.781759,-73.953994,2026-04-27T14:20:00Z
C,40.78020,-73.95620,40.781759,-73.953994,2026-04-27T14:30:00Z
CSV
"$canyon" plan --store "$tmp/store" --manifest "$tmp/manifest.csv" --out "$tmp/plan" \
  --alert-limit-m 40 --min-availability 0.5 --planner proposed >"$tmp/plan.txt" 2>&1
check "metrics.csv ends with mean_availability" bash -c "head -1 '$tmp/plan/metrics.csv' | grep -q ',optimal_cost,mean_availability$'"
check "C fails: its start is outside the alert limit" grep -q "^C .*FAILED.*outside the alert limit" "$tmp/plan.txt"
check "routes fly only cells with availability >= 0.5 at their height" python3 - "$tmp" <<'PY'
import csv, json, subprocess, sys
tmp = sys.argv[1]
routes = json.load(open(tmp + "/plan/routes.geojson"))["features"]
assert len(routes) == 2, "A and B planned: %d routes" % len(routes)
checked = 0
for f in routes:
    p = f["properties"]
    assert p["mean_availability"] is not None and p["mean_availability"] >= 0.5, p
    label = "h%03dm" % round(p["height_m"])
    vrt = "%s/store/mosaics/20260427T140000Z/%s/availability.vrt" % (tmp, label)
    coords = f["geometry"]["coordinates"][1:-1]  # the take-off and landing vertices are on the ground
    pts = "\n".join("%.9f %.9f" % (c[0], c[1]) for c in coords)
    out = subprocess.run(["gdallocationinfo", "-valonly", "-wgs84", vrt], input=pts, capture_output=True, text=True).stdout.split()
    vals = [float(v) for v in out]
    assert len(vals) == len(coords) and min(vals) >= 0.5, (p["id"], min(vals))
    checked += len(vals)
print("  %d routes, %d vertices, every one at availability >= 0.5" % (len(routes), checked))
PY
"$canyon" plan --store "$tmp/store" --manifest "$tmp/manifest.csv" --out "$tmp/plan2" \
  --alert-limit-m 40 --min-availability 1 --planner proposed >"$tmp/plan2.txt" 2>&1
check "availability 1 nowhere along the way: the requests fail saying the alert limit" \
  bash -c "test \$(grep -c 'alert limit' '$tmp/plan2/metrics.csv') -gt 0 && ! grep -q '^[ABC],proposed,[0-9.]*,ok' '$tmp/plan2/metrics.csv'"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/manifest.csv" --out "$tmp/plan3" \
  --alert-limit-m 25 --planner proposed >"$tmp/plan3.txt" 2>&1
check "another limit than the map's: refused naming both" grep -q "mapped against an alert limit of 40 m, not 25 m" "$tmp/plan3.txt"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/manifest.csv" --out "$tmp/plan4" --min-availability 0.5 >"$tmp/plan4.txt" 2>&1
check "--min-availability without --alert-limit-m: exit 2" test $? -eq 2

# The report draws the availability of each layer (with the limit in the caption).
"$canyon" report --store "$tmp/store" --out "$tmp/report" >"$tmp/report.txt" 2>&1
check "report: an availability map per layer" test -s "$tmp/report/maps/h002m_availability.png" -a -s "$tmp/report/maps/h030m_availability.png"
check "report: the caption names the 40 m alert limit" grep -q "within the 40 m alert limit" "$tmp/report/index.html"

# A job without [integrity] on the same store: the bands and their variables go.
job "$tmp/plain.toml" "$tmp/store" ""
"$canyon" map "$tmp/plain.toml" --no-progress >/dev/null 2>&1
check "without [integrity] the variables table drops the integrity bands" test \
  "$(sqlite3 "$tmp/store/index.gpkg" "SELECT count(*) FROM variables WHERE name LIKE 'hpl%' OR name = 'availability'")" -eq 0
unit=$(sqlite3 "$tmp/store/index.gpkg" "SELECT path FROM rasters WHERE variable='cp' LIMIT 1")
check "and the stable mosaics and styles of the dropped bands are gone" \
  test ! -e "$tmp/store/mosaics/$slot/h002m/availability.vrt" -a ! -e "$tmp/store/mosaics/$slot/h030m/hpl_max_m.qml"
check "and the units have 9 bands" test "$(gdalinfo -json "$tmp/store/$unit" | python3 -c "import json,sys; print(len(json.load(sys.stdin)['bands']))")" -eq 9

# Bad sections, named by file and line.
job "$tmp/bad1.toml" "$tmp/s1" "[integrity]
p_hmi = 2"
"$canyon" job check "$tmp/bad1.toml" >"$tmp/bad1.txt" 2>&1
check "p_hmi out of range: exit 1, file:line and the key" \
  bash -c "test $? -ne 0 && grep -q 'bad1.toml:2[0-9]' '$tmp/bad1.txt' && grep -q 'integrity.p_hmi' '$tmp/bad1.txt'"
sed '/error_model/d' "$tmp/int.toml" >"$tmp/bad2.toml"
"$canyon" job check "$tmp/bad2.toml" >"$tmp/bad2.txt" 2>&1
check "[integrity] without an error model: refused naming error_model" \
  bash -c "test $? -ne 0 && grep -q 'error_model' '$tmp/bad2.txt'"
printf '[provenance]\nmethod = "x"\n[[bin]]\nclass = "los"\n' >"$tmp/bad-model.toml"
sed "s#$tmp/model.toml#$tmp/bad-model.toml#" "$tmp/int.toml" >"$tmp/bad3.toml"
"$canyon" job check "$tmp/bad3.toml" >"$tmp/bad3.txt" 2>&1
check "job check reads the error model: a broken one is refused naming it" \
  bash -c "test $? -ne 0 && grep -q 'bad-model.toml' '$tmp/bad3.txt'"
finish "map integrity"
