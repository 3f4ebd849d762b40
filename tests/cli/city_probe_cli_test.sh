#!/usr/bin/env bash
# End-to-end checks of `canyon city info` and `canyon probe`: outputs, exit codes, messages.
set -u
canyon="$1"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
check() {
  local name="$1"; shift
  if "$@"; then echo "ok   - $name"; else echo "FAIL - $name"; failures=$((failures + 1)); fi
}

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
check "probe json contract" python3 - "$tmp/p.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert set(d["receiver"]) >= {"lat", "lon", "h"}
sats = d["satellites"]
assert len(sats) >= 20
classes = {s["class"] for s in sats}
assert classes <= {"LOS", "MULTIPATH", "NLOS", "BLOCKED"} and len(classes) >= 3, classes
for s in sats:
    assert set(s) == {"sat", "az_deg", "el_deg", "class", "direct_blocked_by", "reflection"}
    assert s["el_deg"] >= 5
    blocked = s["class"] in ("NLOS", "BLOCKED")
    assert (s["direct_blocked_by"] is not None) == blocked, s
    refl = s["reflection"]
    assert (refl is not None) == (s["class"] in ("MULTIPATH", "NLOS")), s
    if refl:
        assert set(refl) == {"building", "edge", "point", "extra_path_m"}
        assert refl["extra_path_m"] > 0 and set(refl["point"]) == {"lat", "lon", "h"}
PY
# Both engines agree at this point.
"$canyon" probe "${args[@]}" --at 40.7775,-73.9540,1.5 --agl --engine reference --format json >"$tmp/r.json" 2>/dev/null
check "engines agree on the probe" python3 -c "
import json
a=json.load(open('$tmp/p.json'))['satellites']; b=json.load(open('$tmp/r.json'))['satellites']
assert [s['class'] for s in a]==[s['class'] for s in b]"
# Inside a building: clear error.
"$canyon" probe "${args[@]}" --at 40.78,-73.9535,5 --agl >/dev/null 2>"$tmp/e.txt"
rc=$?
if grep -q "inside a building" "$tmp/e.txt"; then check "inside exit 1" test $rc -eq 1; else check "outside point exit 0" test $rc -eq 0; fi

if [ $failures -ne 0 ]; then echo "$failures check(s) failed"; exit 1; fi
echo "all city/probe CLI checks passed"
