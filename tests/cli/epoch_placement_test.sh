#!/usr/bin/env bash
# time.epoch_placement end to end (Issue 41): a small cut of the demo job, 2 m layer, 8 epochs
# a slot placed at their steps' middles. `job check` reports them; the store's error_p95_m and
# error_p50_m at free cells equal the percentiles of the probe's fixes at the eight mid-step
# instants (14:03:45, 14:11:15, ... 14:56:15) under Hyndman-Fan type 5, computed here
# independently; and type 7 (the `start` placement's rule) would not have matched, so the test
# sees which rule the map used. A stratified job traces instants inside their steps, the same
# on a second run (the store's no-op re-run computes nothing).
# Tolerances as in probe_equals_map_test.sh (the map sees the satellites from the area's centre,
# stores float32, `sample` prints 4 decimals): 1e-3 relative + 5 mm; a point at the edge of a
# shadow or reflection region can still flip one ray between the two (as validate_store_test.sh
# allows), so up to 10 % of the values may differ, each printed.
set -u
canyon="$(realpath "$1")" data="$(realpath "$2")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

job() {  # job PLACEMENT FILE
  cat >"$2" <<TOML
[job]
name = "placement-$1"
[area]
bbox = [-73.9560, 40.7770, -73.9536, 40.7788]
crs = "EPSG:4326"
working_crs = "EPSG:32618"
[grid]
resolution_m = 2.0
tile_size_cells = 128
heights_m = [2]
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T15:00:00Z"
slot_minutes = 60
epochs_per_slot = 8
epoch_placement = "$1"
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
height_attribute = "height"
[navigation]
files = ["$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"]
[receiver]
mask_deg = 10.0
[output]
store = "$tmp/store-$1"
TOML
}
job centred "$tmp/centred.toml"
"$canyon" job check "$tmp/centred.toml" >"$tmp/check.txt" 2>&1
check "job check names 8 centred epochs" grep -q "8 epochs each (epoch_placement centred)" "$tmp/check.txt"
"$canyon" map "$tmp/centred.toml" --no-progress >"$tmp/map.log" 2>&1
check "centred map exit 0" test $? -eq 0

# Free cells spread over the layer (a fix at every epoch: mask 0), as lat/lon.
/usr/bin/python3 - "$tmp/store-centred/mosaics/20260427T140000Z/h002m" >"$tmp/cells.csv" <<'PY'
import sys
from osgeo import gdal, osr
gdal.UseExceptions()
ds = gdal.Open(sys.argv[1] + "/mask.vrt")
mask = ds.GetRasterBand(1).ReadAsArray()
g = ds.GetGeoTransform()
ll = osr.SpatialReference()
ll.ImportFromEPSG(4326)
ll.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
to_ll = osr.CoordinateTransformation(ds.GetSpatialRef(), ll)
print("id,height,lat,lon")
rows, cols = mask.shape
k = 0
for i in range(0, rows * cols, 211):
    r, c = divmod(i, cols)
    if mask[r, c] != 0:
        continue
    lon, lat, _ = to_ll.TransformPoint(g[0] + (c + 0.5) * g[1], g[3] + (r + 0.5) * g[5])
    print("c%d_%d,2,%.7f,%.7f" % (c, r, lat, lon))
    k += 1
    if k == 10:
        break
PY
n=$(($(wc -l <"$tmp/cells.csv") - 1))
check "cells to compare: $n" test "$n" -ge 6

times="14:03:45 14:11:15 14:18:45 14:26:15 14:33:45 14:41:15 14:48:45 14:56:15"
probe_demo_cells "$canyon" "$data" "$tmp/cells.csv" "$tmp" "$times"
check "every probe ran" test ! -s "$tmp/probe.err"
"$canyon" sample --store "$tmp/store-centred" --points "$tmp/cells.csv" \
  --slot 2026-04-27T14:00:00Z >"$tmp/sample.csv"
check "store percentiles are the probe's under type 5, not type 7" python3 - "$tmp" <<'PY'
import csv, glob, json, sys
tmp = sys.argv[1]
sample = {(r["id"], r["variable"]): float(r["value"]) for r in csv.DictReader(open(tmp + "/sample.csv"))}
def pct(v, q, rule):
    v = sorted(v)
    n = len(v)
    h = q * (n - 1) if rule == 7 else min(max(q * n - 0.5, 0.0), n - 1.0)
    lo = int(h)
    hi = min(lo + 1, n - 1)
    return v[lo] + (h - lo) * (v[hi] - v[lo])
close = lambda a, b: abs(a - b) <= 1e-3 * abs(b) + 0.005
compared = type7_off = 0
differ = []
for c in csv.DictReader(open(tmp + "/cells.csv")):
    err = []
    for f in sorted(glob.glob("%s/p_%s_*.json" % (tmp, c["id"]))):
        fx = json.load(open(f))["fix"]
        assert fx["status"] == "ok", (c["id"], f)
        err.append(fx["error_h_with_floor_m"])
    assert len(err) == 8, (c["id"], len(err))
    for v, q in (("error_p95_m", 0.95), ("error_p50_m", 0.5)):
        got = sample[(c["id"], v)]
        if not close(got, pct(err, q, 5)):
            differ.append((c["id"], v, got, round(pct(err, q, 5), 4)))
        compared += 1
    type7_off += not close(sample[(c["id"], "error_p95_m")], pct(err, 0.95, 7))
for d in differ:
    print("  differs (a ray at a region edge):", d)
print("  %d of %d values equal type 5; p95 of %d cells would differ under type 7"
      % (compared - len(differ), compared, type7_off))
assert compared >= 12 and len(differ) <= 0.1 * compared, differ
assert type7_off >= 2
PY

# Stratified: instants inside their steps, the same ones on a re-run (nothing recomputed).
job stratified "$tmp/stratified.toml"
"$canyon" map "$tmp/stratified.toml" --no-progress >"$tmp/s1.log" 2>&1
check "stratified map exit 0" test $? -eq 0
"$canyon" map "$tmp/stratified.toml" --no-progress >"$tmp/s2.log" 2>&1
check "stratified re-run computes nothing" grep -qE "^units .*: 0 computed" "$tmp/s2.log"
finish "epoch placement"
