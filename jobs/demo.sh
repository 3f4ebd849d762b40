#!/usr/bin/env bash
# Demo on the shared data (../shared/datasets), end to end: the map stage of jobs/demo.toml —
# the Upper East Side of Manhattan, 2026-04-27 14:00-15:00 UTC, multi-GNSS broadcast ephemeris,
# 2 m grid, 10 height layers — into a GIS tile store (COG rasters, VRT mosaics, GeoPackage
# index), then the plan stage on jobs/demo-manifest.csv (23 deliveries, 6 from one depot) with
# the proposed planner and both baselines. Re-running the map is a no-op (the store is up to date).
# Last, the HTML report of both (build/demo-report/index.html).
# Usage: jobs/demo.sh [path/to/canyon]   (run from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
job="jobs/demo.toml"
store="build/demo-store"  # output.store of jobs/demo.toml, relative to the repository

echo "== canyon job check $job"
"$canyon" job check "$job"

echo
echo "== canyon map $job"
"$canyon" map "$job"

echo
echo "== canyon store info $store"
"$canyon" store info "$store"

slot=$(ls "$store/mosaics" | sort | tail -1)
vrt="$store/mosaics/$slot/h002m/error_max_m.vrt"
echo
echo "== worst horizontal error 2 m above ground, slot $slot (gdalinfo -stats)"
gdalinfo -stats "$vrt" | grep -E "Size is|STATISTICS_(MINIMUM|MEAN|MAXIMUM)" || true

echo
echo "== one receiver 2 m above a UES street at 14:00: ray classes, reflections, fix (canyon probe)"
"$canyon" probe --buildings ../shared/datasets/city/manhattan_ues_osm.geojson \
  --nav ../shared/datasets/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz \
  --time 2026-04-27T14:00:00Z --at 40.7810,-73.9550,2 --agl --format table | tail -3

echo
echo "== canyon plan jobs/demo-manifest.csv: every planner on every height, P(h) heights, ka sweep"
"$canyon" plan --store "$store" --manifest jobs/demo-manifest.csv --out build/demo-plan --ka-sweep
python3 - build/demo-plan <<'PY'
import csv, sys
d = sys.argv[1]
comp = list(csv.DictReader(open(d + "/comparison.csv")))
pair = {(r["basis"], r["height_m"], r["planner"], r["metric"]): r for r in csv.DictReader(open(d + "/paired.csv"))}
def rel(basis, h, planner, metric):
    r = pair.get((basis, h, planner, metric))
    if not r or not r["relative_pct"]:
        return "   -"
    return "%+6.1f %% [%+.1f, %+.1f]" % (float(r["relative_pct"]), float(r["relative_low_pct"] or "nan"), float(r["relative_high_pct"] or "nan"))
print("\nTable 3 analogue, one height (30 m): all planners on the same requests; vs conventional with bootstrap 95 % intervals")
print("  (paper Table 3, one height: A* 183.6 m, 51.9 m, CP 3.79; proposed 241.4 m (+31 %), 34.0 m (-35 %), CP 2.18)")
for r in comp:
    if r["basis"] == "height" and r["height_m"] == "30.0":
        print("  %-13s n %2s  %7s m  error %6s m  CP %6s   distance %s  error %s" % (r["planner"], r["n"], r["mean_distance_m"], r["mean_error_m"], r["mean_cp"],
              rel("height", "30.0", r["planner"], "distance_m"), rel("height", "30.0", r["planner"], "mean_error_m")))
print("\nTable 4 analogue: each planner at its own argmin P(h) height (n requests, excluded)")
for r in comp:
    if r["basis"] == "chosen":
        print("  %-13s n %2s (%s excluded)  h %5s m  %7s m  error %6s m  CP %6s  P(h) %s" % (r["planner"], r["n"], r["excluded"], r["mean_height_m"], r["mean_distance_m"], r["mean_error_m"], r["mean_cp"], r["mean_p_h"]))
print("\nTable 5 analogue: the proposed planner over ka (mu 3.7), P(h) height")
for r in csv.DictReader(open(d + "/ka_sweep.csv")):
    print("  ka %s  %8s m  error %6s m  CP %6s  h %5s m" % (r["ka"], r["mean_distance_m"], r["mean_error_m"], r["mean_cp"], r["mean_height_m"]))
PY

echo
echo "== canyon report: maps with routes, P(h) tables, error along routes, receiver, sky"
"$canyon" report --store "$store" --plan build/demo-plan --out build/demo-report --no-progress

cat <<TXT

The report opens from disk (no server, no network): build/demo-report/index.html
The store is at $store:
  index.gpkg                                   GeoPackage index; layer 'tiles' is the tile grid
  mosaics/<slot>/<height>/<variable>.vrt       one mosaic per slot, height and variable
  rasters/<slot>/<height>/t<x>_<y>_<id>.tif    per-tile COGs (9 Float32 bands) + _mask.tif
  canyon.qgs                                   QGIS project: buildings, tile grid, every layer
Open in QGIS: Project > Open > $store/canyon.qgs, or Layer > Add Raster Layer > $vrt. Variables: error_max_m,
  error_mean_m, error_p50_m, error_p95_m, nofix_frac, cp, n_sats_used, hdop, ground_m, mask (bits:
  1 obstacle, 2 no fix, 4 no fix at some epochs).
Routes: build/demo-plan/routes.geojson (3D LineStrings, one per request and planner, metrics as
properties: drag it onto QGIS), build/demo-plan/metrics.csv (every request x planner x height),
comparison.csv and paired.csv (Tables 3-4 with bootstrap intervals), ka_sweep.csv (Table 5).
TXT
