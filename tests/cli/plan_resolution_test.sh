#!/usr/bin/env bash
# The CP cost per metre is resolution invariant: the demo job mapped at 1, 2 and 4 m (heights
# 20 and 30 m, everything else as jobs/demo.toml) and the demo manifest planned by the proposed
# planner on each give the same mean distance, error and CP of the routes at each height within
# the tolerances below; the paper's per-cell cost, whose CP weight per metre doubles each time
# the cells halve, moves them further.
#
# Tolerances, and why they are not tighter: the rasters themselves change with the resolution
# (a cell is free when its centre is, so a 4 m grid closes or opens gaps of a few metres
# between buildings; CP and error are sampled at cell centres), and 8-connected routes bend in
# steps of one cell. Seen on the demo: distances within 3 % at 1 vs 2 m and 9 % at 4 m, errors
# within 6 %, mean CP within 0.12. Allowed: distance 12 %, error 12 %, CP 0.15 (absolute, CP is
# near 0 at these heights), against the 2 m run.
set -u
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
shared="$(realpath "$repo/../shared")"

for r in 1 2 4; do
  sed -e "s|^resolution_m = .*|resolution_m = $r.0|" -e "s|^heights_m = .*|heights_m = [20, 30]|" \
    -e "s|^store = .*|store = \"$tmp/store-$r\"|" -e "s|\.\./\.\./shared|$shared|g" \
    "$repo/jobs/demo.toml" >"$tmp/job-$r.toml"
  "$canyon" map "$tmp/job-$r.toml" --no-progress >"$tmp/map-$r.log" 2>&1
  check "map at $r m" test $? -eq 0
  for c in per-metre per-cell; do
    "$canyon" plan --store "$tmp/store-$r" --manifest "$repo/jobs/demo-manifest.csv" \
      --planner proposed --cp-cost "$c" --out "$tmp/plan-$c-$r" >/dev/null 2>&1
    check "plan at $r m, $c" test -f "$tmp/plan-$c-$r/comparison.csv"
  done
done

check "per-metre CP cost: the same routes' figures at 1, 2 and 4 m" python3 - "$tmp" <<'PY'
import csv, sys
d = sys.argv[1]
def figures(cost, r, h):
    row = [q for q in csv.DictReader(open(f"{d}/plan-{cost}-{r}/comparison.csv"))
           if q["basis"] == "height" and q["height_m"] == h][0]
    return int(row["n"]), float(row["mean_distance_m"]), float(row["mean_error_m"]), float(row["mean_cp"])
worst = {}
for cost in ("per-metre", "per-cell"):
    for h in ("20.0", "30.0"):
        ref = figures(cost, 2, h)
        for r in (1, 4):
            n, dist, err, cp = figures(cost, r, h)
            assert n == ref[0], (cost, h, r, n, ref)
            dev = (abs(dist / ref[1] - 1), abs(err / ref[2] - 1), abs(cp - ref[3]))
            worst[cost] = [max(a, b) for a, b in zip(worst.get(cost, (0, 0, 0)), dev)]
            print("  %s, %s m, %d m vs 2 m: distance %+.1f %%, error %+.1f %%, CP %+.3f (n %d)" %
                  (cost, h, r, 100 * (dist / ref[1] - 1), 100 * (err / ref[2] - 1), cp - ref[3], n))
m = worst["per-metre"]
assert m[0] <= 0.12 and m[1] <= 0.12 and m[2] <= 0.15, m
# The per-cell cost depends on the grid more than the per-metre cost does.
assert worst["per-cell"][0] > m[0], worst
PY

finish "plan resolution"
