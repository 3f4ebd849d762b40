#!/usr/bin/env bash
# End-to-end checks of `canyon validate` on the PLATEAU Shibuya model with made-up
# "measurements" (never the shared measured sites: those are for calibration only): the
# outputs' columns and per-site statuses, the summary's rank correlation recomputed
# independently from sites.csv, and bad sites files refused naming file, line and column.
set -u
canyon="$(realpath "$1")"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

args=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" "$data/city/shibuya_plateau_bridges.gpkg"
      --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
      --from 2026-04-27T19:00:00Z --to 2026-04-27T19:10:00Z --step-s 300 --no-progress)
# Five street points of jobs/shibuya-manifest.csv, and Tokyo Tower (outside the model).
cat >"$tmp/sites.csv" <<'CSV'
site_id,class,lat,lon,err_p50_m,err_p95_m,note,used_sat_mean
s1,open,35.659052,139.700623,2.0,9.0,depot,20
s2,street,35.657765,139.698302,4.0,20.0,"a, quoted note",12
s3,street,35.660419,139.698613,3.0,15.0,,9
s4,alley,35.657286,139.700652,6.0,30.0,,15
s5,alley,35.659237,139.702675,5.0,25.0,,
tower,open,35.658581,139.745433,1.0,3.0,far away,25
CSV
"$canyon" validate --sites "$tmp/sites.csv" "${args[@]}" --out "$tmp/out" >"$tmp/out.txt" 2>"$tmp/out.err"
check "validate exit 0" test $? -eq 0
check "sites.csv columns: predictions, carried columns, sky-view factor, positions, status" test \
  "$(head -1 "$tmp/out/sites.csv")" = \
  "site_id,class,snapped_m,pred_p50_m,pred_p95_m,pred_mean_m,nofix_frac,n_used_mean,n_nlos_used_mean,pred_cn0_mean_dbhz,err_p50_m,err_p95_m,note,used_sat_mean,pred_elev_mean_deg,sky_view_factor,positions,status"
check "one row per site" test "$(($(wc -l <"$tmp/out/sites.csv") - 1))" -eq 6
check "a site outside the model has that status, with a warning" grep -q "^tower,.*,outside$" "$tmp/out/sites.csv"
check "the warning names the file and line" grep -q "sites.csv:7: site tower: outside the buildings' extent" "$tmp/out.err"
check "summary: statistics recomputed from sites.csv" python3 - "$tmp/out" "$tmp/sites.csv" <<'PY'
import csv, json, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1] + "/sites.csv")) if r["status"] == "ok"]
assert len(rows) == 5, len(rows)
assert rows[1]["note"] == "a, quoted note"
for r in rows:
    assert float(r["pred_p95_m"]) >= float(r["pred_p50_m"]) >= 0, r
    assert 0 <= float(r["nofix_frac"]) <= 1 and float(r["n_used_mean"]) >= 4, r
def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v); i = 0
    while i < len(v):
        j = i
        while j + 1 < len(v) and v[order[j + 1]] == v[order[i]]: j += 1
        for k in range(i, j + 1): r[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return r
def pearson(a, b):
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    s = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    return s / math.sqrt(sum((x - ma) ** 2 for x in a) * sum((y - mb) ** 2 for y in b))
p = [float(r["pred_p95_m"]) for r in rows]; m = [float(r["err_p95_m"]) for r in rows]
s = json.load(open(sys.argv[1] + "/summary.json"))
e = s["measured"]["err_p95_m"]
assert e["prediction"] == "pred_p95_m" and e["all"]["n"] == 5, e
# sites.csv rounds to 1 mm: the ranks (hence Spearman) are those of the summary unless two
# predictions tie within a millimetre.
assert abs(e["all"]["spearman"] - pearson(ranks(p), ranks(m))) < 1e-9, (e, p, m)
# Its 95 % interval: Fisher z with Bonett-Wright's standard error, recomputed.
r = e["all"]["spearman"]
se = math.sqrt((1 + r * r / 2) / (5 - 3))
want = [math.tanh(math.atanh(r) - 1.959964 * se), math.tanh(math.atanh(r) + 1.959964 * se)]
got = e["all"]["spearman_ci95"]
assert all(abs(g - w) < 1e-6 for g, w in zip(got, want)), (got, want)
lo, hi = e["all"]["auc_worst30_ci95"]
assert 0 <= lo <= e["all"]["auc_worst30"] <= hi <= 1, e["all"]
bias = sum(x - y for x, y in zip(p, m)) / len(p)
assert abs(e["all"]["bias_m"] - bias) < 5e-3, (e["all"]["bias_m"], bias)
assert set(e["by_class"]) == {"open", "street", "alley"}, e["by_class"]
assert "note" not in s["measured"] and s["window"]["epochs"] == 3 and s["sites"]["predicted"] == 5
assert s["receiver"]["profile"] == "paper" and s["receiver"]["settings"]["spacing_chips"]
assert all(r["positions"] == "1" for r in rows), [r["positions"] for r in rows]
# The sky-view proxy: a factor in (0, 1) at every predicted site (streets around Shibuya
# Station: neither open sky nor none), ranked against the same measurements as 1 - SVF.
svf = [float(r["sky_view_factor"]) for r in rows]
assert all(0.01 < v < 0.99 for v in svf), svf
b = s["baselines"]["sky_view"]
assert b["proxy"] == "1 - sky_view_factor", b
for col in ("err_p50_m", "err_p95_m"):
    meas = [float(r[col]) for r in rows]
    for key in ("all", "on_predicted_sites"):
        a = b["measured"][col][key]
        assert a["n"] == 5 and a["bias_m"] is None and a["rmse_m"] is None, a
        # sites.csv rounds the factor to 1e-4: ranks are the summary's unless two sites tie.
        assert abs(a["spearman"] - pearson(ranks([1 - v for v in svf]), ranks(meas))) < 1e-9, a
# The measurement's own other numeric columns as predictors (not the text column, not the
# column itself), on every site with both values and on the predicted sites; recomputed here
# from the sites file as given.
own = s["baselines"]["measured_columns"]["measured"]
assert set(own) == {"err_p50_m", "err_p95_m"} and set(own["err_p95_m"]) == {"err_p50_m", "used_sat_mean"}, own
given = list(csv.DictReader(open(sys.argv[2])))
for col in ("err_p50_m", "err_p95_m"):
    a = own[col]["used_sat_mean"]
    both = [r for r in given if r["used_sat_mean"]]
    sats = [float(r["used_sat_mean"]) for r in both]; meas = [float(r[col]) for r in both]
    assert a["all"]["n"] == 5 and a["all"]["bias_m"] is None, a
    assert abs(a["all"]["spearman"] - pearson(ranks(sats), ranks(meas))) < 1e-12, (a, sats, meas)
    predicted = [r for r in both if r["site_id"] != "tower"]
    assert a["on_predicted_sites"]["n"] == 4, a
    assert abs(a["on_predicted_sites"]["spearman"] - pearson(
        ranks([float(r["used_sat_mean"]) for r in predicted]), ranks([float(r[col]) for r in predicted]))) < 1e-12, a
# p50 and p95 order the six sites the same way: a Spearman of 1, with no interval.
p = own["err_p95_m"]["err_p50_m"]["all"]
assert p["n"] == 6 and abs(p["spearman"] - 1) < 1e-12 and p["spearman_ci95"] is None, p
PY
check "a site outside the model has no sky-view factor" python3 - "$tmp/out/sites.csv" <<'PY'
import csv, sys
(t,) = [r for r in csv.DictReader(open(sys.argv[1])) if r["site_id"] == "tower"]
assert t["sky_view_factor"] == "" and t["status"] == "outside", t
PY

# Position uncertainty: the site's statistics pool its point and the free points of the pattern
# around it. Recomputed independently: the pattern's points placed here (GDAL/PROJ, the model's
# UTM zone), each probed by `canyon probe` without snapping (a point in a building is dropped),
# their errors pooled into the p50 and their sky-view factors averaged. One epoch.
one=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" "$data/city/shibuya_plateau_bridges.gpkg"
     --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz")
"$canyon" validate --sites "$tmp/sites.csv" "${one[@]}" --from 2026-04-27T19:00:00Z \
  --to 2026-04-27T19:00:00Z --position-uncertainty-m 6 --no-progress --out "$tmp/unc" \
  >/dev/null 2>&1
check "position uncertainty: exit 0" test $? -eq 0
check "position uncertainty: the pooled points are those canyon probe finds free" /usr/bin/python3 - \
  "$canyon" "$tmp/unc" "${one[@]}" <<'PY'
import csv, json, math, subprocess, sys
from osgeo import osr
canyon, out, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = {r["site_id"]: r for r in csv.DictReader(open(out + "/sites.csv"))}
s = json.load(open(out + "/summary.json"))
assert s["inputs"]["position_uncertainty_m"] == 6, s["inputs"]
wgs, utm = osr.SpatialReference(), osr.SpatialReference()
wgs.ImportFromEPSG(4326); utm.ImportFromEPSG(32654)
for r in (wgs, utm): r.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
fwd, inv = osr.CoordinateTransformation(wgs, utm), osr.CoordinateTransformation(utm, wgs)
site = rows["s2"]
lat, lon = 35.657765, 139.698302
x, y, _ = fwd.TransformPoint(lon, lat)
points = [(lat, lon, 3)]
for ring in (1, 2):
    for k in range(6):
        a = math.radians(60 * k + (30 if ring == 2 else 0))
        plon, plat, _ = inv.TransformPoint(x + 3 * ring * math.cos(a), y + 3 * ring * math.sin(a))
        points.append((plat, plon, 0))
errors, svf, elevations = [], [], []
for plat, plon, snap in points:
    p = subprocess.run([canyon, "probe", *rest, "--time", "2026-04-27T19:00:00Z", "--at",
                        "%.9f,%.9f,1.5" % (plat, plon), "--agl", "--snap-m", str(snap),
                        "--format", "json"], capture_output=True, text=True)
    if p.returncode != 0:
        assert "inside a building" in p.stderr, p.stderr
        continue
    j = json.loads(p.stdout)
    svf.append(j["receiver"]["sky_view_factor"])
    if j["fix"]["status"] == "ok":
        errors.append(j["fix"]["error_h_with_floor_m"])
        elevations += [v["el_deg"] for v in j["satellites"] if v["used"]]
assert int(site["positions"]) == len(svf) and 1 < len(svf) <= 13, (site["positions"], len(svf))
assert abs(float(site["sky_view_factor"]) - sum(svf) / len(svf)) < 6e-5, (site, svf)
errors.sort()
n = len(errors)
h = 0.5 * (n - 1)
p50 = errors[int(h)] + (h - int(h)) * (errors[min(int(h) + 1, n - 1)] - errors[int(h)])
assert abs(float(site["pred_p50_m"]) - p50) < 6e-4, (site["pred_p50_m"], p50, errors)
assert abs(float(site["nofix_frac"]) - (1 - n / len(svf))) < 6e-5, site
# The mean elevation of the satellites used, over every point's fix (sites.csv: 0.01 degree).
assert abs(float(site["pred_elev_mean_deg"]) - sum(elevations) / len(elevations)) < 6e-3, (site, elevations)
# The model's observables against the file's used_sat_mean (the only one of the three it has).
obs = s["observables"]
assert set(obs) == {"used_sat_mean"} and obs["used_sat_mean"]["prediction"] == "n_used_mean", obs
given = {r["site_id"]: r for r in csv.DictReader(open(out + "/../sites.csv"))}
pairs = [(float(r["n_used_mean"]), float(given[k]["used_sat_mean"])) for k, r in rows.items()
         if r["n_used_mean"] and given[k]["used_sat_mean"]]
a = obs["used_sat_mean"]["all"]
assert a["n"] == len(pairs) >= 3 and "auc_worst30" not in a, a
assert abs(a["bias"] - sum(p - m for p, m in pairs) / len(pairs)) < 5e-3, (a, pairs)
PY

# Sessions: a site measured for 240 s at an unknown time of a 10-minute window reports the
# percentiles of that session; the prediction is their mean over every 240-s session (3 epochs
# at 120 s: 4 sessions of the 6 epochs). Recomputed here from `canyon probe` at each epoch.
"$canyon" validate --sites "$tmp/sites.csv" "${one[@]}" --from 2026-04-27T19:00:00Z \
  --to 2026-04-27T19:10:00Z --step-s 120 --session-s 240 --no-progress --out "$tmp/ses" \
  >/dev/null 2>"$tmp/ses.err"
check "sessions: exit 0" test $? -eq 0
check "sessions of 3 epochs: a warning says so and what step would give 11" grep -qF \
  "a session of 240 s spans only 3 epoch(s) at --step-s 120: its percentiles are those of so few values; a --step-s of at most 24 s gives each session 11 or more" "$tmp/ses.err"
check "sessions: the means of the sessions' percentiles (from canyon probe), their ceiling" /usr/bin/python3 - \
  "$canyon" "$tmp/ses" "${one[@]}" <<'PY'
import csv, json, subprocess, sys
canyon, out, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = {r["site_id"]: r for r in csv.DictReader(open(out + "/sites.csv"))}
w = json.load(open(out + "/summary.json"))["window"]
assert w["session_s"] == 240 and w["epochs_per_session"] == 3 and w["epochs"] == 6, w
def pct(v, q):
    v = sorted(v); h = q * (len(v) - 1); lo = int(h)
    return v[lo] + (h - lo) * (v[min(lo + 1, len(v) - 1)] - v[lo])
for sid, (lat, lon) in {"s2": (35.657765, 139.698302), "s4": (35.657286, 139.700652)}.items():
    series = []
    for m in range(0, 11, 2):
        p = subprocess.run([canyon, "probe", *rest, "--time", "2026-04-27T19:%02d:00Z" % m, "--at",
                            "%.6f,%.6f,1.5" % (lat, lon), "--agl", "--format", "json"],
                           capture_output=True, text=True, check=True)
        f = json.loads(p.stdout)["fix"]
        series.append(f["error_h_with_floor_m"] if f["status"] == "ok" else None)
    sessions = [[e for e in series[k:k + 3] if e is not None] for k in range(4)]
    sessions = [s for s in sessions if s]
    for q, col in ((0.5, "pred_p50_m"), (0.95, "pred_p95_m")):
        want = sum(pct(s, q) for s in sessions) / len(sessions)
        assert abs(float(rows[sid][col]) - want) < 6e-4, (sid, col, rows[sid][col], want, series)
    pooled = [e for e in series if e is not None]
    print(sid, "session p95 %.3f, pooled p95 %.3f" % (float(rows[sid]["pred_p95_m"]), pct(pooled, 0.95)))
for col in ("err_p50_m", "err_p95_m"):
    c = json.load(open(out + "/summary.json"))["measured"][col]["session_ceiling"]
    assert c["draws"] == 2000 and c["n"] == 5, c
    for f in ("spearman", "auc_worst30"):
        assert -1 <= c[f]["p05"] <= c[f]["mean"] <= c[f]["p95"] <= 1, c
assert "session_ceiling" not in json.load(open(out + "/../out/summary.json"))["measured"]["err_p95_m"]
PY
"$canyon" validate --sites "$tmp/sites.csv" --store "$tmp" --session-s 300 --out "$tmp/x" >/dev/null 2>&1
check "--session-s with --store: exit 2" test $? -eq 2

# Bad sites files: exit 1, file, line and column named, nothing written.
bad() {  # bad NAME EXPECTED  (the file is $tmp/NAME.csv)
  "$canyon" validate --sites "$tmp/$1.csv" "${args[@]}" --out "$tmp/$1-out" >/dev/null 2>"$tmp/$1.err"
  local rc=$?
  check "bad sites $1: exit 1" test $rc -eq 1
  check "bad sites $1: says '$2'" grep -qF -- "$2" "$tmp/$1.err"
  check "bad sites $1: nothing written" test ! -e "$tmp/$1-out"
}
printf 'site_id,lon\ns1,139.70\n' >"$tmp/nolat.csv"
bad nolat "nolat.csv:1: no 'lat' column"
printf 'site_id,lat,lon\ns1,35.659,139.70\ns2,35.659,east\n' >"$tmp/badnum.csv"
bad badnum "badnum.csv:3: column 'lon': 'east' is not a number in [-180, 180]"
printf 'site_id,lat,lon\ns1,35.659,139.70\ns1,35.658,139.70\n' >"$tmp/dup.csv"
bad dup "dup.csv:3: duplicate site_id 's1'"
printf 'site_id,lat,lon,lat\ns1,35.659,139.70,35.1\n' >"$tmp/dupcol.csv"
bad dupcol "dupcol.csv:1: column 'lat' is given twice (columns 2 and 4)"
printf 'site_id,lat,lon,note\ns1,35.659052,139.700623,Caf\xe9\n' >"$tmp/latin1.csv"
bad latin1 "latin1.csv:2: column 4 is not UTF-8 text (byte 0xE9 at character 4)"
# A byte order mark (Excel's "CSV UTF-8") is read as the start of the file, not of site_id.
printf '\xef\xbb\xbfsite_id,lat,lon\ns1,35.659052,139.700623\n' >"$tmp/bom.csv"
"$canyon" validate --sites "$tmp/bom.csv" "${args[@]}" --out "$tmp/bom-out" >/dev/null 2>&1
check "a sites file with a UTF-8 BOM: exit 0, site s1" \
  bash -c "test $? -eq 0 && grep -q '^s1,' '$tmp/bom-out/sites.csv'"
"$canyon" validate --sites "$tmp/sites.csv" "${args[@]}" --from 2026-04-27T20:00:00Z --out "$tmp/x" >/dev/null 2>&1
check "--to before --from: exit 2" test $? -eq 2

# The next day from the same file: only with --extrapolate-h, recorded in the summary's inputs.
next=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" "$data/city/shibuya_plateau_bridges.gpkg"
      --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
      --from 2026-04-28T19:00:00Z --to 2026-04-28T19:00:00Z --no-progress)
"$canyon" validate --sites "$tmp/sites.csv" "${next[@]}" --extrapolate-h 30 --out "$tmp/next" >/dev/null 2>&1
check "next day extrapolated: exit 0" test $? -eq 0
check "next day extrapolated: fixes from 4+ satellites, extrapolate_h recorded" python3 - "$tmp/next" <<'PY'
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1] + "/sites.csv")) if r["status"] == "ok"]
assert len(rows) == 5 and all(float(r["n_used_mean"]) >= 4 for r in rows), rows
s = json.load(open(sys.argv[1] + "/summary.json"))
assert json.dumps(s).count('"extrapolate_h": 30') == 1, s
PY
"$canyon" validate --sites "$tmp/sites.csv" "${next[@]}" --out "$tmp/next0" >/dev/null 2>"$tmp/next0.err"
check "next day without extrapolation: every site in the model is 'nofix', counted as predicted" python3 - "$tmp/next0" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sites.csv")))
assert [r["status"] for r in rows] == ["nofix"] * 5 + ["outside"], rows
assert all(float(r["nofix_frac"]) == 1 and r["pred_p95_m"] == "" for r in rows[:5]), rows
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["sites"]["predicted"] == 5, s["sites"]
# Ranked (all tied as the worst), with no metres for a bias.
assert s["measured"]["err_p95_m"]["all"]["n"] == 5 and s["measured"]["err_p95_m"]["all"]["bias_m"] is None
PY
check "a nofix site is warned about with its file and line" grep -q "sites.csv:2: site s1: no fix at any of its 1 epochs" "$tmp/next0.err"

# A run of more than 1 million site-epochs (here 70 days at 1 s) is refused before any work,
# saying how to go on.
printf 'site_id,lat,lon\ns1,35.659052,139.700623\n' >"$tmp/one.csv"
"$canyon" validate --sites "$tmp/one.csv" --buildings "$data/city/shibuya_plateau_lod1.gpkg" \
  --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --from 2026-04-27T00:00:00Z \
  --to 2026-07-06T00:00:00Z --step-s 1 --no-progress --out "$tmp/month" >/dev/null 2>"$tmp/month.err"
check "70 days at 1 s: exit 1, naming the size and --yes" \
  bash -c "test $? -eq 1 && grep -q 'the run needs 6048001 site-epochs.*--yes to go ahead' '$tmp/month.err'"
check "... nothing written" test ! -e "$tmp/month"
# Issue 38's own example, a month at 1 s (2,592,001 site-epochs, ~5 h of CPU): refused too.
"$canyon" validate --sites "$tmp/one.csv" --buildings "$data/city/shibuya_plateau_lod1.gpkg" \
  --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --from 2026-04-27T00:00:00Z \
  --to 2026-05-27T00:00:00Z --step-s 1 --no-progress --out "$tmp/month30" >/dev/null 2>"$tmp/month30.err"
check "a month at 1 s: exit 1, more than 1000000, --yes named" \
  bash -c "test $? -eq 1 && grep -q 'the run needs 2592001 site-epochs.*more than 1000000.*--yes to go ahead' '$tmp/month30.err'"

# --- Each site on its own window (from, to columns; no --from/--to), the scatter statistic.
own=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" "$data/city/shibuya_plateau_bridges.gpkg"
     --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --receiver-profile smartphone-l1l5
     --step-s 5 --no-progress)
cat >"$tmp/own.csv" <<'CSV'
site_id,class,lat,lon,err_p50_m,err_p95_m,from,to
s1,open,35.659052,139.700623,2.0,9.0,2026-04-27T19:00:00Z,2026-04-27T19:01:00Z
s2,street,35.657765,139.698302,4.0,20.0,2026-04-27T20:10:00Z,2026-04-27T20:11:00Z
s3,street,35.660419,139.698613,3.0,15.0,2026-04-27T21:00:00 GPST,2026-04-27T21:01:00 GPST
s4,alley,35.657286,139.700652,6.0,30.0,2026-04-27T19:30:00Z,2026-04-27T19:31:00Z
s5,alley,35.659237,139.702675,5.0,25.0,2026-04-27T22:00:00Z,2026-04-27T22:01:00Z
CSV
"$canyon" validate --sites "$tmp/own.csv" "${own[@]}" --statistic scatter --code-noise off \
  --out "$tmp/own" >"$tmp/own.txt" 2>&1
check "own windows, scatter: exit 0" test $? -eq 0
check "own windows: 5 sites x 13 epochs, the statistic and no seed in the summary" python3 - "$tmp/own" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
w = s["window"]
assert w["sites_on_own_window"] == 5 and w["epochs_total"] == 65 and w["epochs"] == 13, w
assert w["from"].startswith("per site"), w
assert s["statistic"]["name"] == "scatter" and s["statistic"]["code_noise_seed"] is None, s["statistic"]
PY
# The scatter recomputed independently: canyon probe at s1 for each of its 13 epochs, each fix's
# east/north offset from the site (lat/lon scaled to metres: < 1 mm off over tens of metres),
# the distance from the component-wise median fix, its p50 and p95 (linear interpolation).
for k in $(seq 0 12); do
  t=$(python3 -c "import datetime as d; print((d.datetime(2026,4,27,19,0,0)+d.timedelta(seconds=5*$k)).strftime('%Y-%m-%dT%H:%M:%SZ'))")
  "$canyon" probe "${own[@]:0:5}" --receiver-profile smartphone-l1l5 --at 35.659052,139.700623,1.5 \
    --agl --time "$t" --format json >"$tmp/probe$k.json" 2>/dev/null
done
check "scatter p50/p95 of s1 equal the probe's fixes' distances from their median" python3 - "$tmp" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
east, north = [], []
for k in range(13):
    j = json.load(open(f"{d}/probe{k}.json"))
    f, r = j["fix"], j["receiver"]
    assert f["status"] == "ok", f
    R = 6378137.0 / math.sqrt(1 - 0.00669438 * math.sin(math.radians(r["lat"])) ** 2)
    east.append(math.radians(f["lon"] - r["lon"]) * R * math.cos(math.radians(r["lat"])))
    north.append(math.radians(f["lat"] - r["lat"]) * R * (1 - 0.00669438) / (1 - 0.00669438 * math.sin(math.radians(r["lat"])) ** 2))
def pct(v, q):
    v = sorted(v); h = q * (len(v) - 1); lo = math.floor(h)
    return v[lo] + (h - lo) * (v[min(lo + 1, len(v) - 1)] - v[lo])
me, mn = pct(east, 0.5), pct(north, 0.5)
dist = [math.hypot(e - me, n - mn) for e, n in zip(east, north)]
row = next(r for r in csv.DictReader(open(f"{d}/own/sites.csv")) if r["site_id"] == "s1")
assert abs(float(row["pred_p95_m"]) - pct(dist, 0.95)) < 0.005, (row["pred_p95_m"], pct(dist, 0.95))
assert abs(float(row["pred_p50_m"]) - pct(dist, 0.5)) < 0.005, (row["pred_p50_m"], pct(dist, 0.5))
assert max(dist) > 0.01, dist  # the fix does move within the minute
PY
# Code noise: one seed reproduces, another differs; the summary records the seed.
for run in a b; do
  "$canyon" validate --sites "$tmp/own.csv" "${own[@]}" --statistic scatter --out "$tmp/noise-$run" >/dev/null 2>&1
done
"$canyon" validate --sites "$tmp/own.csv" "${own[@]}" --statistic scatter --seed 2 --out "$tmp/noise-c" >/dev/null 2>&1
check "code noise: the same seed gives the same sites.csv" cmp -s "$tmp/noise-a/sites.csv" "$tmp/noise-b/sites.csv"
check "code noise: another seed changes the scatter" bash -c "! cmp -s '$tmp/noise-a/sites.csv' '$tmp/noise-c/sites.csv'"
check "code noise: on by default with scatter (seed 1 recorded), and it moves the fixes" python3 - "$tmp" <<'PY'
import csv, json, sys
d = sys.argv[1]
assert json.load(open(d + "/noise-a/summary.json"))["statistic"]["code_noise_seed"] == 1
p95 = lambda run: [r["pred_p95_m"] for r in csv.DictReader(open(f"{d}/{run}/sites.csv"))]
assert all(a != b for a, b in zip(p95("noise-a"), p95("own"))), (p95("noise-a"), p95("own"))
PY
"$canyon" validate --sites "$tmp/own.csv" "${own[@]}" --statistic scatter --session-s 30 --out "$tmp/x2" >/dev/null 2>&1
check "--statistic scatter with --session-s: exit 2" test $? -eq 2
printf 'site_id,lat,lon,from,to\ns1,35.659,139.70,2026-04-27T19:00:00Z,\n' >"$tmp/oneend.csv"
bad oneend "oneend.csv:2: give both 'from' and 'to' for the site's own window, or neither"
printf 'site_id,lat,lon,from,to\ns1,35.659,139.70,2026-04-27T19:00:00,2026-04-27T19:01:00Z\n' >"$tmp/noscale.csv"
bad noscale "noscale.csv:2: column 'from': "
printf 'site_id,lat,lon,from,to\ns1,35.659,139.70,2026-04-27T19:01:00Z,2026-04-27T19:00:00Z\n' >"$tmp/backwards.csv"
bad backwards "backwards.csv:2: 'to' is before 'from'"
printf 'site_id,lat,lon,from,to\ns1,35.659052,139.700623,2026-04-27T19:00:00Z,2026-04-27T19:01:00Z\ns2,35.657765,139.698302,,\n' >"$tmp/mixed.csv"
"$canyon" validate --sites "$tmp/mixed.csv" "${own[@]}" --out "$tmp/mixed-out" >/dev/null 2>"$tmp/mixed.err"
check "a site without a window and no --from/--to: exit 1 naming it" \
  bash -c "test $? -eq 1 && grep -q 'mixed.csv:3: site s2 has no window of its own' '$tmp/mixed.err'"

finish validate
