#!/usr/bin/env bash
# The second demo city on a reduced grid: jobs/shibuya.toml (PLATEAU LoD1 buildings + LoD2
# bridges, ground from the building bases) over its south-west 128 x 128 m, where the ground
# rises from ~15 m to ~26 m (Dogenzaka), 2 heights, 1 slot of 2 epochs (2 tiles: the grid is
# aligned outward). Checks that the job as
# shipped is valid, that layers follow the ground (a receiver 1.5 m above an uphill street is
# a receiver, not an obstacle) and that fixed altitudes above the geoid turn the rising ground
# into obstacles.
set -u
canyon="$(realpath "$1")"
source_dir="$2"
data="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

"$canyon" job check "$source_dir/jobs/shibuya.toml" >"$tmp/check.txt" 2>&1
check "shipped job is valid" test $? -eq 0
check "job check: raised bridge decks" grep -q "buildings      5169 (3826 raised structures)" "$tmp/check.txt"
check "job check: ground from the building bases" grep -q "ground         building-bases" "$tmp/check.txt"

reduced() {  # reduced NAME HEIGHTS REFERENCE
  sed -e 's/^bbox = .*/bbox = [382140.0, 3946665.0, 382268.0, 3946793.0]/' \
      -e "s/^heights_m = .*/heights_m = $2/" \
      -e "s/^heights_reference = .*/heights_reference = \"$3\"/" \
      -e 's/^tile_size_cells = .*/tile_size_cells = 64/' \
      -e 's/^end = .*/end = "2026-04-27T20:00:00Z"/' \
      -e 's/^epochs_per_slot = .*/epochs_per_slot = 2/' \
      -e "s#\"\\.\\./\\.\\./shared/datasets#\"$data#g" \
      -e "s#^store = .*#store = \"$tmp/$1\"#" "$source_dir/jobs/shibuya.toml" >"$tmp/$1.toml"
}
reduced ground "[1.5, 30]" ground
"$canyon" map "$tmp/ground.toml" >"$tmp/map.txt" 2>"$tmp/map.err"
check "map exit 0" test $? -eq 0
check "map: every unit computed" grep -Eq "units +([0-9]+) in this run: \1 computed, 0 up to date, 0 failed" "$tmp/map.txt"
"$canyon" store verify "$tmp/ground" >"$tmp/verify.txt" 2>&1
check "store verify ok" test $? -eq 0

# Fraction of a height's cells flagged obstacle (mask bit 1), read with GDAL.
obstacles() {  # obstacles STORE HEIGHT_LABEL
  local f
  f=$(ls "$1"/rasters/*/"$2"/*_mask.tif | head -1)
  gdal_translate -q -of XYZ "$f" /vsistdout/ | awk '{n++; if ($3 % 2 == 1) o++} END {printf "%.3f\n", o / n}'
}
g15=$(obstacles "$tmp/ground" h001.50m)
g30=$(obstacles "$tmp/ground" h030m)
echo "obstacle fraction above the ground: 1.5 m $g15, 30 m $g30"
# 1.5 m above the ground the obstacles are the footprints (about half this dense block is
# built), not the uphill streets; at 30 m only the taller buildings remain.
check "1.5 m above the ground: obstacles are buildings only" awk "BEGIN {exit !($g15 > 0.2 && $g15 < 0.75)}"
check "30 m above the ground: fewer obstacles" awk "BEGIN {exit !($g30 < $g15)}"

# The same area at a fixed 17.5 m above the geoid (PLATEAU heights are orthometric): the ground
# here lies at ~15-26 m, so everything uphill of 17.5 m is an obstacle.
reduced geoid "[17.5]" geoid
"$canyon" map "$tmp/geoid.toml" >/dev/null 2>"$tmp/geoid.err"
check "fixed-altitude map exit 0" test $? -eq 0
f17=$(obstacles "$tmp/geoid" h017.50m)
echo "obstacle fraction at 17.5 m above the geoid: $f17"
check "fixed altitude: the rising ground is an obstacle" awk "BEGIN {exit !($f17 > $g15 + 0.15)}"

# Points at walls: a probe point 1 m inside the largest PLATEAU building (inward from the middle
# of its longest wall) is moved out with a warning naming it; 3.5 m inside (beyond the default
# 3 m) it is refused, naming the building and the distance to its wall.
ogr2ogr -f CSV -lco GEOMETRY=AS_WKT -t_srs EPSG:4326 -select id "$tmp/lod1.csv" \
  "$data/city/shibuya_plateau_lod1.gpkg" 2>/dev/null
read -r bid in1 in35 < <(python3 - "$tmp/lod1.csv" <<'PY'
import csv, math, re, sys
csv.field_size_limit(10**9)
best = None
for r in csv.DictReader(open(sys.argv[1])):
    ring = [tuple(map(float, p)) for p in re.findall(r"(-?[\d.]+) (-?[\d.]+)(?: -?[\d.]+)?", r["WKT"].split("),")[0])]
    lat0 = ring[0][1]
    kx, ky = 111320 * math.cos(math.radians(lat0)), 110574  # metres per degree here
    xy = [((x - ring[0][0]) * kx, (y - lat0) * ky) for x, y in ring]
    area = 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(xy, xy[1:]))
    if best is None or abs(area) > abs(best[0]):
        best = (area, r["id"], ring, xy, kx, ky)
area, bid, ring, xy, kx, ky = best
edges = [(math.dist(a, b), k) for k, (a, b) in enumerate(zip(xy, xy[1:]))]
_, k = max(edges)
(ax, ay), (bx, by) = xy[k], xy[k + 1]
L = math.hypot(bx - ax, by - ay)
nx, ny = -(by - ay) / L, (bx - ax) / L        # left normal: inward for a counter-clockwise ring
if area < 0: nx, ny = -nx, -ny
mx, my = (ax + bx) / 2, (ay + by) / 2
def at(d):
    x, y = mx + d * nx, my + d * ny
    return f"{y / ky + ring[0][1]:.8f},{x / kx + ring[0][0]:.8f},1.5"
print(bid, at(1.0), at(3.5))
PY
)
probe=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
       --time 2026-04-27T20:00:00Z --agl --format json)
"$canyon" probe "${probe[@]}" --at "$in1" >"$tmp/snap.json" 2>"$tmp/snap.err"
check "probe 1 m inside: exit 0" test $? -eq 0
check "probe 1 m inside: warning names the building" grep -q "inside building $bid: moved" "$tmp/snap.err"
check "probe 1 m inside: snapped_m in the JSON" python3 -c "
import json; r = json.load(open('$tmp/snap.json'))['receiver']
assert 1.2 <= r['snapped_m'] <= 1.35 and r['snapped_from'] == '$bid', r
assert abs(r['h_agl'] - 1.5) < 1e-6 and abs(r['ground_h'] - (r['h'] - 1.5)) < 1e-6, r"
"$canyon" probe "${probe[@]}" --at "$in35" >/dev/null 2>"$tmp/refuse.err"
check "probe 3.5 m inside: exit 1" test $? -eq 1
check "probe 3.5 m inside: names the building and its wall" grep -q "inside a building ($bid) at that height, 3\.[45][0-9] m from its wall" "$tmp/refuse.err"

finish shibuya
