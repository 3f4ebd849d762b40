#!/usr/bin/env bash
# End-to-end checks of `canyon city info` and `canyon probe`: outputs, exit codes, messages.
set -u
canyon="$1"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

# city info on each shared file.
"$canyon" city info "$data/city/manhattan_ues_osm.geojson" >"$tmp/ues.txt" 2>&1
check "ues exit 0" test $? -eq 0
check "ues counts" grep -q "47 non-polygon features" "$tmp/ues.txt"
check "ues crs" grep -q "EPSG:32618" "$tmp/ues.txt"
"$canyon" city info "$data/city/hk_kwuntong_lod1.gml" --format json >"$tmp/hk.json" 2>&1
check "citygml json" python3 -c "import json; d=json.load(open('$tmp/hk.json')); assert d['crs']['epsg']==32650 and d['counts']['buildings']==40"
check "no gfs written next to the input" test ! -e "$data/city/hk_kwuntong_lod1.gfs"

# Bad input for city info: exit 1, message names the file and what is wrong.
"$canyon" city info "$tmp/none.geojson" >/dev/null 2>"$tmp/e.txt"
check "missing file exit 1" test $? -eq 1
check "missing file message" grep -q "none.geojson: cannot open" "$tmp/e.txt"
"$canyon" city info "$data/city/hk_kwuntong_lod1.gml" --layer Roads >/dev/null 2>"$tmp/e.txt"
check "unknown layer exit 1" test $? -eq 1
check "unknown layer message" grep -q "no layer 'Roads' (layers: Building, Podium)" "$tmp/e.txt"

# probe: JSON contract.
args=(--buildings "$data/city/manhattan_ues_osm.geojson" --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
      --time 2026-04-27T14:00:00Z --mask 5)
"$canyon" probe "${args[@]}" --at 40.7775,-73.9540,1.5 --agl --format json >"$tmp/p.json" 2>"$tmp/e.txt"
check "probe exit 0" test $? -eq 0
# The next day: no orbit without --extrapolate-h, a fix with it.
next=(--buildings "$data/city/manhattan_ues_osm.geojson" --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
      --time 2026-04-28T14:00:00Z --mask 5 --at 40.7775,-73.9540,1.5 --agl --format json)
"$canyon" probe "${next[@]}" >"$tmp/n0.json" 2>/dev/null
check "next day without extrapolation: no fix, no satellite" python3 -c "
import json; d = json.load(open('$tmp/n0.json')); assert d['fix']['status'] == 'no_fix' and not d['satellites']"
"$canyon" probe "${next[@]}" --extrapolate-h 24 >"$tmp/n1.json" 2>/dev/null
check "next day extrapolated: a fix from 20+ satellites" python3 -c "
import json; d = json.load(open('$tmp/n1.json')); assert d['fix']['status'] == 'ok' and len(d['satellites']) >= 20"
check "probe json contract" python3 - "$tmp/p.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert set(d["receiver"]) >= {"lat", "lon", "h"}
sats = d["satellites"]
assert len(sats) >= 20
classes = {s["class"] for s in sats}
assert classes <= {"LOS", "MULTIPATH", "NLOS", "BLOCKED"} and len(classes) >= 3, classes
for s in sats:
    assert set(s) == {"sat", "az_deg", "el_deg", "class", "direct_blocked_by", "reflection",
                      "pseudorange_error_m", "used", "weight", "signal", "cn0_dbhz", "diffraction"}, set(s)
    assert s["diffraction"] is None, s  # traced only with --diffraction
    # The paper's receiver: one C/A envelope for every system, a fixed 6 dB reflection.
    assert s["signal"] == "L1CA", s
    if s["reflection"] is not None:
        assert abs(s["reflection"]["loss_db"] - 6.0) < 1e-9, s
    assert (s["cn0_dbhz"] is None) == (s["class"] == "BLOCKED"), s
    assert s["el_deg"] >= 0
    if s["used"]:
        assert s["el_deg"] >= 5 and s["class"] != "BLOCKED" and s["weight"] > 0
    if s["class"] == "BLOCKED":
        assert s["pseudorange_error_m"] is None and not s["used"]
    if s["class"] == "LOS":
        assert s["pseudorange_error_m"] == 0
    if s["class"] == "NLOS":
        # The error is the extra path as the map holds it (float: 1e-7 relative).
        assert abs(s["pseudorange_error_m"] - s["reflection"]["extra_path_m"]) <= 1e-6 * max(1, s["reflection"]["extra_path_m"]), s
    blocked = s["class"] in ("NLOS", "BLOCKED")
    assert (s["direct_blocked_by"] is not None) == blocked, s
    refl = s["reflection"]
    assert (refl is not None) == (s["class"] in ("MULTIPATH", "NLOS")), s
    if refl:
        assert set(refl) == {"building", "edge", "point", "extra_path_m", "loss_db"}
        assert refl["extra_path_m"] > 0 and set(refl["point"]) == {"lat", "lon", "h"}
f = d["fix"]
assert set(f) >= {"status", "lat", "lon", "h", "error_h_m", "error_3d_m", "hdop", "pdop", "n_used", "clock_mode"}
assert f["status"] == "ok" and f["clock_mode"] == "estimated"
assert f["n_used"] == sum(1 for s in sats if s["used"])
PY
# Roof-edge diffraction (--diffraction): every BLOCKED or NLOS satellite gets its path over the
# roof edges; the receiver (threshold 20 dB-Hz) tracks a diffracted signal only above its
# threshold, with the path's excess length as its error (nothing beside a BLOCKED one).
"$canyon" probe "${args[@]}" --at 40.7775,-73.9540,1.5 --agl --receiver-profile smartphone-l1l5 \
  --diffraction --format json >"$tmp/pd.json" 2>/dev/null
check "probe --diffraction exit 0" test $? -eq 0
check "diffraction in the probe" python3 - "$tmp/p.json" "$tmp/pd.json" <<'PY'
import json, sys
plain = json.load(open(sys.argv[1]))["satellites"]
sats = json.load(open(sys.argv[2]))["satellites"]
tracked = 0
for s in sats:
    d = s["diffraction"]
    if s["class"] in ("LOS", "MULTIPATH"):
        assert d is None, s
        continue
    assert d is not None and 1 <= d["edges"] <= 3 and d["excess_path_m"] > 0, s
    if d["tracked"]:
        tracked += 1
        assert s["used"] and s["cn0_dbhz"] >= 20 and d["loss_db"] > 0, s
        if s["class"] == "BLOCKED":
            assert abs(s["pseudorange_error_m"] - d["excess_path_m"]) < 1e-6, s
    elif s["class"] == "BLOCKED":
        assert s["cn0_dbhz"] is None and not s["used"], s
assert tracked >= 1, "no diffracted signal tracked"
# Same sky and classes as without diffraction.
assert [(s["sat"], s["class"]) for s in sats] == [(s["sat"], s["class"]) for s in plain]
PY
# Both engines agree at this point.
"$canyon" probe "${args[@]}" --at 40.7775,-73.9540,1.5 --agl --engine reference --format json >"$tmp/r.json" 2>/dev/null
check "engines agree on the probe" python3 -c "
import json
a=json.load(open('$tmp/p.json'))['satellites']; b=json.load(open('$tmp/r.json'))['satellites']
assert [s['class'] for s in a]==[s['class'] for s in b]"
# End to end: a narrow street at 2 m is predicted worse than open park or 150 m up; and the
# probe is self-consistent: the fix recomputed here (linearised LS from the listed az/el, errors
# and weights, one clock column per constellation) gives the same errors to < 1 cm.
for where in "street 40.7810,-73.9550,2" "park 40.7800,-73.9650,2" "high 40.7810,-73.9550,150"; do
  set -- $where
  "$canyon" probe "${args[@]}" --at "$2" --agl --format json >"$tmp/$1.json" 2>/dev/null
done
check "street worse than park and 150 m" python3 - "$tmp" <<'PY'
import json, sys
e = {k: json.load(open(f"{sys.argv[1]}/{k}.json"))["fix"]["error_h_m"] for k in ("street", "park", "high")}
print("horizontal errors:", e)
assert e["street"] > e["park"] + 1 and e["street"] > e["high"] + 1, e
PY
check "probe fix recomputes to < 1 cm" /usr/bin/python3 - "$tmp" <<'PY'
import json, sys, math
import numpy as np
for k in ("street", "park", "high"):
    d = json.load(open(f"{sys.argv[1]}/{k}.json"))
    used = [s for s in d["satellites"] if s["used"]]
    systems = sorted({s["sat"][0] for s in used})
    H, W, eps = [], [], []
    for s in used:
        az, el = math.radians(s["az_deg"]), math.radians(s["el_deg"])
        u = [math.sin(az) * math.cos(el), math.cos(az) * math.cos(el), math.sin(el)]
        H.append([-u[0], -u[1], -u[2]] + [1.0 if s["sat"][0] == c else 0.0 for c in systems])
        W.append(s["weight"]); eps.append(s["pseudorange_error_m"])
    H, W, eps = np.array(H), np.diag(W), np.array(eps)
    dx = np.linalg.solve(H.T @ W @ H, H.T @ W @ eps)
    eh, e3 = math.hypot(dx[0], dx[1]), float(np.linalg.norm(dx[:3]))
    f = d["fix"]
    assert abs(eh - f["error_h_m"]) < 0.01 and abs(e3 - f["error_3d_m"]) < 0.01, (k, eh, e3, f)
PY
"$canyon" probe "${args[@]}" --at 40.7810,-73.9550,2 --agl --clock-mode synchronized --format json >"$tmp/sync.json" 2>/dev/null
check "synchronized clock mode reported" python3 -c "import json; assert json.load(open('$tmp/sync.json'))['fix']['clock_mode']=='synchronized'"

# Inside a building: clear error.
"$canyon" probe "${args[@]}" --at 40.78,-73.9535,5 --agl >/dev/null 2>"$tmp/e.txt"
rc=$?
if grep -q "inside a building" "$tmp/e.txt"; then check "inside exit 1" test $rc -eq 1; else check "outside point exit 0" test $rc -eq 0; fi

finish "city/probe"
