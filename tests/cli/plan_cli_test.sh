#!/usr/bin/env bash
# End-to-end checks of `canyon plan` on the demo store (the fixture.demo test builds it):
# the demo manifest plans with all three planners and the proposed planner beats conventional
# A* on mean error and CP for a longer distance (the paper's Table 3); broken manifest rows fail
# alone; output columns; `canyon gridbench` CSV.
set -u
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
fixture="$(realpath "$3")"
data="$repo/../shared/datasets"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

# The fixture's store, read only here (every output goes to $tmp).
ln -s "$fixture/store" "$tmp/store"
check "demo store present" test -f "$tmp/store/index.gpkg"

"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/out" \
  >"$tmp/summary.txt" 2>"$tmp/plan.err"
check "demo manifest: exit 0" test $? -eq 0
check "metrics.csv columns" test "$(head -1 "$tmp/out/metrics.csv")" = \
  "id,planner,height_m,status,distance_m,horizontal_m,mean_error_m,max_error_m,mean_cp,p_h,chosen,expanded,reason"
check "one summary line per request" test "$(wc -l <"$tmp/summary.txt")" -eq "$(($(wc -l <"$repo/jobs/demo-manifest.csv") - 1))"
check "proposed vs conventional on >= 20 requests (paper Table 3)" python3 - "$tmp/out" <<'PY'
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1] + "/metrics.csv")) if r["chosen"] == "1"]
by = {}
for r in rows:
    by.setdefault(r["planner"], []).append(r)
mean = lambda p, k: sum(float(r[k]) for r in by[p]) / len(by[p])
n = len(by["proposed"])
assert n >= 20 and len(by["conventional"]) == n, n
fig = {p: (mean(p, "distance_m"), mean(p, "mean_error_m"), mean(p, "mean_cp")) for p in ("proposed", "conventional")}
print("  %d requests; conventional A*: %.1f m, error %.1f m, CP %.2f; proposed: %.1f m, error %.1f m, CP %.2f"
      % (n, *fig["conventional"], *fig["proposed"]))
print("  (paper Table 3: A* 183.6 m, 51.9 m, 3.79; proposed 241.4 m, 34.0 m, 2.18)")
assert fig["proposed"][1] < fig["conventional"][1]
assert fig["proposed"][2] < fig["conventional"][2]
assert fig["proposed"][0] > fig["conventional"][0]
gj = json.load(open(sys.argv[1] + "/routes.geojson"))
assert gj["type"] == "FeatureCollection" and len(gj["features"]) >= 2 * n
f = gj["features"][0]
assert f["geometry"]["type"] == "LineString" and len(f["geometry"]["coordinates"][0]) == 3
assert f["geometry"]["coordinates"][0][2] == 0 and f["geometry"]["coordinates"][1][2] == f["properties"]["height_m"]
PY

# Broken rows: bad coordinates, unknown date, missing column, start inside a building.
cat >"$tmp/bad.csv" <<CSV
id,start_lat,start_lon,dest_lat,dest_lon,departure
ok1,$(sed -n 2p "$repo/jobs/demo-manifest.csv" | cut -d, -f2-)
badlat,95.5,-73.9583,40.7778,-73.9589,2026-04-27T14:00:00Z
nodate,40.780642,-73.958383,40.777774,-73.95892,2026-06-01T14:00:00Z
short,40.780642,-73.958383,40.777774
inbuilding,40.778222,-73.954975,40.777774,-73.95892,2026-04-27T14:00:00Z
CSV
"$canyon" plan --store "$tmp/store" --manifest "$tmp/bad.csv" --out "$tmp/bad" >"$tmp/bad.txt" 2>&1
check "broken rows: exit 1" test $? -eq 1
check "good row planned" grep -q "^ok1 .*proposed" "$tmp/bad.txt"
check "bad latitude fails with a reason" grep -q "badlat .*FAILED .*bad.csv:3: start_lat 95.5 is outside" "$tmp/bad.txt"
check "unknown date fails with a reason" grep -q "nodate .*FAILED .*no published slot contains 2026-06-01T14:00:00Z" "$tmp/bad.txt"
check "missing column fails with a reason" grep -q "short .*FAILED .*bad.csv:5: row has 4 columns" "$tmp/bad.txt"
check "start in a building fails with a reason" grep -q "inbuilding .*FAILED .*start is inside a building" "$tmp/bad.txt"
check "start in a building: how far the nearest free cell is" grep -q "inbuilding .*FAILED .*the start is inside a building, 3\.[0-9] m from the nearest free cell (--snap-m 3\.0)" "$tmp/bad.txt"
# With a wider snapping tolerance that start moves out of the building, with a warning, and the
# route starts at the moved point (routes.geojson: start_snapped_m).
grep -E "^(id|inbuilding)," "$tmp/bad.csv" >"$tmp/snap.csv"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/snap.csv" --snap-m 5 --planner proposed \
  --out "$tmp/snap" >"$tmp/snap.txt" 2>&1
check "snapped start: exit 0" test $? -eq 0
check "snapped start: warning with the shift" grep -q "snap.csv:2 (inbuilding): the start is in a building cell of the ground layer: moved 3\.[0-9][0-9] m" "$tmp/snap.txt"
check "snapped start: routes.geojson says so" python3 -c "
import json; f = json.load(open('$tmp/snap/routes.geojson'))['features'][0]['properties']
assert 3.0 < f['start_snapped_m'] <= 5 and f['dest_snapped_m'] == 0, f"
check "broken rows are in metrics.csv too" test "$(grep -c ',failed,' "$tmp/bad/metrics.csv")" -ge 4
printf 'id,start_lat\n' >"$tmp/header.csv"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/header.csv" >"$tmp/h.txt" 2>&1
check "bad header: exit 1 and says which column" grep -q "header.csv:1: the header has no 'start_lon' column" "$tmp/h.txt"

# GeoJSON manifest: a LineString and a MultiPoint request plan; a Point feature and one without
# a departure fail alone.
python3 - "$tmp/m.geojson" <<'PY'
import json, sys
a, b, c = [-73.958383, 40.780642], [-73.95892, 40.777774], [-73.95445, 40.776534]
t = "2026-04-27T14:10:00Z"
feats = [
    {"type": "Feature", "properties": {"id": "g1", "departure": t}, "geometry": {"type": "LineString", "coordinates": [a, b]}},
    {"type": "Feature", "properties": {"id": "g2", "departure": t, "ka": 0.5}, "geometry": {"type": "MultiPoint", "coordinates": [a, c]}},
    {"type": "Feature", "properties": {"id": "g3", "departure": t}, "geometry": {"type": "Point", "coordinates": a}},
    {"type": "Feature", "properties": {"id": "g4"}, "geometry": {"type": "LineString", "coordinates": [a, b]}},
]
json.dump({"type": "FeatureCollection", "features": feats}, open(sys.argv[1], "w"))
PY
"$canyon" plan --store "$tmp/store" --manifest "$tmp/m.geojson" --out "$tmp/gj" >"$tmp/gj.txt" 2>&1
check "GeoJSON manifest: exit 1 (two bad features)" test $? -eq 1
check "GeoJSON LineString and MultiPoint requests planned" test "$(grep -cE '^g[12] .*proposed' "$tmp/gj.txt")" -eq 2
check "GeoJSON Point feature fails with its number" grep -q "g3 .*FAILED .*feature 3 (g3): geometry must be a LineString or a MultiPoint" "$tmp/gj.txt"
check "GeoJSON feature without departure fails" grep -q "g4 .*FAILED .*no 'departure' property" "$tmp/gj.txt"

# canyon sample against gdallocationinfo (an independent GDAL tool) on the same mosaics.
printf 'id,lat,lon\np1,40.780642,-73.958383\np2,40.776534,-73.95445\nbldg,40.778222,-73.954975\nfar,40.70,-73.90\n' >"$tmp/pts.csv"
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" >"$tmp/sample.csv"
check "sample: exit 0" test $? -eq 0
check "sample columns" test "$(head -1 "$tmp/sample.csv")" = "id,lat,lon,slot,height_m,variable,value,status"
check "sample: 4 points x 10 heights x 10 variables" test "$(($(wc -l <"$tmp/sample.csv") - 1))" -eq 400
check "sample: the ground under a point (flat demo ground)" grep -q "^p1,.*,2,ground_m,0.0000,ok" "$tmp/sample.csv"
check "sample equals gdallocationinfo at every height" python3 - "$tmp/sample.csv" "$tmp/store" <<'PY'
import csv, glob, subprocess, sys
rows = list(csv.DictReader(open(sys.argv[1])))
checked = 0
for r in rows:
    if r["id"] not in ("p1", "p2") or r["variable"] not in ("error_max_m", "error_p95_m", "cp", "nofix_frac"):
        continue
    h = float(r["height_m"])
    label = "h%03dm" % int(h)
    vrt = glob.glob(f"{sys.argv[2]}/mosaics/{r['slot']}/{label}/{r['variable']}.vrt")[0]
    v = subprocess.run(["gdallocationinfo", "-valonly", "-wgs84", vrt, r["lon"], r["lat"]],
                       capture_output=True, text=True).stdout.strip()
    if r["status"] == "ok":
        assert abs(float(v) - float(r["value"])) < 1e-3, (r, v)
    else:
        assert r["status"] == "nodata" and float(v) == -9999, (r, v)
    checked += 1
assert checked == 80, checked  # 2 points x 10 heights x 4 variables
PY
check "sample: a point in a building is nodata, its mask says obstacle" \
  grep -q "^bldg,.*,2,mask,1.0000,ok" "$tmp/sample.csv"
check "sample: a point outside the store says so" grep -q "^far,.*,2,error_max_m,,outside" "$tmp/sample.csv"
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --height 30 --slot 2026-04-27T14:45:00Z \
  --format json >"$tmp/sample.json"
check "sample json, one height, one slot" python3 -c "
import json, sys
d = json.load(open('$tmp/sample.json'))
assert len(d) == 40 and all(r['height_m'] == 30 for r in d), len(d)
assert all(r['snapped_m'] == 0 for r in d)
"
# The point in a building is 3.7 m from a free cell: beyond the default --snap-m 3 it is
# sampled where it is (above); within --snap-m 5 it is sampled at that free cell, with a warning.
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --height 2 --snap-m 5 \
  --format json >"$tmp/snap.json" 2>"$tmp/snap.err"
check "sample --snap-m 5: warning names the point" grep -q "point bldg is in a building cell at 2 m: read 3\.[0-9][0-9] m away" "$tmp/snap.err"
check "sample --snap-m 5: sampled outside the building" python3 -c "
import json
d = [r for r in json.load(open('$tmp/snap.json')) if r['id'] == 'bldg']
mask = [r for r in d if r['variable'] == 'mask'][0]
assert int(mask['value']) & 1 == 0 and 3 < mask['snapped_m'] <= 5, mask
"
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --slot 2026-06-01T00:00:00Z >/dev/null 2>&1
check "sample: no published slot at that time: exit 1" test $? -eq 1
printf 'id,lat,lon\np,40.78x,-73.95\n' >"$tmp/badpts.csv"
"$canyon" sample --store "$tmp/store" --points "$tmp/badpts.csv" >/dev/null 2>"$tmp/badpts.err"
check "sample: trailing garbage in a coordinate is refused with file:line" \
  grep -q "badpts.csv:2: bad coordinates" "$tmp/badpts.err"

# Departure windows (ISO 8601 START/END): every published slot in the window is tried.
d01=$(sed -n 2p "$repo/jobs/demo-manifest.csv" | cut -d, -f2-5)
cat >"$tmp/window.csv" <<CSV
id,start_lat,start_lon,dest_lat,dest_lon,departure
win,$d01,2026-04-27T13:00:00Z/2026-04-27T16:00:00Z
nowin,$d01,2026-06-01T00:00:00Z/2026-06-01T02:00:00Z
backwards,$d01,2026-04-27T16:00:00Z/2026-04-27T13:00:00Z
CSV
"$canyon" plan --store "$tmp/store" --manifest "$tmp/window.csv" --out "$tmp/window" --planner proposed \
  >"$tmp/window.txt" 2>&1
check "window: exit 1 (two rows fail)" test $? -eq 1
check "window: departures.csv lists the one slot in the window, chosen" \
  grep -q "^win,2026-04-27T13:00:00Z/2026-04-27T16:00:00Z,20260427T140000Z,2026-04-27T14:00:00Z,ok,proposed,.*,1$" "$tmp/window/departures.csv"
check "window: no slot in the window fails with a reason" grep -q "nowin .*FAILED .*no published slot overlaps the departure window" "$tmp/window.txt"
check "window: a backwards window fails with a reason" grep -q "backwards .*FAILED .*does not end after it starts" "$tmp/window.txt"
check "window: the planned request equals a fixed departure in that slot" python3 - "$tmp/window/metrics.csv" "$tmp/out/metrics.csv" <<'PY'
import csv, sys
win = [r for r in csv.DictReader(open(sys.argv[1])) if r["id"] == "win"]
fixed = [r for r in csv.DictReader(open(sys.argv[2])) if r["id"] == "D01" and r["planner"] == "proposed"]
assert len(win) == len(fixed) == 10
for a, b in zip(win, fixed):
    assert (a["height_m"], a["p_h"], a["chosen"]) == (b["height_m"], b["p_h"], b["chosen"]), (a, b)
PY

# --3d: the proposed cost over the layer stack; never costlier than the 2D + height choice.
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/3d" \
  --planner proposed --3d >/dev/null 2>&1
check "--3d: exit 0" test $? -eq 0
check "--3d: cost_3d <= cost_2d on every request; routes climb and descend between layers" \
  python3 - "$tmp/3d" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/compare3d.csv")))
assert len(rows) == 23, len(rows)
better = sum(float(r["cost_3d"]) < float(r["cost_2d"]) - 1e-6 for r in rows)
for r in rows:
    assert float(r["cost_3d"]) <= float(r["cost_2d"]) + 1e-6, r  # 3 decimals written
mean = lambda k: sum(float(r[k]) for r in rows) / len(rows)
print("  cost 3D %.1f vs 2D + height %.1f (3D cheaper on %d/23); P(h) %.3f vs %.3f; mean CP %.3f vs %.3f"
      % (mean("cost_3d"), mean("cost_2d"), better, mean("p_h_3d"), mean("p_h_2d"), mean("mean_cp_3d"), mean("mean_cp_2d")))
feats = [f for f in json.load(open(sys.argv[1] + "/routes.geojson"))["features"] if f["properties"]["planner"] == "proposed-3d"]
assert len(feats) == 23
c = feats[0]["geometry"]["coordinates"]
assert c[0][2] == 0 and c[-1][2] == 0
vertical = sum(1 for a, b in zip(c, c[1:]) if a[:2] == b[:2] and a[2] != b[2])
assert vertical >= 2, vertical  # at least a climb and a descent inside the stack
PY

# --smooth: any-angle routes with rounded corners, checked against the store's obstacle mask.
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/smooth" \
  --smooth >/dev/null 2>&1
check "--smooth: exit 0" test $? -eq 0
check "--smooth: metrics.csv unchanged by smoothing (height choice is on grid routes)" \
  cmp -s "$tmp/out/metrics.csv" "$tmp/smooth/metrics.csv"
check "--smooth: >= 20 requests with fewer turns and a lower max heading change, cost never higher" \
  python3 - "$tmp/smooth/smoothing.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for planner in ("proposed", "conventional", "potential"):
    r = [x for x in rows if x["planner"] == planner]
    better = [x for x in r if int(x["turns_smooth"]) < int(x["turns_grid"])
              and float(x["max_turn_deg_smooth"]) < float(x["max_turn_deg_grid"])]
    mean = lambda k: sum(float(x[k]) for x in r) / len(r)
    print("  %-12s %2d/%d better; turns %.1f -> %.1f, max turn %.1f -> %.1f deg, cost %.1f -> %.1f"
          % (planner, len(better), len(r), mean("turns_grid"), mean("turns_smooth"),
             mean("max_turn_deg_grid"), mean("max_turn_deg_smooth"), mean("cost_grid"), mean("cost_smooth")))
    assert len(r) == 23, len(r)
    # Cost under the per-metre integral, both ways; 1e-9 relative = summation order.
    assert all(float(x["cost_smooth"]) <= float(x["cost_grid"]) * (1 + 1e-9) + 1e-9 for x in r)
    if planner == "proposed":
        assert len(better) >= 20, len(better)
PY
check "--smooth: no smoothed segment enters an obstacle cell (routes rasterised on the mask)" \
  python3 - "$tmp/smooth/routes.geojson" "$tmp/store" "$tmp" <<'PY'
import json, math, subprocess, sys
routes = json.load(open(sys.argv[1]))["features"]
store = sys.argv[2]
slot = routes[0]["properties"]["slot"]
masks, checked = {}, 0
def mask(h):
    if h not in masks:
        vrt = "%s/mosaics/%s/h%03dm/mask.vrt" % (store, slot, round(h))
        info = json.loads(subprocess.check_output(["gdalinfo", "-json", vrt]))
        gt = info["geoTransform"]
        raw = "%s/mask_%03d.bin" % (sys.argv[3], round(h))
        subprocess.check_call(["gdal_translate", "-q", "-of", "ENVI", "-ot", "Byte", vrt, raw])
        w, hgt = info["size"]
        data = open(raw, "rb").read()
        grid = [data[r * w:(r + 1) * w] for r in range(hgt)]
        masks[h] = (gt, grid, info["coordinateSystem"]["wkt"])
    return masks[h]
def touched(a, b, inset):
    # Squares the segment a-b enters by more than `inset` cells (Liang-Barsky clipping).
    out = set()
    for cy in range(math.floor(min(a[1], b[1])) - 1, math.floor(max(a[1], b[1])) + 2):
        for cx in range(math.floor(min(a[0], b[0])) - 1, math.floor(max(a[0], b[0])) + 2):
            t0, t1 = 0.0, 1.0
            for k, (lo, hi) in enumerate(((cx + inset, cx + 1 - inset), (cy + inset, cy + 1 - inset))):
                d = b[k] - a[k]
                if d == 0:
                    if not lo <= a[k] <= hi: t0, t1 = 1, 0
                    continue
                ta, tb = sorted(((lo - a[k]) / d, (hi - a[k]) / d))
                t0, t1 = max(t0, ta), min(t1, tb)
            if t0 <= t1: out.add((cx, cy))
    return out
for f in routes:
    p = f["properties"]
    assert p["smoothed"] is True
    gt, grid, wkt = mask(p["height_m"])
    cruise = f["geometry"]["coordinates"][1:-1]
    pts = "\n".join("%.9f %.9f" % (c[0], c[1]) for c in cruise)
    xy = subprocess.check_output(["gdaltransform", "-s_srs", "EPSG:4326", "-t_srs", wkt, "-output_xy"],
                                 input=pts.encode()).decode().split("\n")
    cells = [((float(l.split()[0]) - gt[0]) / gt[1], (float(l.split()[1]) - gt[3]) / gt[5]) for l in xy if l.strip()]
    for a, b in zip(cells, cells[1:]):
        # 0.01 cell (2 cm) inset: GeoJSON stores lon/lat to 1e-7 degree (about 1 cm).
        for cx, cy in touched(a, b, 0.01):
            assert grid[cy][cx] & 1 == 0, (p["id"], p["planner"], cx, cy)
            checked += 1
print("  %d routes, %d segment-cell contacts checked against the mask" % (len(routes), checked))
PY

# Memory guard: a store too large for the budget fails its requests with the estimate.
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/mem" \
  --max-memory-mb 1 >"$tmp/mem.txt" 2>"$tmp/mem.err"  # apart: stderr would split a stdout line
check "memory guard: exit 1" test $? -eq 1
check "memory guard: every request fails with the estimate" \
  test "$(grep -c 'planning on this store needs about .* MB (.* cells x 10 layers), over the limit of 1 MB' "$tmp/mem.txt")" -eq 23

# gridbench
"$canyon" gridbench --map "$data/grids/Paris_1_256.map" --scen "$data/grids/Paris_1_256.map.scen" \
  --format csv >"$tmp/gb.csv" 2>"$tmp/gb.err"
check "gridbench exit 0" test $? -eq 0
check "gridbench csv columns" test "$(head -1 "$tmp/gb.csv")" = "problem,length,optimal,expanded"
check "gridbench: every length optimal" grep -q "0 differ from the optimal length" "$tmp/gb.err"
check "gridbench: problem 0 is the first row" test "$(sed -n 2p "$tmp/gb.csv" | cut -d, -f1)" = "0"
finish plan
