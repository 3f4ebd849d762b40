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
echo "== canyon plan jobs/demo-manifest.csv: chosen height, distance d(h), mean error, mean CP, P(h)"
"$canyon" plan --store "$store" --manifest jobs/demo-manifest.csv --out build/demo-plan
python3 - build/demo-plan/metrics.csv <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["chosen"] == "1"]
print("\nmean over requests (chosen height)   distance   error    CP   (paper Table 3)")
paper = {"conventional": "183.6 m, 51.9 m, 3.79", "proposed": "241.4 m, 34.0 m, 2.18", "potential": "-"}
for p in ("conventional", "proposed", "potential"):
    sel = [r for r in rows if r["planner"] == p]
    if sel:
        m = lambda k: sum(float(r[k]) for r in sel) / len(sel)
        print("  %-13s %2d requests       %6.1f m  %5.1f m  %5.2f   %s" % (p, len(sel), m("distance_m"), m("mean_error_m"), m("mean_cp"), paper[p]))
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
properties: drag it onto QGIS) and build/demo-plan/metrics.csv (every request x planner x height).
TXT
