#!/usr/bin/env bash
# End-to-end checks of `canyon validate --obs` on the shared Tsim Sha Tsui recording (u-blox
# ZED-F9P, RINEX 3.02) and the GNSS-RUMS KML model: the KML loads as 39 buildings, the outputs'
# columns, the summary's visibility table recomputed independently from satellites.csv, the
# LOS residuals at the metre level (a broken residual chain is tens of metres off), and bad
# inputs refused with their exit status.
set -u
canyon="$(realpath "$1")"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
v="$data/validation/hongkong_tst_2020"
kml="$data/city/hk_tst_gnssrums.kml"

"$canyon" city info "$kml" --ground-m 4 >"$tmp/info.txt" 2>&1
check "city info on the KML: 39 buildings" grep -q "^buildings        39 " "$tmp/info.txt"
"$canyon" city info "$kml" >"$tmp/info2.txt" 2>&1
check "absolute KML without a ground: exit 1 naming --ground-m" \
  bash -c "test $? -eq 1 && grep -q -- '--ground-m' '$tmp/info2.txt'"

args=(--buildings "$kml" --ground-m 4 --nav "$v"/hksc155c.20? "$v"/hksc155d.20?
      --receiver-profile ublox-f9p --no-progress)
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --step-s 5 --out "$tmp/out" >"$tmp/out.txt" 2>"$tmp/out.err"
check "validate --obs exit 0" test $? -eq 0
check "satellites.csv columns" test "$(head -1 "$tmp/out/satellites.csv")" = \
  "time_gpst,sat,signal,az_deg,el_deg,pred_class,pred_extra_path_m,pred_error_m,pred_cn0_dbhz,tracked,cn0_dbhz,residual_m,code,iono,pred_tracked"
check "epochs.csv columns" test "$(head -1 "$tmp/out/epochs.csv")" = \
  "time_gpst,lat,lon,height_m,n_tracked,n_pred_path,meas_h_error_m,meas_v_error_m,pred_h_error_m,pred_v_error_m,int_h_error_m,hpl_m,hpl_ff_m"
check "every 5th epoch of 986: 198 rows" test "$(tail -n +2 "$tmp/out/epochs.csv" | wc -l)" -eq 198
check "satellites without an orbit are counted, not an error" grep -q "without an orbit skipped" "$tmp/out.txt"
python3 - "$tmp/out" <<'PY'
import csv, json, statistics, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/satellites.csv")))
s = json.load(open(d + "/summary.json"))
a = s["satellites"]["all"]
path = lambda r: r["pred_class"] != "blocked"
# Balanced accuracy with the receiver's tracking as the condition: the mean of the share of
# tracked signals given a path and the share of untracked ones called blocked.
tp = sum(1 for r in rows if path(r) and r["tracked"] == "1")
tn = sum(1 for r in rows if not path(r) and r["tracked"] == "0")
T = sum(1 for r in rows if r["tracked"] == "1"); U = len(rows) - T
ba = 0.5 * (tp / T + tn / U)
assert abs(a["visibility"]["balanced_accuracy"] - ba) < 1e-12, (a["visibility"], ba)
assert a["rows"] == len(rows)
# Reception: the model's own tracking prediction; a predicted path it cannot track, or none.
rec = a["reception"]
for key, pt, t in (("pred_tracked_tracked", "1", "1"), ("pred_tracked_not_tracked", "1", "0"),
                   ("pred_untracked_tracked", "0", "1"), ("pred_untracked_not_tracked", "0", "0")):
    assert rec[key] == sum(1 for r in rows if r["pred_tracked"] == pt and r["tracked"] == t), key
assert all(path(r) for r in rows if r["pred_tracked"] == "1")
los = [float(r["residual_m"]) for r in rows if r["pred_class"] == "los" and r["residual_m"]]
med = statistics.median(abs(x) for x in los)
# The LOS residuals of a working chain: a metre or two (code noise and multipath); a wrong sign
# of a clock, a group delay or the Earth rotation puts them at tens of metres.
assert len(los) > 1000 and med < 3.0, (len(los), med)
assert abs(a["classes"]["los"]["residual_m"]["abs_median"] - med) < 0.01
# Tracked NLOS signals are weak: the C/N0 separates predicted LOS from NLOS.
assert a["cn0_auc_los_vs_nlos"] > 0.9, a["cn0_auc_los_vs_nlos"]
for k in ("G", "R", "E", "C"):
    assert k in s["satellites"]["by_system"], k
assert s["fix_errors"]["epochs"] == 198
assert s["observations"]["satellite_epochs_without_orbit"] > 0
PY
check "summary.json recomputed from satellites.csv" test $? -eq 0
check "the profile counts Galileo's E1-C on its pilot: no component warning" \
  bash -c "! grep -q 'cn0_component' '$tmp/out.err'"

# The same recording against a link budget counting E1's data and pilot power: the recording's
# Galileo code 1C is the pilot, so validate says so, and every Galileo prediction is 3.01 dB
# (the pilot's half, Galileo OS SIS ICD) above the profile's; other systems do not move.
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --step-s 5 --cn0-component total --out "$tmp/total" >/dev/null 2>"$tmp/total.err"
check "--cn0-component total: warns that C1C is Galileo's pilot" \
  grep -q "tracked E signals are recorded as C1C (pilot) but .*--cn0-component pilot matches" "$tmp/total.err"
python3 - "$tmp/out" "$tmp/total" <<'PY'
import csv, json, math, sys
pilot, total = ({(r["time_gpst"], r["sat"]): r for r in csv.DictReader(open(d + "/satellites.csv"))}
                for d in sys.argv[1:3])
assert pilot.keys() == total.keys()
shift = {}
for k, r in pilot.items():
    if r["pred_cn0_dbhz"] and r["pred_class"] in ("los", "multipath"):
        shift.setdefault(k[1][0], []).append(float(total[k]["pred_cn0_dbhz"]) - float(r["pred_cn0_dbhz"]))
# Written to 0.1 dB: each difference within the rounding of two values.
assert len(shift["E"]) > 100 and all(abs(x - 10 * math.log10(2)) <= 0.1 + 1e-9 for x in shift["E"]), shift["E"][:5]
for k in "GRC":
    assert all(abs(x) < 1e-9 for x in shift[k]), k
codes = json.load(open(sys.argv[1] + "/summary.json"))["residual_chain"]["tracked_rows_by_code"]
assert codes.get("E C1C", 0) > 0 and set(codes) >= {"G C1C", "R C1C", "C C1I"}, codes
PY
check "Galileo's predicted C/N0 3.01 dB above the pilot's, the others unchanged" test $? -eq 0

# --double-reflection (session 30): only rows the model called blocked change, to nlos, with
# the double path's excess; the receiver settings in summary.json say so; and on this recording
# the new paths' excess is what the receiver measured (the facades at az 217 deg pass G09's and
# R24's signals on twice: ~140 m predicted, residuals of ~130-140 m): median |residual - excess|
# of the tracked new rows under 30 m, where a wrong path length is off by tens of metres.
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --step-s 5 --double-reflection --out "$tmp/double" >/dev/null 2>&1
check "--double-reflection exit 0" test $? -eq 0
python3 - "$tmp/out" "$tmp/double" <<'PY'
import csv, json, statistics, sys
one, two = ({(r["time_gpst"], r["sat"], r["signal"]): r for r in csv.DictReader(open(d + "/satellites.csv"))}
            for d in sys.argv[1:3])
assert one.keys() == two.keys()
changed = [k for k in one if one[k]["pred_class"] != two[k]["pred_class"]]
assert changed and all(one[k]["pred_class"] == "blocked" and two[k]["pred_class"] == "nlos" for k in changed)
for k in one:
    if k not in changed:
        assert one[k]["pred_extra_path_m"] == two[k]["pred_extra_path_m"], k
assert all(float(two[k]["pred_extra_path_m"]) > 0 for k in changed)
off = [abs(float(two[k]["residual_m"]) - float(two[k]["pred_extra_path_m"]))
       for k in changed if two[k]["tracked"] == "1" and two[k]["residual_m"]]
assert len(off) > 50 and statistics.median(off) < 30, (len(off), statistics.median(off) if off else None)
settings = json.load(open(sys.argv[2] + "/summary.json"))["receiver"]["settings"]
assert settings["double_reflection"] == "true", settings["double_reflection"]
PY
check "--double-reflection: blocked rows become nlos with the measured excess" test $? -eq 0
# probe JSON names both bounces: the reflection's order and the wall the signal met first.
"$canyon" probe --buildings "$kml" --ground-m 4 --nav "$v"/hksc155c.20n --time "2020-06-03T03:10:47 GPST" \
  --at 22.299915404,114.177707462,4.89 --receiver-profile ublox-f9p --double-reflection \
  --format json >"$tmp/probe2.json" 2>/dev/null
python3 - "$tmp/probe2.json" <<'PY'
import json, sys
sats = json.load(open(sys.argv[1]))["satellites"]
two = [s for s in sats if s["reflection"] and s["reflection"].get("order") == 2]
assert two and all(s["class"] == "NLOS" and s["reflection"]["first_bounce"]["building"] for s in two), two
assert all(abs(s["pseudorange_error_m"] - s["reflection"]["extra_path_m"]) < 1e-3 for s in two)
# A single bounce keeps the keys it had: no order, no first bounce.
assert all(set(s["reflection"]) == {"building", "edge", "point", "extra_path_m", "loss_db"}
           for s in sats if s["reflection"] and s not in two)
PY
check "probe --double-reflection: order 2 and the first bounce in JSON" test $? -eq 0

# Progress: the recording's header has TIME OF FIRST/LAST OBS but no INTERVAL, so the total
# comes from the first two epochs' spacing (rounded: the time tags carry the receiver's 4 ms).
# It said 100 % from the first epoch on (no total) and ended on a negative ETA: now only the
# last line is at 100 %, with nothing left.
noprog=()
for a in "${args[@]}"; do [[ $a == --no-progress ]] || noprog+=("$a"); done
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${noprog[@]}" --step-s 100 --out "$tmp/progress" >/dev/null 2>"$tmp/progress.err"
check "progress: one line at 100 %, the last, with ETA 0:00; no negative ETA" \
  bash -c "test \$(grep -c 'canyon validate: 100% ' '$tmp/progress.err') -eq 1 &&
           grep 'canyon validate: ' '$tmp/progress.err' | tail -1 | grep -q '100% .*ETA 0:00\$' &&
           ! grep -q 'ETA [0-9]*:-' '$tmp/progress.err'"

# A moving receiver's truth (here the static point, one row a second, headerless UrbanNav
# layout, TOW 270149-270305): only the epochs inside its rows are compared; the receiver's time
# tags are 4 ms past the second, so the last one falls after the last row: 156 epochs.
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --truth "$v/groundTruth_TST.csv" "${args[@]}" \
  --out "$tmp/truth" >"$tmp/truth.txt" 2>&1
check "--truth: the 156 epochs inside its rows" grep -q "986 read, 156 compared" "$tmp/truth.txt"

"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" "${args[@]}" --out "$tmp/x" >/dev/null 2>&1
check "--obs without --truth or --at: exit 2" test $? -eq 2
printf '     3.02           OBSERVATION DATA    M                   RINEX VERSION / TYPE\nG    2 C1C S1C                                              SYS / # / OBS TYPES\n                                                            END OF HEADER\n> 2020  6  3  3  2 27.0040000  0  1\nG01  2153996x.233\n' >"$tmp/bad.obs"
"$canyon" validate --obs "$tmp/bad.obs" --at 22.299915404,114.177707462,4.89 "${args[@]}" \
  --out "$tmp/bad" >"$tmp/bad.txt" 2>&1
check "a bad observation: exit 1 naming file and line" \
  bash -c "test $? -eq 1 && grep -q 'bad.obs:5: observation at column 4' '$tmp/bad.txt'"
check "nothing written for a bad file" test ! -e "$tmp/bad/summary.json"

# Interrupted (SIGINT half a second in): exit 130, nothing written, no temporary files left.
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --out "$tmp/int" >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -INT "$pid"
wait "$pid"
check "interrupted: exit 130" test $? -eq 130
check "interrupted: nothing written, no temporary file" \
  test -z "$(ls -A "$tmp/int" 2>/dev/null)"

"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,nan \
  "${args[@]}" --out "$tmp/nan" >/dev/null 2>&1
check "--at with a nan height: exit 2" test $? -eq 2
"$canyon" city info "$kml" --ground-m nan >/dev/null 2>&1
check "--ground-m nan: exit 2" test $? -eq 2

# The job key: [terrain] ground_m places the ground; with a DEM as well it is an error.
sed "s#../../shared/datasets#$data#" "$(dirname "$0")/../../jobs/demo.toml" >"$tmp/ground.toml"
printf '\n[terrain]\nground_m = 12.5\n' >>"$tmp/ground.toml"
"$canyon" job check "$tmp/ground.toml" >"$tmp/ground.txt" 2>&1
check "[terrain] ground_m: the ground is that constant" \
  grep -q "a constant ground at 12.5 m (given)" "$tmp/ground.txt"
printf 'file = "dem.tif"\n' >>"$tmp/ground.toml"
"$canyon" job check "$tmp/ground.toml" >"$tmp/ground2.txt" 2>&1
check "[terrain] ground_m with a file: exit 1 naming the key" \
  bash -c "test $? -eq 1 && grep -q \"'terrain.ground_m': give either a DEM\" '$tmp/ground2.txt'"

# Integrity (issue 40): an error model fitted from this run's residuals, then the run again with
# it: each epoch's integrity fix and HPL, and the summary's counts recomputed from epochs.csv.
"$canyon" errormodel fit --validation "$tmp/out" --out "$tmp/model.toml" >"$tmp/fit.txt" 2>&1
check "errormodel fit: exit 0" test $? -eq 0
check "errormodel fit: provenance names the recording" \
  grep -q "recordings = \[ '.*2020_06_03_TST_03.obs' \]" "$tmp/model.toml"
cp "$tmp/out/summary.json" "$tmp/summary.before"
"$canyon" errormodel fit --validation "$tmp/out" --out "$tmp/out/summary.json" >/dev/null 2>"$tmp/over.err"
check "errormodel fit --out an input: exit 1, the input intact" \
  bash -c "test $? -eq 1 && cmp -s '$tmp/out/summary.json' '$tmp/summary.before'"
check "errormodel fit: every class x 5 elevation x 5 C/N0 bins" \
  test "$(grep -c '^\[\[bin\]\]' "$tmp/model.toml")" -eq 75
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --step-s 5 --error-model "$tmp/model.toml" --alert-limit-m 40 --out "$tmp/int40" \
  >/dev/null 2>"$tmp/int40.err"
check "validate --obs --error-model: exit 0" test $? -eq 0
check "integrity counts equal epochs.csv's" python3 - "$tmp/int40" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = [r for r in csv.DictReader(open(d + "/epochs.csv")) if r["hpl_m"]]
s = json.load(open(d + "/summary.json"))["integrity"]
assert s["epochs"] == len(rows) > 150, (s["epochs"], len(rows))
mi = sum(float(r["int_h_error_m"]) > float(r["hpl_m"]) for r in rows)
hmi = sum(float(r["int_h_error_m"]) > float(r["hpl_m"]) and float(r["hpl_m"]) <= 40 for r in rows)
assert s["misleading_epochs"] == mi and s["hazardous_misleading_epochs"] == hmi, (s, mi, hmi)
assert all(float(r["hpl_m"]) >= float(r["hpl_ff_m"]) - 1e-3 for r in rows)
assert abs(s["availability"] - sum(float(r["hpl_m"]) <= 40 for r in rows) / len(rows)) < 1e-12
print("  %d epochs, %d misleading, %d hazardous, availability %.3f, median HPL %.1f m, "
      "p95 error %.1f m" % (len(rows), mi, hmi, s["availability"], s["hpl_median_m"],
                            s["error_p95_m"]))
PY
"$canyon" probe --buildings "$kml" --ground-m 4 --nav "$v"/hksc155c.20? "$v"/hksc155d.20? \
  --receiver-profile ublox-f9p --time "2020-06-03T03:10:00 GPST" \
  --at 22.299915404,114.177707462,4.89 --error-model "$tmp/model.toml" --format json \
  >"$tmp/probe.json" 2>/dev/null
check "probe --error-model: the fix's predicted protection level" python3 -c "
import json
i = json.load(open('$tmp/probe.json'))['integrity']
assert i['available'] and i['hpl_m'] >= i['hpl_ff_m'] > 0 and i['fault_modes'] > 10, i
"
printf '[edges]\nelevation_deg = [0, 90]\ncn0_dbhz = [30]\n' >"$tmp/bad.toml"
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  "${args[@]}" --error-model "$tmp/bad.toml" --out "$tmp/badmodel" >/dev/null 2>"$tmp/badmodel.err"
check "a model without bins: exit 1 naming the file" \
  bash -c "test $? -eq 1 && grep -q 'bad.toml.*no \[\[bin\]\] tables' '$tmp/badmodel.err'"

finish validate_obs
