#!/usr/bin/env bash
# `canyon plan --mission qgc,wpl,kml` on the demo store: every chosen route gets a
# QGroundControl .plan, a MAVLink QGC WPL 110 file and a KML; each is parsed back (the .plan
# fields QGroundControl requires, the WPL columns, the KML through GDAL) and checked against the
# route in routes.geojson and against the store's rasters read with GDAL, not with canyon:
# the waypoints are the route's own vertices in order, every leg is clear of obstacles on the
# route's layer (mask sampled every 0.1 m), the legs' mean CP per metre is at most the route's
# + 0.05 (canyon's tolerance) + 0.03 (this test samples CP at points, canyon integrates per
# cell), and altitudes are the flight height above home (relative) or above mean sea level.
set -u
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
fixture="$(realpath "$3")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
ln -s "$fixture/store" "$tmp/store"

"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/out" \
  --mission qgc,wpl,kml >/dev/null 2>"$tmp/err"
check "--mission qgc,wpl,kml: exit 0" test $? -eq 0
check "missions and routes agree" python3 - "$tmp/out" "$tmp/store" <<'PY'
import csv, glob, json, math, os, subprocess, sys
out, store = sys.argv[1], sys.argv[2]
feats = json.load(open(out + "/routes.geojson"))["features"]
files = sorted(os.listdir(out + "/missions"))
assert len(files) == 3 * len(feats), (len(files), len(feats))

def sample(vrt, lonlat):
    r = subprocess.run(["gdallocationinfo", "-valonly", "-wgs84", vrt],
                       input="\n".join(f"{x:.9f} {y:.9f}" for x, y in lonlat),
                       capture_output=True, text=True, check=True).stdout.split("\n")
    return [float(v) if v.strip() else math.nan for v in r[:len(lonlat)]]

def densify(pts, step_m=0.1):
    """Points every step_m along a lon/lat polyline (local metres; the demo is 1 km across)."""
    k = 111320.0 * math.cos(math.radians(pts[0][1]))
    out = []
    for a, b in zip(pts, pts[1:]):
        d = math.hypot((b[0] - a[0]) * k, (b[1] - a[1]) * 111320.0)
        n = max(1, int(d / step_m))
        out += [(a[0] + (b[0] - a[0]) * t / n, a[1] + (b[1] - a[1]) * t / n) for t in range(n)]
    return out + [pts[-1]]

total_wp = total_vertices = 0
for f in feats:
    q, c = f["properties"], f["geometry"]["coordinates"]
    stem = out + "/missions/" + q["id"] + "_" + q["planner"]
    plan = json.load(open(stem + ".plan"))
    assert plan["fileType"] == "Plan" and plan["version"] == 1 and plan["groundStation"]
    for key in ("geoFence", "rallyPoints"):
        assert plan[key]["version"] == 2
    m = plan["mission"]
    assert m["version"] == 2 and m["firmwareType"] in (3, 12) and m["vehicleType"] == 2
    assert {"cruiseSpeed", "hoverSpeed", "globalPlanAltitudeMode", "plannedHomePosition"} <= set(m)
    items = m["items"]
    for k, it in enumerate(items):
        assert {"AMSLAltAboveTerrain", "Altitude", "AltitudeMode", "autoContinue", "command",
                "doJumpId", "frame", "params", "type"} <= set(it), it
        assert it["type"] == "SimpleItem" and it["doJumpId"] == k + 1 and len(it["params"]) == 7
        assert it["frame"] == 3 and it["AltitudeMode"] == 1 and it["params"][6] == it["Altitude"]
    cmds = [it["command"] for it in items]
    assert cmds[0] == 22 and cmds[-1] == 21 and set(cmds[1:-1]) == {16}, cmds
    home = m["plannedHomePosition"]
    assert abs(home[0] - c[0][1]) < 1e-7 and abs(home[1] - c[0][0]) < 1e-7, (home, c[0])
    assert abs(items[-1]["params"][4] - c[-1][1]) < 1e-7 and abs(items[-1]["params"][5] - c[-1][0]) < 1e-7
    # The waypoints are route vertices, in order (a subsequence of the cruise's points).
    wps = [(it["params"][5], it["params"][4], it["Altitude"]) for it in items[1:-1]]
    j = 1
    for lon, lat, alt in wps:
        while j < len(c) - 1 and not (abs(c[j][0] - lon) < 2e-7 and abs(c[j][1] - lat) < 2e-7):
            j += 1
        assert j < len(c) - 1, ("waypoint not on the route", q["id"], q["planner"], lon, lat)
        # Relative to home: the flight height (the demo's ground is flat).
        assert abs(alt - q["height_m"]) < 1e-3, (alt, q["height_m"])
    total_wp += len(wps)
    total_vertices += len(c) - 2
    label = "h%03dm" % round(q["height_m"])
    mosaics = glob.glob(f"{store}/mosaics/{q['slot']}/{label}/")
    assert mosaics, label
    legs = densify([(lon, lat) for lon, lat, _ in wps])
    assert all(int(v) & 1 == 0 for v in sample(mosaics[0] + "mask.vrt", legs)), ("leg through an obstacle", q["id"])
    cp_legs = [v for v in sample(mosaics[0] + "cp.vrt", legs) if not math.isnan(v)]
    cp_route = [v for v in sample(mosaics[0] + "cp.vrt", densify([p[:2] for p in c[1:-1]])) if not math.isnan(v)]
    mean = lambda v: sum(v) / len(v) if v else 0.0
    assert mean(cp_legs) <= mean(cp_route) + 0.05 + 0.03, (q["id"], q["planner"], mean(cp_legs), mean(cp_route))
    # WPL: header, 12 tab-separated columns, home then the same items.
    lines = open(stem + ".waypoints").read().splitlines()
    assert lines[0] == "QGC WPL 110" and len(lines) == len(items) + 2, len(lines)
    rows = [l.split("\t") for l in lines[1:]]
    assert all(len(r) == 12 for r in rows)
    assert [int(r[0]) for r in rows] == list(range(len(rows))) and rows[0][1] == "1"
    for r, it in zip(rows[1:], items):
        assert int(r[3]) == it["command"] and int(r[2]) == it["frame"]
        assert abs(float(r[8]) - it["params"][4]) < 1e-7 and abs(float(r[9]) - it["params"][5]) < 1e-7
        assert abs(float(r[10]) - it["Altitude"]) < 1e-3
    # KML through GDAL: one LineString, home + waypoints + destination, z above mean sea level
    # (the demo's ground is 0 m orthometric: z = the flight height in the air).
    g = json.loads(subprocess.run(["ogr2ogr", "-f", "GeoJSON", "/vsistdout/", stem + ".kml"],
                                  capture_output=True, text=True, check=True).stdout)
    kc = g["features"][0]["geometry"]["coordinates"]
    assert len(kc) == len(wps) + 2, (len(kc), len(wps))
    for (lon, lat, alt), p in zip(wps, kc[1:-1]):
        assert abs(p[0] - lon) < 1e-7 and abs(p[1] - lat) < 1e-7 and abs(p[2] - q["height_m"]) < 1e-3, (p, alt)
    assert abs(kc[0][2]) < 1e-3 and abs(kc[-1][2]) < 1e-3
print(f"  {len(feats)} routes: {total_wp} waypoints for {total_vertices} route vertices")
assert total_wp < 0.3 * total_vertices, (total_wp, total_vertices)
PY

# The demo's ground is a flat assumption (no DEM, no ground elevations in OpenStreetMap): AMSL
# altitudes would be guesses, so every request fails saying so, and the KML files are relative
# to the ground (checked above: altitudes = flight heights, ends at 0).
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/amsl0" \
  --planner proposed --mission qgc --mission-altitude amsl >/dev/null 2>"$tmp/amsl0.err"
check "--mission-altitude amsl on a flat assumed ground: no mission files, saying why" \
  bash -c "grep -q 'the store.s ground is a flat assumption' '$tmp/amsl0.err' && test -z \"\$(ls '$tmp/amsl0/missions' 2>/dev/null)\""
check "the KML of a flat assumed ground is relativeToGround" \
  bash -c "grep -l '<altitudeMode>relativeToGround</altitudeMode>' '$tmp/out/missions/'*.kml | wc -l | grep -qvx 0"
check "the .waypoints' yaw (param 4) is NaN, not north" \
  bash -c "awk -F'\t' 'FNR > 2 && \$8 != \"nan\" { bad = 1 } END { exit bad }' '$tmp/out/missions/'*.waypoints"
# AMSL altitudes on a ground that was given (the demo job with [terrain] ground_m = 0, coarse):
# MAV_FRAME_GLOBAL, the ground's orthometric height (0 m) + height.
sed -e 's/^resolution_m = .*/resolution_m = 4.0/' -e 's/^heights_m = .*/heights_m = [30, 60]/' \
  -e "s|\.\./\.\./shared/datasets|$repo/../shared/datasets|g" -e "s|^store = .*|store = \"$tmp/given\"|" \
  "$repo/jobs/demo.toml" >"$tmp/given.toml"
printf '\n[terrain]\nground_m = 0\n' >>"$tmp/given.toml"
"$canyon" map "$tmp/given.toml" --no-progress >/dev/null 2>&1
check "a store on a given ground: exit 0" test $? -eq 0
"$canyon" plan --store "$tmp/given" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/amsl" \
  --planner proposed --mission qgc --mission-altitude amsl >/dev/null 2>&1
check "--mission-altitude amsl: exit 0" test $? -eq 0
check "amsl: frame 0, altitudes above mean sea level" python3 - "$tmp/amsl" <<'PY'
import json, os, sys
feats = json.load(open(sys.argv[1] + "/routes.geojson"))["features"]
for f in feats:
    q = f["properties"]
    m = json.load(open(f"{sys.argv[1]}/missions/{q['id']}_proposed.plan"))["mission"]
    assert m["globalPlanAltitudeMode"] == 2 and abs(m["plannedHomePosition"][2]) < 1e-6
    for it in m["items"][1:-1]:
        assert it["frame"] == 0 and it["AltitudeMode"] == 2 and abs(it["Altitude"] - q["height_m"]) < 1e-3
PY

# Bad usage: an unknown format is refused before anything is planned.
"$canyon" plan --store "$tmp/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$tmp/bad" \
  --mission qgc,gpx >/dev/null 2>"$tmp/e.txt"
check "--mission gpx: exit 2" test $? -eq 2
check "--mission gpx: message" grep -q "unknown format 'gpx'" "$tmp/e.txt"
# An id that is no file name: a safe name with a hash of the id.
printf 'id,start_lat,start_lon,dest_lat,dest_lon,departure\n"a/b c",40.780642,-73.958383,40.777774,-73.95892,2026-04-27T14:00:00Z\n' >"$tmp/odd.csv"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/odd.csv" --out "$tmp/odd" --planner proposed \
  --mission wpl >/dev/null 2>&1
check "odd id: a safe file name" bash -c "ls '$tmp/odd/missions' | grep -Eq '^a_b_c~[0-9a-f]{8}_proposed\.waypoints$'"
# Ids that would share or break mission files: a duplicate id fails (the first stands), an id
# with a control character fails (XML cannot hold it), an id equal to another's changed file
# name keeps its own files.
row=$(sed -n 2p "$repo/jobs/demo-manifest.csv" | cut -d, -f2-)
{
  echo "id,start_lat,start_lon,dest_lat,dest_lon,departure"
  echo "A/B,$row"
  echo "A/B,$row"
  printf 'esc\x1b[31m,%s\n' "$row"
  python3 -c "import hashlib; print('A_B~' + hashlib.sha256(b'A/B').hexdigest()[:8] + ',$row')"
} >"$tmp/ids.csv"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/ids.csv" --out "$tmp/ids" --mission qgc,kml \
  --planner proposed >"$tmp/ids.txt" 2>&1
check "bad ids fail alone: exit 1" test $? -eq 1
check "the duplicate id fails naming the first" grep -q "ids.csv:3: duplicate id 'A/B' (first at .*ids.csv:2)" "$tmp/ids.txt"
check "the control character fails" grep -q "ids.csv:4: the id has a control character (byte 0x1B at character 4)" "$tmp/ids.txt"
check "two ids, two file sets, each KML well-formed" python3 - "$tmp/ids/missions" <<'PY'
import os, sys, xml.etree.ElementTree as ET
files = sorted(os.listdir(sys.argv[1]))
plans = [f for f in files if f.endswith(".plan")]
assert len(plans) == 2, files
for f in files:
    if f.endswith(".kml"):
        ET.parse(os.path.join(sys.argv[1], f))
PY

finish plan_mission
