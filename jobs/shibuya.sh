#!/usr/bin/env bash
# Second demo city, end to end: jobs/shibuya.toml — Shibuya Station, Tokyo, on Japan's PLATEAU
# 3D city model (LoD1 buildings + LoD2 bridges and viaducts), ground from the buildings' base
# vertices (~22 m of relief), 2026-04-27 19:00-22:00 UTC (3 slots), 2 m grid, 10 layers above
# the local ground — then 8 deliveries from the Hachiko square (jobs/shibuya-manifest.csv) with
# the proposed planner and both baselines. About 4-5 minutes on 2 cores (docs/benchmarks.md).
# Usage: jobs/shibuya.sh [path/to/canyon]   (run from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
job="jobs/shibuya.toml"
store="build/shibuya-store"  # output.store of jobs/shibuya.toml, relative to the repository

echo "== canyon city info: the PLATEAU model on its ground"
"$canyon" city info ../shared/datasets/city/shibuya_plateau_lod1.gpkg \
  ../shared/datasets/city/shibuya_plateau_bridges.gpkg | sed -n '1,8p'

echo
echo "== canyon job check $job"
"$canyon" job check "$job"

echo
echo "== canyon map $job"
"$canyon" map "$job"

echo
echo "== one receiver 1.5 m above the Hachiko square (the deliveries' depot), 20:00 UTC"
"$canyon" probe --buildings ../shared/datasets/city/shibuya_plateau_lod1.gpkg \
  ../shared/datasets/city/shibuya_plateau_bridges.gpkg \
  --nav ../shared/datasets/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz \
  --time 2026-04-27T20:00:00Z --at 35.659052,139.700623,1.5 --agl --format table | tail -3

echo
echo "== canyon plan jobs/shibuya-manifest.csv"
"$canyon" plan --store "$store" --manifest jobs/shibuya-manifest.csv --out build/shibuya-plan
