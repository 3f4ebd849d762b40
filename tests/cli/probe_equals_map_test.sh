#!/usr/bin/env bash
# `canyon probe` and `canyon map` apply one per-cell model (libs/predict): probed at a cell
# centre of the demo store, at each of the slot's epochs with the job's receiver settings, the
# probe's fixes give that cell's stored values: worst, mean, median and 95th-percentile error
# (percentiles by linear interpolation between order statistics, computed here independently),
# the no-fix fraction, fewest satellites, worst HDOP, contact points (the map counts them at the
# p95 radius, which lies between the second-largest and the largest epoch error: CP grows with
# the radius, so the cell's CP lies between the probe's CPs at those two epochs) and the no-fix
# bits.
#
# Tolerances, and why: the map sees the satellites from the area's centre (one model per epoch
# for the whole area), the probe from its point: up to ~600 m apart here, which turns each line
# of sight by < 3e-5 rad, i.e. < 3 mm of fix error per 100 m of pseudorange error; the map
# stores float32 (1e-7 relative) and `canyon sample` prints 4 decimals. So errors agree to 1e-3
# relative + 5 mm and HDOP to 1e-3 relative (the same turn of the lines of sight; 3.6368 vs
# 3.63622 seen), counts, CP and bits exactly. The largest deviations are printed.
set -u
canyon="$(realpath "$1")" data="$(realpath "$2")/../shared/datasets" store="$(realpath "$3")/store"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
slot=20260427T140000Z

# Cells: every 97th valid cell of three layers (streets, a mid layer, high above the roofs).
cells="$tmp/cells.csv"
echo "id,height,lat,lon" >"$cells"
for h in 2 30 100; do
  label=$(printf "h%03dm" "$h")
  vrt="$store/mosaics/$slot/$label/mask.vrt"
  read -r left res top <<<"$(gdalinfo -json "$vrt" | python3 -c "import json,sys; g=json.load(sys.stdin)['geoTransform']; print(g[0], g[1], g[3])")"
  read -r cols rows <<<"$(gdalinfo -json "$vrt" | python3 -c "import json,sys; s=json.load(sys.stdin)['size']; print(s[0], s[1])")"
  python3 - "$left" "$res" "$top" "$cols" "$rows" "$h" >"$tmp/xy_$h.txt" <<'PY'
import sys
left, res, top = map(float, sys.argv[1:4]); cols, rows, h = int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
k = 0
for i in range(0, cols * rows, 9973):
    c, r = i % cols, i // cols
    print("%s_%d_%d %s %.4f %.4f %d %d" % (h, c, r, h, left + (c + 0.5) * res, top - (r + 0.5) * res, c, r))
PY
  while read -r id hh x y c r; do
    bits=$(gdallocationinfo -valonly "$vrt" "$c" "$r")
    [ "$bits" = "0" ] || [ "$bits" = "4" ] || continue  # not an obstacle, a fix at some epoch
    read -r lon lat _ <<<"$(echo "$x $y" | gdaltransform -s_srs EPSG:32618 -t_srs EPSG:4326 -output_xy)"
    echo "$id,$hh,$lat,$lon" >>"$cells"
  done <"$tmp/xy_$h.txt"
done
n=$(($(wc -l <"$cells") - 1))
check "cells to compare: $n" test "$n" -ge 20

# The probe at each epoch of the slot (every 15 min from 14:00), the map's values by sample.
probe_demo_cells "$canyon" "$data" "$cells" "$tmp" "14:00:00 14:15:00 14:30:00 14:45:00"
check "every probe ran" test ! -s "$tmp/probe.err"
"$canyon" sample --store "$store" --points "$cells" --slot 2026-04-27T14:00:00Z >"$tmp/sample.csv"
check "probe equals map" python3 - "$tmp" "$cells" <<'PY'
import csv, glob, json, sys
tmp, cells = sys.argv[1], sys.argv[2]
sample = {}
for r in csv.DictReader(open(tmp + "/sample.csv")):
    sample[(r["id"], float(r["height_m"]), r["variable"])] = r
compared = 0
worst = {}
for c in csv.DictReader(open(cells)):
    h = float(c["height"])
    fixes = []
    for f in sorted(glob.glob("%s/p_%s_*.json" % (tmp, c["id"]))):
        fx = json.load(open(f))["fix"]
        if fx["status"] == "ok":
            fixes.append(fx)
    val = lambda v: sample[(c["id"], h, v)]["value"]
    mask = int(float(val("mask")))
    want_mask = 2 if not fixes else (4 if len(fixes) < 4 else 0)
    assert mask == want_mask, (c, mask, want_mask)
    if not fixes:
        continue
    err = [f["error_h_with_floor_m"] for f in fixes]
    close = lambda a, b, rel, ab: abs(a - b) <= rel * abs(b) + ab
    def pct(v, q):  # Hyndman-Fan type 7
        v = sorted(v)
        hh = q * (len(v) - 1)
        lo = int(hh)
        hi = min(lo + 1, len(v) - 1)
        return v[lo] + (hh - lo) * (v[hi] - v[lo])
    checks = {
        "error_max_m": (max(err), 1e-3, 0.005),
        "error_mean_m": (sum(err) / len(err), 1e-3, 0.005),
        "error_p50_m": (pct(err, 0.5), 1e-3, 0.005),
        "error_p95_m": (pct(err, 0.95), 1e-3, 0.005),
        "nofix_frac": ((4 - len(fixes)) / 4, 0, 1e-4),
        "hdop": (max(f["hdop"] for f in fixes), 1e-3, 1e-4),
    }
    for v, (want, rel, ab) in checks.items():
        got = float(val(v))
        dev = abs(got - want) if v.endswith("_m") or v == "nofix_frac" else abs(got - want) / abs(want)
        worst[v] = max(worst.get(v, 0), dev)
        assert close(got, want, rel, ab), (c["id"], v, got, want)
    assert int(float(val("n_sats_used"))) == min(f["n_used"] for f in fixes), c["id"]
    by_error = sorted(fixes, key=lambda f: f["error_h_with_floor_m"])
    cp_lo = by_error[-2]["contact_points"] if len(by_error) > 1 else by_error[-1]["contact_points"]
    cp_hi = max(f["contact_points"] for f in fixes)
    cp = int(float(val("cp")))
    assert min(cp_lo, cp_hi) <= cp <= cp_hi, (c["id"], cp, [f["contact_points"] for f in fixes])
    compared += 1
print("  %d cells x 4 epochs: probe == map (errors, HDOP, satellites, CP, mask bits); largest "
      "deviations (m; HDOP relative): %s" % (compared, ", ".join("%s %.1e" % kv for kv in sorted(worst.items()))))
assert compared >= 20
PY
finish "probe equals map"
