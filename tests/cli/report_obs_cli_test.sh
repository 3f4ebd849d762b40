#!/usr/bin/env bash
# `canyon report --validation DIR` for a `validate --obs` directory, on the shared Tsim Sha Tsui
# recording: the report without a store, its six plots (valid SVG, the sky plot's points the
# tracks of satellites.csv class by class), its tables equal to summary.json, the page in
# headless Chromium, and bad validation directories refused with the file and line.
set -u
canyon="$(realpath "$1")"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
v="$data/validation/hongkong_tst_2020"

"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  --buildings "$data/city/hk_tst_gnssrums.kml" --ground-m 4 --nav "$v"/hksc155[cd].20? \
  --receiver-profile ublox-f9p --no-progress --step-s 5 --out "$tmp/val" >/dev/null 2>&1
check "validate --obs exit 0" test $? -eq 0

"$canyon" report --validation "$tmp/val" --no-progress >"$tmp/report.txt" 2>&1
check "report --validation alone: exit 0" test $? -eq 0
report="$tmp/val/report"
check "written to VALIDATION/report by default" test -s "$report/index.html"
check "six plots reported" grep -q "^plots          6$" "$tmp/report.txt"

python3 - "$tmp/val" "$report" <<'PY'
import csv, json, re, sys, xml.etree.ElementTree as ET
val, rep = sys.argv[1], sys.argv[2]
names = ["obs_sky_class", "obs_sky_cn0", "obs_residual", "obs_cn0", "obs_error_h", "obs_error_v"]
for n in names:
    ET.parse(f"{rep}/plots/{n}.svg")  # well-formed
page = open(f"{rep}/index.html", encoding="utf-8").read()
for n in names:
    assert f'src="plots/{n}.svg"' in page, n

# The class sky plot: each satellite's first signal, every ceil(n/60)-th epoch and the last;
# one filled circle per point in its class's colour, plus one in the legend.
rows = list(csv.DictReader(open(f"{val}/satellites.csv")))
first, count, seen, expected = {}, {}, {}, {}
for r in rows:
    first.setdefault(r["sat"], r["signal"])
for r in rows:
    if first[r["sat"]] == r["signal"]:
        count[r["sat"]] = count.get(r["sat"], 0) + 1
for r in rows:
    if first[r["sat"]] != r["signal"]:
        continue
    k = seen.get(r["sat"], 0); seen[r["sat"]] = k + 1
    n = count[r["sat"]]; stride = max(1, -(-n // 60))
    if k % stride == 0 or k + 1 == n:
        expected[r["pred_class"]] = expected.get(r["pred_class"], 0) + 1
svg = open(f"{rep}/plots/obs_sky_class.svg").read()
def fills(hexcol):
    # cairo writes colours as percentages with up to six decimals, trailing zeros dropped
    rgb = [int(hexcol[i:i + 2], 16) / 255 * 100 for i in (1, 3, 5)]
    text = ",".join(("%f" % c).rstrip("0").rstrip(".") + "%" for c in rgb)
    return svg.count("fill:rgb(%s)" % text)
colours = {"los": "#1a9850", "multipath": "#fdae61", "nlos": "#d73027", "diffracted": "#8073ac",
           "blocked": "#525252"}
for cls, col in colours.items():
    got = fills(col) - 1  # the legend's
    assert got == expected.get(cls, 0), (cls, got, expected)
assert sum(expected.values()) > 500, expected

# The tables hold summary.json's figures.
s = json.load(open(f"{val}/summary.json"))
a = s["satellites"]["all"]
def row(table_class, first_cell):
    t = re.search(r'<table class="metrics %s">(.*?)</table>' % table_class, page, re.S).group(1)
    for tr in re.findall(r"<tr>(.*?)</tr>", t, re.S):
        cells = [re.sub("<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", tr)]
        if cells and cells[0] == first_cell:
            return cells
    raise AssertionError((table_class, first_cell))
vis = row("obs-visibility", "all")
assert int(vis[2]) == a["visibility"]["pred_path_tracked"], vis
assert abs(float(vis[8]) - a["visibility"]["balanced_accuracy"]) < 0.0005 + 1e-12, vis
assert abs(float(vis[9]) - a["reception"]["balanced_accuracy"]) < 0.0005 + 1e-12, vis
assert abs(float(vis[10]) - a["cn0_auc_los_vs_nlos"]) < 0.0005 + 1e-12, vis
for letter in s["satellites"]["by_system"]:
    row("obs-visibility", letter)
for cls, c in a["classes"].items():
    cells = row("obs-classes", cls)
    assert int(cells[2]) == c["tracked"], (cls, cells)
    if c["residual_m"]["n"]:
        assert abs(float(cells[7]) - c["residual_m"]["median"]) < 0.005 + 1e-12, (cls, cells)
fix = row("obs-fix", "horizontal")
assert abs(float(fix[2]) - s["fix_errors"]["horizontal"]["meas_median_m"]) < 0.005 + 1e-12, fix
PY
check "plots are valid SVG; sky points per class as satellites.csv; tables equal summary.json" \
  test $? -eq 0

chrome=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -n "$chrome" ]; then
  "$chrome" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$tmp/profile" \
    --enable-logging=stderr --v=0 --window-size=1300,2000 --screenshot="$tmp/shot.png" \
    "file://$report/index.html" >/dev/null 2>"$tmp/chrome.err"
  check "browser: screenshot taken" test -s "$tmp/shot.png"
  check "browser: no console messages" bash -c "! grep -q ':CONSOLE' '$tmp/chrome.err'"
  check "browser: the page is not blank" python3 - "$tmp/shot.png" <<'PY'
import json, subprocess, sys
info = json.loads(subprocess.check_output(["gdalinfo", "-json", "-stats", sys.argv[1]], stderr=subprocess.DEVNULL))
assert all(b["stdDev"] > 20 for b in info["bands"][:3]), [b["stdDev"] for b in info["bands"]]
PY
else
  echo "SKIPPED browser checks: no Chromium on this machine"
fi

# Bad inputs.
"$canyon" report >/dev/null 2>"$tmp/none.err"
check "neither --store nor --validation: exit 2" test $? -eq 2
"$canyon" report --plan "$tmp" --validation "$tmp/val" >/dev/null 2>&1
check "--plan without --store: exit 2" test $? -eq 2
mkdir -p "$tmp/empty"
"$canyon" report --validation "$tmp/empty" --out "$tmp/r1" >/dev/null 2>"$tmp/empty.err"
check "a folder without summary.json: exit 1 naming it" \
  bash -c "test $? -eq 1 && grep -q 'empty/summary.json' '$tmp/empty.err'"
cp -r "$tmp/val" "$tmp/bad"
rm -rf "$tmp/bad/report"
sed -i '3s/,[0-9.]*,\([a-z]*\),/,x1,\1,/' "$tmp/bad/satellites.csv"
"$canyon" report --validation "$tmp/bad" --out "$tmp/r2" >/dev/null 2>"$tmp/bad.err"
check "a field that is not a number: exit 1 naming satellites.csv and line 3" \
  bash -c "test $? -eq 1 && grep -q 'satellites.csv:3: el_deg: not a number' '$tmp/bad.err'"
cp "$tmp/val/satellites.csv" "$tmp/bad/satellites.csv"
sed -i '1s/,residual_m,/,resid,/' "$tmp/bad/satellites.csv"
"$canyon" report --validation "$tmp/bad" --out "$tmp/r3" >/dev/null 2>"$tmp/bad2.err"
check "a missing column: exit 1 naming it" \
  bash -c "test $? -eq 1 && grep -q \"satellites.csv:1: no 'residual_m' column\" '$tmp/bad2.err'"

# With an error model (issue 40): the Stanford diagram, its counts those of epochs.csv.
"$canyon" errormodel fit --validation "$tmp/val" --out "$tmp/model.toml" >/dev/null 2>&1
"$canyon" validate --obs "$v/2020_06_03_TST_03.obs" --at 22.299915404,114.177707462,4.89 \
  --buildings "$data/city/hk_tst_gnssrums.kml" --ground-m 4 --nav "$v"/hksc155[cd].20? \
  --receiver-profile ublox-f9p --no-progress --step-s 5 --error-model "$tmp/model.toml" \
  --alert-limit-m 200 --out "$tmp/int" >/dev/null 2>&1
"$canyon" report --validation "$tmp/int" --no-progress >"$tmp/int.txt" 2>&1
check "report of an --error-model run: seven plots" grep -q "^plots          7$" "$tmp/int.txt"
check "Stanford diagram: valid SVG, counts equal epochs.csv's" python3 - "$tmp/int" <<'PY'
import csv, re, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
ET.parse(d + "/report/plots/obs_stanford.svg")
rows = [r for r in csv.DictReader(open(d + "/epochs.csv")) if r["hpl_m"]]
hpl = [float(r["hpl_m"]) for r in rows]
err = [float(r["int_h_error_m"]) for r in rows]
html = open(d + "/report/index.html").read()
m = re.search(r"(\d+) epochs with a protection level.*?: (\d+) normal operation, (\d+) "
              r"unavailable.*?, (\d+) misleading.*?, (\d+) hazardous", html)
assert m, "no Stanford caption"
n, normal, unavail, mi, hmi = map(int, m.groups())
assert n == len(rows)
assert unavail == sum(h > 200 for h in hpl)
assert mi == sum(e > h for e, h in zip(err, hpl))
assert hmi == sum(e > h and h <= 200 for e, h in zip(err, hpl))
assert normal == sum(e <= h and h <= 200 for e, h in zip(err, hpl))
PY

finish report_obs
