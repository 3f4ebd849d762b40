#!/usr/bin/env bash
# `canyon validate --store` reads the same numbers `canyon validate` probes: at free cell
# centres of the demo store's 2 m layer (made-up "measured" columns, never the shared measured
# sites), the store's error_p50_m / error_p95_m / error_mean_m / nofix_frac equal the probe
# mode's percentiles over the slot's four epochs (14:00, 14:15, 14:30, 14:45) with the demo
# job's receiver (the defaults), and both summaries agree. Tolerances as in
# probe_equals_map_test.sh: the map sees the satellites from the area's centre and stores
# float32, so 1e-3 relative + 5 mm. A point on the edge of a shadow or a reflection region can
# still flip one ray between the two (seen: site c47 at 14:00, whose probe 5 mm south gives the
# map's fix): at most 2 % of the values may differ, and each is printed. Also: a store with
# several slots needs --slot; the probe flags and --store exclude each other.
set -u
canyon="$(realpath "$1")" data="$(realpath "$2")/../shared/datasets" store="$(realpath "$3")/store"
tmp=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

vrt="$store/mosaics/20260427T140000Z/h002m/mask.vrt"
read -r left res top cols rows <<<"$(gdalinfo -json "$vrt" | python3 -c "import json,sys; j=json.load(sys.stdin); g=j['geoTransform']; print(g[0], g[1], g[3], *j['size'])")"
echo "site_id,class,lat,lon,height_agl_m,err_p50_m,err_p95_m,used_sat_mean" >"$tmp/sites.csv"
k=0
for i in $(seq 0 1777 $((cols * rows - 1))); do
  c=$((i % cols)) r=$((i / cols))
  [ "$(gdallocationinfo -valonly "$vrt" "$c" "$r")" = "0" ] || continue
  read -r lon lat _ <<<"$(python3 -c "print($left + ($c + 0.5) * $res, $top - ($r + 0.5) * $res)" | gdaltransform -s_srs EPSG:32618 -t_srs EPSG:4326 -output_xy)"
  k=$((k + 1))
  cls=$([ $((k % 2)) -eq 0 ] && echo street || echo open)
  echo "c$k,$cls,$lat,$lon,2,$((k % 5 + 1)).0,$((k * 7 % 23 + 3)).0,$((k * 5 % 13 + 9))" >>"$tmp/sites.csv"
done
check "sites to compare: $k" test "$k" -ge 12

"$canyon" validate --sites "$tmp/sites.csv" --store "$store" --out "$tmp/store" --no-progress \
  >"$tmp/store.out" 2>"$tmp/store.err"
check "store mode exit 0" test $? -eq 0
"$canyon" validate --sites "$tmp/sites.csv" --buildings "$data/city/manhattan_ues_osm.geojson" \
  --height-attr height --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" \
  --from 2026-04-27T14:00:00Z --to 2026-04-27T14:45:00Z --step-s 900 --out "$tmp/probe" \
  --no-progress >"$tmp/probe.out" 2>"$tmp/probe.err"
check "probe mode exit 0" test $? -eq 0
check "store mode == probe mode (percentiles, mean, no-fix fraction; summary)" python3 - "$tmp" <<'PY'
import csv, json, sys
tmp = sys.argv[1]
s = {r["site_id"]: r for r in csv.DictReader(open(tmp + "/store/sites.csv"))}
p = {r["site_id"]: r for r in csv.DictReader(open(tmp + "/probe/sites.csv"))}
assert s.keys() == p.keys()
compared, differ = 0, []
for k in s:
    assert s[k]["status"] == p[k]["status"] == "ok", (s[k], p[k])
    for col in ("pred_p50_m", "pred_p95_m", "pred_mean_m", "nofix_frac"):
        a, b = s[k][col], p[k][col]
        assert (a == "") == (b == ""), (k, col, a, b)
        if a:
            if abs(float(a) - float(b)) > 1e-3 * abs(float(b)) + 0.005:
                differ.append((k, col, a, b))
            compared += 1
    assert s[k]["n_used_mean"] == "" and p[k]["n_used_mean"] != ""  # a store holds no means of counts
    assert s[k]["pred_elev_mean_deg"] == "" and 0 < float(p[k]["pred_elev_mean_deg"]) <= 90
for d in differ:
    print("  differs (a ray at a region edge):", d)
assert len(differ) <= 0.02 * compared, differ
assert compared >= 30, compared
js, jp = json.load(open(tmp + "/store/summary.json")), json.load(open(tmp + "/probe/summary.json"))
assert js["inputs"]["source"] == "store" and js["window"]["slot"] == "20260427T140000Z"
assert js["inputs"]["layers"][0]["height_m"] == 2
# The satellites used: compared in probe mode; a store has none to compare.
assert "observables" not in js and jp["observables"]["used_sat_mean"]["all"]["n"] == len(p), jp.get("observables")
for col in ("err_p50_m", "err_p95_m"):
    a, b = js["measured"][col]["all"], jp["measured"][col]["all"]
    assert a["n"] == b["n"], (a, b)
    assert abs(a["spearman"] - b["spearman"]) < 0.02 and abs(a["bias_m"] - b["bias_m"]) < 0.05, (a, b)
print("  %d values compared" % compared)
PY

"$canyon" validate --sites "$tmp/sites.csv" --store "$store" --slot 2026-04-28T00:00:00Z \
  --out "$tmp/x" --no-progress >/dev/null 2>"$tmp/slot.err"
check "a slot the store does not have: exit 1" test $? -eq 1
check "... and says so" grep -q "no published slot contains 2026-04-28T00:00:00Z" "$tmp/slot.err"
"$canyon" validate --sites "$tmp/sites.csv" --store "$store" --nav x.rnx --out "$tmp/x" \
  >/dev/null 2>"$tmp/excl.err"
check "--store with --nav: usage error (exit 2)" test $? -eq 2
"$canyon" validate --sites "$tmp/sites.csv" --out "$tmp/x" >/dev/null 2>"$tmp/none.err"
check "neither --store nor the probe inputs: exit 2" test $? -eq 2
finish "validate --store"
