#!/usr/bin/env bash
# Plan-stage benchmark: 1,000 delivery requests x 10 height layers x 3 planners over a store
# (default: the demo store, 2 m; pass a 1 m store to get 0.79 M-cell layers), once with random
# start/destination pairs and once with every start at one of 5 depots (shortest-path trees vs
# a search per request, in the same run). Also `canyon gridbench` on the shared Moving AI maps.
# Usage: bench/plan_bench.sh [build/release/canyon] [STORE] [RESOLUTION_M]   (from the repository
# root). A missing STORE is mapped first from jobs/demo.toml, at RESOLUTION_M when given (0.88 m
# gives 1066 x 959 = 1.02 M cells per layer, the issue's "1 M-cell layer set").
set -euo pipefail
canyon="${1:-build/release/canyon}"
store="${2:-build/demo-store}"
resolution="${3:-}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp" jobs/.bench-plan.toml' EXIT
if [ ! -f "$store/index.gpkg" ]; then
  job=jobs/demo.toml
  if [ -n "$resolution" ]; then
    sed "s/^resolution_m = .*/resolution_m = $resolution/" jobs/demo.toml >jobs/.bench-plan.toml
    job=jobs/.bench-plan.toml
  fi
  "$canyon" map "$job" --store "$store" --no-progress >/dev/null
fi
mask=$(ls "$store"/mosaics/*/h002m/mask.vrt | head -1)
python3 - "$mask" "$tmp" <<'PY'
import math, random, subprocess, sys
mask, tmp = sys.argv[1], sys.argv[2]
random.seed(5)
cands = [(random.uniform(40.7750, 40.7815), random.uniform(-73.9595, -73.9495)) for _ in range(4000)]
out = subprocess.run(["gdallocationinfo", "-valonly", "-wgs84", mask],
                     input="\n".join(f"{lon} {lat}" for lat, lon in cands),
                     capture_output=True, text=True).stdout.split("\n")
free = [c for c, v in zip(cands, out) if v.strip() == "0"]
pairs = []
while len(pairs) < 1000:
    a, b = random.choice(free), random.choice(free)
    if 200 < math.hypot((a[0] - b[0]) * 111320, (a[1] - b[1]) * 84300) < 900:
        pairs.append((a, b))
depots = [p[0] for p in pairs[:5]]
for name, rows in (("random", pairs), ("depots", [(depots[j % 5], p[1]) for j, p in enumerate(pairs)])):
    with open(f"{tmp}/{name}.csv", "w") as f:
        f.write("id,start_lat,start_lon,dest_lat,dest_lon,departure\n")
        for j, (a, b) in enumerate(rows):
            f.write(f"Q{j:04d},{a[0]:.6f},{a[1]:.6f},{b[0]:.6f},{b[1]:.6f},2026-04-27T14:30:00Z\n")
PY
echo "machine: $(nproc) cores; store $store"
t() {  # t LABEL ARGS...
  local label="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$canyon" plan --store "$store" "$@" --out "$tmp/out" >/dev/null 2>"$tmp/err" || true
  t1=$(date +%s.%N)
  printf '%-44s %6.1f s  (%s)\n' "$label" "$(echo "$t1 - $t0" | bc)" "$(tail -1 "$tmp/err")"
}
t "random 1000, all planners" --manifest "$tmp/random.csv"
t "random 1000, proposed only" --manifest "$tmp/random.csv" --planner proposed
t "depots 1000, all planners, trees (default)" --manifest "$tmp/depots.csv"
t "depots 1000, all planners, no trees" --manifest "$tmp/depots.csv" --shared-tree-min 0
data=../shared/datasets/grids
for m in Boston_0_256 Boston_0_512 Paris_1_256; do
  "$canyon" gridbench --map "$data/$m.map" --scen "$data/$m.map.scen" --format csv 2>&1 >/dev/null | sed "s/^/$m: /"
done
