#!/usr/bin/env bash
# End-to-end checks of `canyon plan` on the demo store (the fixture.demo test builds it):
# the demo manifest plans with all three planners; the comparisons (comparison.csv, paired.csv)
# equal what metrics.csv gives; the paper's Table 3 at one height with paired bootstrap
# intervals; the potential field's escape; the paper's heuristic against the optimum; the ka
# sweep (Table 5); broken manifest rows fail alone; output columns; `canyon gridbench` CSV.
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
  "id,planner,height_m,status,distance_m,horizontal_m,mean_error_m,max_error_m,mean_cp,p_h,chosen,expanded,reason,cost,optimal_cost"
check "one summary line per request" test "$(wc -l <"$tmp/summary.txt")" -eq "$(($(wc -l <"$repo/jobs/demo-manifest.csv") - 1))"
check "comparison.csv and paired.csv columns" test "$(head -1 "$tmp/out/comparison.csv"),$(head -1 "$tmp/out/paired.csv")" = \
  "basis,height_m,planner,n,excluded,mean_distance_m,mean_error_m,mean_cp,mean_height_m,mean_p_h,basis,height_m,planner,reference,metric,n,mean_difference,difference_low,difference_high,relative_pct,relative_low_pct,relative_high_pct"
# comparison.csv from metrics.csv, independently: per basis (each height, the chosen routes),
# the requests every planner solved there, their means; the P(h) rule picks each planner's
# argmin; the routes.geojson features are the chosen routes.
check "comparisons equal metrics.csv; P(h) picks the argmin for every planner" python3 - "$tmp/out" <<'PY'
import csv, json, sys
d = sys.argv[1]
m = [r for r in csv.DictReader(open(d + "/metrics.csv")) if r["planner"]]
planners = ["proposed", "conventional", "potential"]
ids = sorted({r["id"] for r in m})
by = {}
for r in m:
    by.setdefault((r["id"], r["planner"]), []).append(r)
# The argmin of P(h) among each planner's solved heights (ties: the lower layer).
for key, rows in by.items():
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        continue
    best = min(ok, key=lambda r: (float(r["p_h"]), float(r["height_m"])))
    chosen = [r for r in rows if r["chosen"] == "1"]
    assert len(chosen) == 1 and chosen[0]["height_m"] == best["height_m"], (key, chosen, best["height_m"])
comp = list(csv.DictReader(open(d + "/comparison.csv")))
bases = sorted({r["height_m"] for r in m if r["height_m"]}, key=float) + ["chosen"]
checked = 0
for b in bases:
    pick = lambda rows: [r for r in rows if (r["chosen"] == "1" if b == "chosen" else r["height_m"] == b) and r["status"] == "ok"]
    common = [i for i in ids if all(pick(by.get((i, p), [])) for p in planners)]
    listed = [i for i in ids if b == "chosen" or any(r["height_m"] == b for p in planners for r in by.get((i, p), []))]
    failed_all = [r["id"] for r in csv.DictReader(open(d + "/metrics.csv")) if not r["planner"]]
    for p in planners:
        row = [c for c in comp if c["planner"] == p and (c["basis"] == "chosen" if b == "chosen" else c["basis"] == "height" and c["height_m"] == b)]
        assert len(row) == 1, (b, p)
        row = row[0]
        n_excl = len(listed) - len(common) + (len(failed_all) if b == "chosen" else 0)
        assert int(row["n"]) == len(common) and int(row["excluded"]) == n_excl, (b, p, row, len(common), n_excl)
        for col, key in (("mean_distance_m", "distance_m"), ("mean_error_m", "mean_error_m"), ("mean_cp", "mean_cp")):
            v = [float(pick(by[(i, p)])[0][key]) for i in common]
            assert abs(float(row[col]) - sum(v) / len(v)) <= 1e-3 + 1e-6 * abs(sum(v) / len(v)), (b, p, col)
        checked += 1
assert checked == 3 * len(bases), checked
print("  %d (basis, planner) rows checked against metrics.csv" % checked)
gj = json.load(open(d + "/routes.geojson"))
chosen = {(r["id"], r["planner"]): float(r["height_m"]) for r in m if r["chosen"] == "1"}
assert gj["type"] == "FeatureCollection" and len(gj["features"]) == len(chosen)
for f in gj["features"]:
    q = f["properties"]
    assert chosen[(q["id"], q["planner"])] == q["height_m"], q
    c = f["geometry"]["coordinates"]
    assert f["geometry"]["type"] == "LineString" and len(c[0]) == 3
    assert ("local_minima" in q) == (q["planner"] == "potential")
PY
# routes.geojson z is what its CRS (RFC 7946, EPSG:4979) says: metres above the WGS 84
# ellipsoid = ground + flight height + N, N (EGM96, the demo's geoid) from PROJ's cs2cs
# (EPSG:4979 -> WGS 84 + EGM96 height), not canyon; 2 mm for z's 1 mm rounding and cs2cs's
# 4 decimals. The demo has no DEM: the ground is 0 m (orthometric) under every cell.
check "routes.geojson z: ellipsoidal heights" python3 - "$tmp/out/routes.geojson" <<'PY'
import json, subprocess, sys
feats = json.load(open(sys.argv[1]))["features"]
pts = "\n".join(f"{f['geometry']['coordinates'][0][1]} {f['geometry']['coordinates'][0][0]} 0" for f in feats)
out = subprocess.run(["cs2cs", "-f", "%.4f", "EPSG:4979", "EPSG:4326+5773"], input=pts,
                     capture_output=True, text=True, check=True).stdout.split("\n")
for f, line in zip(feats, out):
    n = -float(line.split()[2])  # H = h - N with h = 0
    q, c = f["properties"], f["geometry"]["coordinates"]
    assert q["z_reference"] == "ellipsoid" and abs(q["geoid_undulation_m"] - n) < 2e-3, (q, n)
    assert -33.5 < n < -31.5, n  # Manhattan: about -32.5 m
    assert abs(c[0][2] - (q["start_ground_m"] + n)) < 2e-3, (c[0], q)
    assert abs(c[-1][2] - (q["dest_ground_m"] + n)) < 2e-3, (c[-1], q)
    if q["planner"] != "proposed-3d":
        assert all(abs(p[2] - (q["height_m"] + n)) < 2e-3 for p in c[1:-1]), q
PY
# The paper's Table 3 at one height (30 m: every request solved by all three), with the paired
# bootstrap intervals: the proposed cost trades distance for error and CP, each interval
# excluding 0; paired.csv's relative change is the ratio of the means.
check "Table 3 at 30 m: proposed vs conventional, paired intervals" python3 - "$tmp/out" <<'PY'
import csv, sys
d = sys.argv[1]
comp = {(r["basis"], r["height_m"], r["planner"]): r for r in csv.DictReader(open(d + "/comparison.csv"))}
pair = {(r["basis"], r["height_m"], r["planner"], r["metric"]): r for r in csv.DictReader(open(d + "/paired.csv"))}
c, p = comp[("height", "30.0", "conventional")], comp[("height", "30.0", "proposed")]
assert int(p["n"]) >= 20
for metric, col, sign in (("distance_m", "mean_distance_m", 1), ("mean_error_m", "mean_error_m", -1), ("mean_cp", "mean_cp", -1)):
    r = pair[("height", "30.0", "proposed", metric)]
    v, lo, hi = float(r["relative_pct"]), float(r["relative_low_pct"]), float(r["relative_high_pct"])
    assert lo <= v <= hi, r
    assert abs(v - 100 * (float(p[col]) / float(c[col]) - 1)) < 0.02, (r, p[col], c[col])
    assert (lo > 0) if sign > 0 else (hi < 0), (metric, r)
    print("  30 m, %d requests: %s conventional %s, proposed %s: %+.1f %% [%+.1f, %+.1f]" % (int(p["n"]), metric, c[col], p[col], v, lo, hi))
print("  (paper Table 3, one height: +31 % distance for -35 % error, CP 3.79 -> 2.18)")
PY
# The potential field with its best-first escape reaches the goal in >= 90 % of the requests
# A* solves at every height (an unreachable goal fails for every planner).
check "potential field arrives in >= 90 % of solvable requests at every height" python3 - "$tmp/out" <<'PY'
import csv, sys
m = [r for r in csv.DictReader(open(sys.argv[1] + "/metrics.csv")) if r["planner"]]
ok = {(r["id"], r["planner"], r["height_m"]): r["status"] == "ok" for r in m}
for h in sorted({r["height_m"] for r in m}, key=float):
    solvable = [i for (i, p, hh), v in ok.items() if p == "conventional" and hh == h and v]
    arrived = [i for i in solvable if ok.get((i, "potential", h))]
    every = len({i for (i, p, hh) in ok if hh == h})
    print("  %5s m: %d of %d solvable (%d requests)" % (h, len(arrived), len(solvable), every))
    assert len(arrived) >= 0.9 * len(solvable), h
PY
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/none" \
  --planner potential --potential-escape none >/dev/null 2>&1
check "without the escape the paper's field stops in local minima" python3 - "$tmp/none" "$tmp/out" <<'PY'
import csv, sys
m = [r for r in csv.DictReader(open(sys.argv[1] + "/metrics.csv")) if r["planner"] == "potential"]
w = [r for r in csv.DictReader(open(sys.argv[2] + "/metrics.csv")) if r["planner"] == "potential"]
stuck = [r for r in m if r["reason"].startswith("local minimum")]
arrived = sum(r["status"] == "ok" for r in m)
arrived_escape = sum(r["status"] == "ok" for r in w)
print("  (request, height) routes: %d of %d end in a local minimum without the escape; arrived %d without, %d with it" % (len(stuck), len(m), arrived, arrived_escape))
assert stuck and arrived < 0.9 * arrived_escape
PY
# --heuristic paper: F = G + M with the unscaled Manhattan distance, inadmissible: no route
# cheaper than the optimum (1e-9 relative: summation order), the gap and the expansions
# reported.
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/paper" \
  --planner proposed --heuristic paper --shared-tree-min 2 >/dev/null 2>&1
check "paper heuristic: never below the optimum, gap and expansions reported" python3 - "$tmp/paper" "$tmp/out" <<'PY'
import csv, sys
paper = [r for r in csv.DictReader(open(sys.argv[1] + "/metrics.csv")) if r["planner"] == "proposed" and r["status"] == "ok"]
octile = {(r["id"], r["height_m"]): r for r in csv.DictReader(open(sys.argv[2] + "/metrics.csv")) if r["planner"] == "proposed" and r["status"] == "ok"}
assert len(paper) > 100
gaps = []
for r in paper:
    cost, best = float(r["cost"]), float(r["optimal_cost"])
    assert cost >= best * (1 - 1e-9), r
    assert int(r["expanded"]) > 0
    o = octile[(r["id"], r["height_m"])]
    assert abs(float(o["cost"]) - best) <= 1e-3 + 1e-7 * best, (r, o["cost"])  # the same optimum
    assert o["optimal_cost"] == ""
    gaps.append(cost / best - 1)
print("  %d routes: cost gap mean %.2f %%, max %.1f %%, %d above the optimum" % (len(gaps), 100 * sum(gaps) / len(gaps), 100 * max(gaps), sum(g > 1e-9 for g in gaps)))
print("  expansions: paper %d, octile %d" % (sum(int(r["expanded"]) for r in paper), sum(int(o["expanded"]) for o in octile.values())))
assert max(gaps) > 0  # inadmissible: it does give something away here
PY
# Table 5: the ka sweep. ka = 0 is conventional A* with its shortest d(h) exactly; mean CP does
# not rise with ka beyond noise (height choices switch discretely: allowed 0.01 + 10 %).
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/sweep" \
  --planner conventional --baseline-height shortest --ka-sweep >/dev/null 2>"$tmp/sweep.err"
check "ka sweep: ka = 0 is conventional A*, CP falls with ka" python3 - "$tmp/sweep" <<'PY'
import csv, sys
d = sys.argv[1]
sweep = list(csv.DictReader(open(d + "/ka_sweep.csv")))
assert [r["ka"] for r in sweep] == ["%.2f" % (k / 10) for k in range(11)], [r["ka"] for r in sweep]
conv = [r for r in csv.DictReader(open(d + "/metrics.csv")) if r["chosen"] == "1"]
assert int(sweep[0]["n"]) == len(conv)
mean_d = sum(float(r["distance_m"]) for r in conv) / len(conv)
assert abs(float(sweep[0]["mean_distance_m"]) - mean_d) <= 1e-3, (sweep[0], mean_d)
cp = [float(r["mean_cp"]) for r in sweep]
for a, b in zip(cp, cp[1:]):
    assert b <= a + 0.01 + 0.1 * a, cp
assert cp[-1] < cp[0]
for r in sweep:
    print("  ka %s: %s m, error %s m, CP %s, h %s m" % (r["ka"], r["mean_distance_m"], r["mean_error_m"], r["mean_cp"], r["mean_height_m"]))
PY
check "ka sweep leaves no scratch directory" test ! -e "$tmp/sweep/.ka-sweep"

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
# One slot rule for every reader (issue 39): an id, or an instant in any scale inside the slot.
for slot in 20260427T140000Z 2026-04-27T16:30:00+02:00 "2026-04-27T15:00:10 GPST"; do
  "$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --height 30 --slot "$slot" \
    >"$tmp/slot.csv" 2>&1
  check "sample --slot '$slot': the 14-15 UTC slot" \
    test "$(grep -c ',20260427T140000Z,30,' "$tmp/slot.csv")" -eq 40
  "$canyon" store export "$tmp/store" --out "$tmp/export-slot" --slot "$slot" >/dev/null 2>&1
  check "store export --slot '$slot': exports that slot" \
    test -f "$tmp/export-slot/20260427T140000Z/20260427T140000Z.json"
done
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --slot "2026-04-27T15:00:20 GPST" \
  >/dev/null 2>"$tmp/slot.err"
check "sample: 15:00:20 GPST is 15:00:02 UTC, after the slot: exit 1 naming the published" \
  test $? -eq 1 -a "$(grep -c 'published: 20260427T140000Z' "$tmp/slot.err")" -eq 1
for bad in tomorrow "2026-04-27T14:30:00"; do
  "$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --slot "$bad" >/dev/null 2>&1
  check "sample --slot '$bad' (no slot id, no scale): exit 2" test $? -eq 2
  "$canyon" store export "$tmp/store" --out "$tmp/export-bad" --slot "$bad" >/dev/null 2>&1
  check "store export --slot '$bad': exit 2, nothing written" test $? -eq 2 -a ! -e "$tmp/export-bad"
done
"$canyon" sample --store "$tmp/store" --points "$tmp/pts.csv" --height abc >/dev/null 2>"$tmp/h.err"
check "sample --height abc: exit 2 with the flag named (not 'stod')" \
  test $? -eq 2 -a "$(grep -c "^canyon sample: error: --height 'abc'" "$tmp/h.err")" -eq 1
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
# Take-off and landing on the ground (ellipsoidal z: the same flat ground at both ends).
q = feats[0]["properties"]
assert abs(c[0][2] - (q["start_ground_m"] + q["geoid_undulation_m"])) < 2e-3, (c[0], q)
assert abs(c[-1][2] - (q["dest_ground_m"] + q["geoid_undulation_m"])) < 2e-3, (c[-1], q)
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
# A GeoJSON nested 200,000 levels deep (400 KB): a located error, not a crash (the nesting is
# bounded at parse time), for the manifest and for sample's points alike.
python3 -c "
n = 200000
open('$tmp/deep.geojson', 'w').write('{\"type\":\"FeatureCollection\",\"features\":' + '[' * n + ']' * n + '}')"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/deep.geojson" --out "$tmp/deep-out" >/dev/null 2>"$tmp/deep.err"
check "deeply nested manifest: exit 1 naming the file and the depth" \
  bash -c "test $? -eq 1 && grep -q 'deep.geojson: not JSON canyon reads: nested deeper than 128 levels' '$tmp/deep.err'"
"$canyon" sample --store "$tmp/store" --points "$tmp/deep.geojson" >/dev/null 2>"$tmp/deep2.err"
check "deeply nested points: exit 1 naming the file" \
  bash -c "test $? -eq 1 && grep -q 'deep.geojson: not JSON canyon reads' '$tmp/deep2.err'"

finish plan
