#!/usr/bin/env bash
# Demo job on the shared data (../shared/datasets): where every GNSS satellite is over the
# Upper East Side of Manhattan on 2026-04-27 at 14:00 UTC, from the multi-GNSS broadcast
# ephemeris; what an almanac predicts for GPS at the same place days ahead; and what a receiver
# 2 m above a street there sees (blocked, reflected, multipath) and how far its fix is off.
# (The full map + plan demo replaces this once the map and planner stages exist.)
# Usage: jobs/demo.sh [path/to/canyon]   (run from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
data="../shared/datasets/gnss"
out="${CANYON_DEMO_OUT:-build/demo}"
mkdir -p "$out"

echo "== canyon sky: multi-GNSS broadcast ephemeris, Manhattan UES, 10 deg mask"
"$canyon" sky --nav "$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" \
  --time 2026-04-27T14:00:00Z --at 40.7736,-73.9566,30 --mask 10 --format table 2>"$out/sky.log"
"$canyon" sky --nav "$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" \
  --time 2026-04-27T14:00:00Z --at 40.7736,-73.9566,30 --mask 10 --format csv \
  >"$out/sky_2026-04-27T14.csv" 2>/dev/null
echo "(satellites without a usable orbit: see $out/sky.log)"

echo
echo "== canyon sky: GPS from the YUMA almanac (week 2180), 3 days after its toa"
"$canyon" sky --nav "$data/almanac.yuma.week0132.147456.txt" \
  --time 2021-10-21T12:00:00Z --at 40.7736,-73.9566,30 --mask 10 --format table 2>/dev/null

echo
echo "== canyon probe: 2 m above a UES street (Manhattan OSM model): ray classes, reflections, fix"
"$canyon" probe --buildings ../shared/datasets/city/manhattan_ues_osm.geojson \
  --nav "$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --time 2026-04-27T14:00:00Z \
  --at 40.7810,-73.9550,2 --agl --format table
"$canyon" probe --buildings ../shared/datasets/city/manhattan_ues_osm.geojson \
  --nav "$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --time 2026-04-27T14:00:00Z \
  --at 40.7810,-73.9550,2 --agl --format json >"$out/probe_street.json"

echo
echo "demo outputs in $out/"
