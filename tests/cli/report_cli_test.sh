#!/usr/bin/env bash
# `canyon report` on the demo fixture (store + plan): the folder it writes, its tables against
# metrics.csv, and the page opened in headless Chromium — loaded with no console errors, every
# image present and not blank, a screenshot. Exit 77 (skipped) only when Chromium is missing.
set -u
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
fixture="$(realpath "$3")"
data="$4"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

# Written beside the fixture (build/release/tests/demo-fixture/report/index.html) and kept: the
# README's test command ends with the demo's report on disk, as the demo command does.
report="$fixture/report"
rm -rf "$report"
# A validation directory (canyon validate --store) at the manifest's start points with made-up
# "measured" errors (never the shared measured sites), for the report's validation section.
python3 - "$repo/jobs/demo-manifest.csv" >"$tmp/sites.csv" <<'PY'
import csv, sys
print("site_id,class,lat,lon,err_p50_m,err_p95_m,used_sat_mean,cn0_mean_dbhz,elev_mean_deg")
for k, r in enumerate(csv.DictReader(open(sys.argv[1]))):
    print("%s,%s,%s,%s,%.1f,%.1f,%d,%.1f,%.1f" % (r["id"], ("open", "street", "alley")[k % 3], r["start_lat"],
                                     r["start_lon"], 1 + k % 4, 5 + (k * 7) % 30, 10 + (k * 5) % 17,
                                     30 + (k * 3) % 11, 35 + (k * 11) % 25))
PY
"$canyon" validate --sites "$tmp/sites.csv" --store "$fixture/store" --out "$tmp/validation" \
  --no-progress >/dev/null 2>"$tmp/validate.err"
check "validate --store for the report: exit 0" test $? -eq 0
"$canyon" report --store "$fixture/store" --plan "$fixture/plan" --validation "$tmp/validation" \
  --out "$report" >"$tmp/report.out" 2>"$tmp/report.err"
check "report: exit 0" test $? -eq 0
check "report: says where it is" grep -q "^report *$report/index.html" "$tmp/report.out"
check "report: 10 heights x 2 maps" grep -q "^maps *20$" "$tmp/report.out"
check "report: progress on stderr" grep -q "canyon report: maps: 10 height layer(s)" "$tmp/report.err"
# The slot by an instant with an offset, as sample and plan take it (issue 39: report compared
# it as text and refused it); one in no slot is bad input naming the published ones.
"$canyon" report --store "$fixture/store" --slot "2026-04-27T16:30:00+02:00" --out "$tmp/slot-report" \
  --no-progress >"$tmp/slot-report.out" 2>&1
check "report --slot at +02:00: the 14-15 UTC slot" grep -q "^slot *20260427T140000Z$" "$tmp/slot-report.out"
"$canyon" report --store "$fixture/store" --slot "2026-04-27T15:00:20 GPST" --out "$tmp/slot-none" \
  >/dev/null 2>"$tmp/slot-none.err"
check "report --slot after the slot (GPST): exit 1 naming the published slot" \
  test $? -eq 1 -a "$(grep -c 'published: 20260427T140000Z' "$tmp/slot-none.err")" -eq 1
"$canyon" report --store "$fixture/store" --slot tomorrow --out "$tmp/slot-bad" >/dev/null 2>&1
check "report --slot tomorrow: exit 2" test $? -eq 2
check "report: the error maps say what they show (the p95 band, not the worst error)" bash -c "grep -c \"horizontal error, p95 over the slot.s epochs (m)</figcaption>\" \"$report/index.html\" | grep -qx 10 && ! grep -q \"worst horizontal\" \"$report/index.html\""

check "every map is a paletted PNG of the right size, not blank; every plot is SVG" python3 - "$report" <<'PY'
import glob, json, subprocess, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
pngs = sorted(glob.glob(d + "/maps/*.png"))
assert len(pngs) == 20, len(pngs)
for p in pngs:
    info = json.loads(subprocess.check_output(["gdalinfo", "-json", "-hist", p], stderr=subprocess.DEVNULL))
    assert info["driverShortName"] == "PNG", p
    w, h = info["size"]
    assert max(w, h) == 640, (p, w, h)  # --max-px default
    band = info["bands"][0]
    assert band.get("colorInterpretation") == "Palette" and "colorTable" in band, p  # paletted
    counts = band["histogram"]["buckets"]
    used = [c for c in counts if c > 0]
    # Not blank: several colours (classes, obstacles, outlines), none covering 99 % of it.
    assert len(used) >= 3 and max(used) < 0.99 * w * h, (p, len(used), max(used) / (w * h))
svgs = sorted(glob.glob(d + "/plots/*.svg"))
names = {s.split("/")[-1] for s in svgs}
assert {"envelope.svg", "sky.svg", "ka_sweep.svg"} <= names and len(svgs) == 3 + 23 + 4, sorted(names)
for col in ("err_p50_m", "err_p95_m"):
    assert {"validation_%s_scatter.svg" % col, "validation_%s_roc.svg" % col} <= names, names
for s in svgs:
    root = ET.parse(s).getroot()
    assert root.tag.endswith("svg"), s
    assert sum(1 for _ in root.iter()) > 20, s  # drawn, not an empty canvas
PY

check "validation tables hold summary.json's figures; its AUC is the ROC's area from sites.csv" python3 - "$report/index.html" "$tmp/validation" <<'PY'
import csv, json, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
summary = json.load(open(sys.argv[2] + "/summary.json"))
rows = list(csv.DictReader(open(sys.argv[2] + "/sites.csv")))
assert 'id="validation"' in page and 'href="#validation"' in page
for col, entry in summary["measured"].items():
    m = re.search(r'<table class="metrics validation" data-validation="%s">(.*?)</table>' % col, page, re.S)
    assert m, col
    cells = re.findall(r"<tr><td class=\"text\">([^<]*)</td>((?:<td>[^<]*</td>)+)</tr>", m.group(1))
    table = {name: re.findall(r"<td>([^<]*)</td>", rest) for name, rest in cells}
    want = [("all", entry["all"])] + list(entry["by_class"].items())
    assert [n for n, _ in want] == list(table), (list(table), want)
    for name, a in want:
        got = table[name]
        assert int(got[0]) == a["n"], (name, got, a)
        for i, key, dec in ((1, "spearman", 2), (3, "auc_worst30", 2), (4, "bias_m", 1)):
            if a[key] is None:
                assert got[i] == "&ndash;", (name, key, got)
            else:
                assert abs(float(got[i]) - a[key]) <= 0.5 * 10 ** -dec + 1e-12, (name, key, got, a)
        for i, key in ((6, "spearman_ci95"), (7, "auc_worst30_ci95")):
            if a[key] is None:
                assert got[i] == "&ndash;", (name, key, got)
            else:
                lo, hi = (float(t) for t in got[i].split(" to "))
                assert abs(lo - a[key][0]) <= 0.005 + 1e-12 and abs(hi - a[key][1]) <= 0.005 + 1e-12, (name, key, got, a)
    # AUC recomputed here: Mann-Whitney over the worst ceil(0.3 n) measured sites.
    pred = entry["prediction"]
    pairs = [(float(r[pred]), float(r[col])) for r in rows if r[pred] and r[col]]
    if entry["all"]["auc_worst30"] is not None:
        k = max(1, -(-3 * len(pairs) // 10))
        cut = sorted((m for _, m in pairs), reverse=True)[k - 1]
        pos = [p for p, m in pairs if m >= cut]
        neg = [p for p, m in pairs if m < cut]
        auc = sum(1.0 if x > y else 0.5 if x == y else 0.0 for x in pos for y in neg) / (len(pos) * len(neg))
        assert abs(auc - entry["all"]["auc_worst30"]) < 1e-9, (auc, entry["all"])
# The measurement's own other columns: each measured percentile ranks the other, in a table of
# summary.json's figures on the prediction's sites.
own = summary["baselines"]["measured_columns"]["measured"]
assert set(own) == set(summary["measured"]) == {"err_p50_m", "err_p95_m"}, own
for col, by_column in own.items():
    m = re.search(r'<table class="metrics validation-own" data-validation="%s">(.*?)</table>' % col, page, re.S)
    assert m, col
    cells = re.findall(r"<tr><td class=\"text\">([^<]*)</td>((?:<td>[^<]*</td>)+)</tr>", m.group(1))
    others = [c for c in ("err_p50_m", "err_p95_m") if c != col] + ["used_sat_mean", "cn0_mean_dbhz", "elev_mean_deg"]
    assert [n for n, _ in cells] == list(by_column) == others, cells
    for name, rest in cells:
        got, a = re.findall(r"<td>([^<]*)</td>", rest), by_column[name]["on_predicted_sites"]
        assert int(got[0]) == a["n"] and got[4] == got[5] == "&ndash;", (got, a)
        for i, key in ((1, "spearman"), (2, "kendall"), (3, "auc_worst30")):
            assert abs(float(got[i]) - a[key]) <= 0.005 + 1e-12, (col, name, key, got, a)
PY

check "tables hold the numbers of metrics.csv; Table 3 means recomputed" python3 - "$report/index.html" "$fixture/plan/metrics.csv" <<'PY'
import csv, sys
from html.parser import HTMLParser

class Tables(HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows, self.t3, self.table, self.row, self.cell = [], {}, None, None, None
    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "table":
            self.table = (a.get("class"), a.get("data-request"))
        elif tag == "tr" and self.table:
            self.row = {"_planner": a.get("data-planner"), "_cells": []}
        elif tag == "td" and self.row is not None:
            self.cell = [a.get("data-col"), ""]
    def handle_data(self, data):
        if self.cell is not None:
            self.cell[1] += data
    def handle_endtag(self, tag):
        if tag == "td" and self.cell is not None:
            self.row["_cells"].append(tuple(self.cell)); self.cell = None
        elif tag == "tr" and self.row is not None:
            if self.table[0] == "metrics" and self.row["_cells"]:
                r = {k: v for k, v in self.row["_cells"]}; r["id"] = self.table[1]; self.rows.append(r)
            elif self.table[0] == "table3" and self.row["_planner"]:
                self.t3[self.row["_planner"]] = [v for _, v in self.row["_cells"]]
            self.row = None
        elif tag == "table":
            self.table = None

p = Tables(); p.feed(open(sys.argv[1], encoding="utf-8").read())
metrics = list(csv.DictReader(open(sys.argv[2])))
assert len(p.rows) == len(metrics), (len(p.rows), len(metrics))
for m, r in zip(metrics, p.rows):
    assert r["id"] == m["id"], (r, m)
    for col in ("planner", "height_m", "status", "distance_m", "horizontal_m", "mean_error_m", "max_error_m", "mean_cp", "p_h"):
        assert r[col] == m[col], (m["id"], col, r[col], m[col])
    assert (r["chosen"] == "\u2713") == (m["chosen"] == "1"), (m["id"], r["chosen"])
for planner, cells in p.t3.items():
    chosen = [m for m in metrics if m["planner"] == planner and m["chosen"] == "1" and m["status"] == "ok"]
    assert int(cells[1]) == len(chosen), (planner, cells)
    mean = lambda k: sum(float(m[k]) for m in chosen) / len(chosen)
    assert abs(float(cells[2]) - mean("distance_m")) <= 0.05, (planner, cells)
    assert abs(float(cells[3]) - mean("mean_error_m")) <= 0.05, (planner, cells)
    assert abs(float(cells[4]) - mean("mean_cp")) <= 0.005, (planner, cells)
assert set(p.t3) == {"proposed", "conventional", "potential"}, p.t3
print("  %d metrics rows and %d Table-3 rows match metrics.csv" % (len(p.rows), len(p.t3)))
PY

check "comparison and ka-sweep tables hold comparison.csv and ka_sweep.csv" python3 - "$report/index.html" "$fixture/plan" <<'PY'
import csv, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
comp = list(csv.DictReader(open(sys.argv[2] + "/comparison.csv")))
sweep = list(csv.DictReader(open(sys.argv[2] + "/ka_sweep.csv")))
rows = 0
for basis in ("height", "chosen"):
    t = re.search(r'<table class="comparison" data-basis="%s">(.*?)</table>' % basis, page, re.S).group(1)
    for tr in re.findall(r'<tr data-planner="([^"]*)" data-height="([^"]*)">(.*?)</tr>', t, re.S):
        planner, height, cells = tr
        c = {k: v for k, v in re.findall(r'<td data-col="([^"]+)">([^<]*)</td>', cells)}
        want = [r for r in comp if r["basis"] == basis and r["planner"] == planner and r["height_m"] == height]
        assert len(want) == 1, (basis, planner, height)
        for k, v in c.items():
            assert want[0][k] == v, (basis, planner, height, k, v, want[0][k])
        rows += 1
assert rows == len(comp), (rows, len(comp))
t = re.search(r'<table class="ka-sweep">(.*?)</table>', page, re.S).group(1)
got = [dict(re.findall(r'<td data-col="([^"]+)">([^<]*)</td>', tr)) for tr in re.findall(r"<tr>(.*?)</tr>", t, re.S)[1:]]
assert got == [dict(r) for r in sweep], (got[:2], sweep[:2])
assert 'src="plots/ka_sweep.svg"' in page
print("  %d comparison rows and %d ka-sweep rows as in the CSV files" % (rows, len(got)))
PY

check "differences against conventional: absolute with interval, relative only within +-100 %" python3 - "$report/index.html" "$fixture/plan/paired.csv" <<'PY'
import csv, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
paired = list(csv.DictReader(open(sys.argv[2])))
sign = lambda s: s if s.startswith("-") else "+" + s
checked = with_rel = 0
for basis in ("height", "chosen"):
    t = re.search(r'<table class="comparison" data-basis="%s">(.*?)</table>' % basis, page, re.S).group(1)
    for tr in re.findall(r'<tr data-planner="([^"]+)" data-height="([^"]+)">(.*?)</tr>', t, re.S):
        planner, height, cells = tr
        if planner == "conventional":
            continue
        diffs = re.findall(r"<td>([^<]*)</td>", cells)[-3:]
        for metric, cell in zip(("distance_m", "mean_error_m", "mean_cp"), diffs):
            p = next(r for r in paired if r["basis"] == basis and r["height_m"] == height
                     and r["planner"] == planner and r["metric"] == metric)
            unit = "" if metric == "mean_cp" else " m"
            want = "%s%s [%s, %s]" % (sign(p["mean_difference"]), unit, sign(p["difference_low"]), sign(p["difference_high"]))
            if p["relative_pct"] and abs(float(p["relative_pct"])) <= 100:
                want += " (%s %%)" % sign(p["relative_pct"])
                with_rel += 1
            assert cell == want, (basis, planner, metric, cell, want)
            checked += 1
assert checked > 0
print("  %d difference cells, %d with a relative figure" % (checked, with_rel))
PY
check "the report is self-contained: relative links only, no script, no network" python3 - "$report/index.html" <<'PY'
import re, sys
html = open(sys.argv[1], encoding="utf-8").read()
assert "<script" not in html.lower()
links = re.findall(r'(?:src|href)="([^"]+)"', html)
assert links and all(not re.match(r"^[a-z]+:", l) and not l.startswith("/") for l in links), links
PY

# A bad plan directory: a clear error naming the file, non-zero exit.
mkdir -p "$tmp/badplan"
printf 'id,planner\nD01,proposed,extra\n' >"$tmp/badplan/metrics.csv"
echo '{"type":"FeatureCollection","features":[]}' >"$tmp/badplan/routes.geojson"
"$canyon" report --store "$fixture/store" --plan "$tmp/badplan" --out "$tmp/bad" >/dev/null 2>"$tmp/bad.err"
check "bad metrics.csv: exit 1" test $? -eq 1
check "bad metrics.csv: names file and line" grep -q "badplan/metrics.csv:2: 3 fields, the header has 2" "$tmp/bad.err"

# A validation from the city model (probe mode) has the sky-view proxy: the report sets it beside
# the prediction, its figures those of summary.json's baselines, its ROC curve in the plot. With
# sessions (--session-s), the one-session ceiling's table holds summary.json's figures too.
"$canyon" validate --sites "$tmp/sites.csv" --buildings "$data/city/manhattan_ues_osm.geojson" \
  --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --from 2026-04-27T14:00:00Z \
  --to 2026-04-27T14:10:00Z --step-s 300 --session-s 300 --out "$tmp/validation-probe" \
  --no-progress >/dev/null 2>"$tmp/validate-probe.err"
check "validate from the city model: exit 0" test $? -eq 0
"$canyon" report --store "$fixture/store" --validation "$tmp/validation-probe" \
  --out "$tmp/report-proxy" >/dev/null 2>"$tmp/report-proxy.err"
check "report with the sky-view proxy: exit 0" test $? -eq 0
check "proxy and ceiling tables hold summary.json's figures; the ROC plot has the proxy's curve" python3 - \
  "$tmp/report-proxy" "$tmp/validation-probe" <<'PY'
import json, re, sys, xml.etree.ElementTree as ET
page = open(sys.argv[1] + "/index.html", encoding="utf-8").read()
base = json.load(open(sys.argv[2] + "/summary.json"))["baselines"]["sky_view"]["measured"]
assert set(base) == {"err_p50_m", "err_p95_m"}, base.keys()
for col, entry in base.items():
    m = re.search(r'<table class="metrics validation-proxy" data-validation="%s">(.*?)</table>' % col,
                  page, re.S)
    assert m, col
    rows = re.findall(r"<tr><td class=\"text\">[^<]*</td>((?:<td>[^<]*</td>)+)</tr>", m.group(1))
    assert len(rows) == 2, rows
    for cells, a in zip(rows, (entry["on_predicted_sites"], entry["all"])):
        got = re.findall(r"<td>([^<]*)</td>", cells)
        assert int(got[0]) == a["n"] and got[4] == got[5] == "&ndash;", (got, a)
        for i, key in ((1, "spearman"), (3, "auc_worst30")):
            if a[key] is None:
                assert got[i] == "&ndash;", (key, got)
            else:
                assert abs(float(got[i]) - a[key]) <= 0.005 + 1e-12, (key, got, a)
    # Cairo draws text as glyphs: the proxy's curve is found by its colour (#4575b4), drawn as
    # the curve and its legend line.
    svg = open(sys.argv[1] + "/plots/validation_%s_roc.svg" % col, encoding="utf-8").read()
    ET.fromstring(svg)
    assert svg.count("stroke:rgb(27.058824%,45.882353%,70.588235%)") == 2, col
# The model's observables against the file's: one row each, summary.json's figures.
obs = json.load(open(sys.argv[2] + "/summary.json"))["observables"]
assert list(obs) == ["used_sat_mean", "cn0_mean_dbhz", "elev_mean_deg"], obs
m = re.search(r'<table class="metrics validation-observables">(.*?)</table>', page, re.S)
assert m
rows = re.findall(r"<tr><td class=\"text\">([^<]*)</td><td class=\"text\">([^<]*)</td>((?:<td>[^<]*</td>)+)", m.group(1))
assert [(r[0], r[1]) for r in rows] == [(k, o["prediction"]) for k, o in obs.items()], rows
for (name, _, cells), o in zip(rows, obs.values()):
    got, a = re.findall(r"<td>([^<]*)</td>", cells), o["all"]
    assert int(got[0]) == a["n"] > 0, (got, a)
    for i, key, dec in ((1, "spearman", 2), (2, "kendall", 2), (4, "bias", 1), (5, "rmse", 1)):
        if a[key] is None:
            assert got[i] == "&ndash;", (name, key, got)
        else:
            assert abs(float(got[i]) - a[key]) <= 0.5 * 10 ** -dec + 1e-12, (name, key, got, a)
measured = json.load(open(sys.argv[2] + "/summary.json"))["measured"]
assert "each predicted percentile is the mean of the 300-s sessions' own" in page
for col, entry in measured.items():
    c = entry["session_ceiling"]
    m = re.search(r'<table class="metrics validation-ceiling" data-validation="%s">(.*?)</table>' % col,
                  page, re.S)
    assert m, col
    rows = re.findall(r"<tr><td class=\"text\">([^<]*)</td>((?:<td>[^<]*</td>)+)</tr>", m.group(1))
    assert [r[0] for r in rows] == ["Spearman", "AUC worst 30 %"], rows
    for (label, cells), key in zip(rows, ("spearman", "auc_worst30")):
        got = re.findall(r"<td>([^<]*)</td>", cells)
        assert int(got[0]) == c["n"], (got, c)
        for i, value in ((1, entry["all"][key]), (2, c[key]["mean"]), (3, c[key]["p05"]),
                         (4, c[key]["p95"])):
            if value is None:
                assert got[i] == "&ndash;", (key, got)
            else:
                assert abs(float(got[i]) - value) <= 0.005 + 1e-12, (key, i, got, c)
PY

# --- the page in a real browser
chrome=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$chrome" ]; then
  echo "SKIPPED browser checks: no Chromium on this machine (scripts/setup installs Debian's chromium)"
  finish report
  exit 77
fi
flags=(--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking
  --disable-component-update --disable-sync)
# 1. The report as written: any console message at all is a failure (the page has no script,
#    so one would come from the browser: a missing file, a blocked resource).
"$chrome" "${flags[@]}" --user-data-dir="$tmp/profile1" --enable-logging=stderr --v=0 \
  --window-size=1400,2200 --screenshot="$tmp/screenshot.png" "file://$report/index.html" \
  >/dev/null 2>"$tmp/chrome1.err"
check "browser: screenshot taken" test -s "$tmp/screenshot.png"
check "browser: no console messages" bash -c "! grep -q ':CONSOLE' '$tmp/chrome1.err'"
check "browser: screenshot is not blank" python3 - "$tmp/screenshot.png" <<'PY'
import json, subprocess, sys
info = json.loads(subprocess.check_output(["gdalinfo", "-json", "-stats", sys.argv[1]], stderr=subprocess.DEVNULL))
assert info["size"] == [1400, 2200], info["size"]
assert all(b["stdDev"] > 20 for b in info["bands"][:3]), [b["stdDev"] for b in info["bands"]]
PY
cp "$tmp/screenshot.png" "$fixture/report-screenshot.png"  # for the README (docs/report.png)

# 2. The same page with a probe added in <head> (a copy, beside the original so relative links
#    hold): it records load errors and console errors, then, once loaded, checks every image
#    decoded and is not one flat colour, and writes the verdict into the DOM that --dump-dom
#    prints.
python3 - "$report/index.html" "$report/probe.html" <<'PY'
import sys
probe = r"""<script>
var problems = [];
window.addEventListener('error', function (e) {
  problems.push('load error: ' + (e.target && (e.target.src || e.target.href) || e.message));
}, true);
var origError = console.error;
console.error = function () { problems.push('console.error: ' + Array.from(arguments).join(' ')); };
window.addEventListener('load', function () {
  var imgs = Array.from(document.images), ok = 0;
  imgs.forEach(function (img) {
    if (!img.complete || img.naturalWidth === 0) { problems.push('not loaded: ' + img.src); return; }
    var c = document.createElement('canvas');
    c.width = Math.min(img.naturalWidth, 400); c.height = Math.min(img.naturalHeight, 400);
    var g = c.getContext('2d'); g.drawImage(img, 0, 0, c.width, c.height);
    var d = g.getImageData(0, 0, c.width, c.height).data, seen = {}, n = 0;
    for (var i = 0; i < d.length; i += 4 * 7) { var k = d[i] + ',' + d[i+1] + ',' + d[i+2]; if (!seen[k]) { seen[k] = 1; n++; } }
    if (n < 3) problems.push('blank: ' + img.src + ' (' + n + ' colours)'); else ok++;
  });
  var pre = document.createElement('pre'); pre.id = 'probe';
  pre.textContent = 'IMAGES ' + imgs.length + ' OK ' + ok + ' TABLES ' + document.querySelectorAll('table').length + '\n' + problems.join('\n');
  document.body.appendChild(pre);
});
</script>"""
html = open(sys.argv[1], encoding="utf-8").read().replace("<head>", "<head>\n" + probe, 1)
open(sys.argv[2], "w", encoding="utf-8").write(html)
PY
"$chrome" "${flags[@]}" --user-data-dir="$tmp/profile2" --allow-file-access-from-files \
  --virtual-time-budget=15000 --dump-dom "file://$report/probe.html" >"$tmp/dom.html" 2>/dev/null
rm -f "$report/probe.html"
python3 - "$tmp/dom.html" >"$tmp/probe.txt" <<'PY'
import html, re, sys
m = re.search(r'<pre id="probe">(.*?)</pre>', open(sys.argv[1], encoding="utf-8").read(), re.S)
print(html.unescape(m.group(1)) if m else "NO PROBE OUTPUT")
PY
sed 's/^/  /' "$tmp/probe.txt" | head -8
check "browser: the probe ran" grep -q "^IMAGES " "$tmp/probe.txt"
check "browser: all 50 images loaded and not blank" grep -q "^IMAGES 50 OK 50 " "$tmp/probe.txt"
check "browser: no load or console errors" test "$(grep -c . "$tmp/probe.txt")" -eq 1
check "browser: the tables are in the DOM (summary, Tables 3-5, 23 requests, 2 validation, 2 of the measurement's own columns, run facts; no observables: a store has none)" grep -q "TABLES 32$" "$tmp/probe.txt"
finish report
