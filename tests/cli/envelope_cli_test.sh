#!/usr/bin/env bash
# End-to-end checks of `canyon envelope`: the CSV contract and the paper's Fig. 3 numbers.
set -u
canyon="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"
"$canyon" envelope --correlator strobe --spacing 0.2 --attenuation-db 6 --format csv >"$tmp/s.csv"
check "exit 0" test $? -eq 0
check "header" test "$(head -1 "$tmp/s.csv")" = "delay_m,error_inphase_m,error_outphase_m"
check "0 to 1.5 chips, peak 14.7 m, zero 0.2-0.8 chip" python3 - "$tmp/s.csv" <<'PY'
import csv, sys
rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
chip = 293.052
assert rows[0]["delay_m"] == 0 and abs(rows[-1]["delay_m"] - 1.5 * chip) < 0.01
assert abs(max(r["error_inphase_m"] for r in rows) - 14.7) < 0.05
assert abs(min(r["error_outphase_m"] for r in rows) + 14.7) < 0.05
assert all(abs(r["error_inphase_m"]) < 1e-3 for r in rows if 0.21 * chip <= r["delay_m"] <= 0.79 * chip)
PY
"$canyon" envelope --correlator el --spacing 0.1 --bandwidth-mhz 2 >"$tmp/b.csv"
check "band-limited el" test "$(wc -l <"$tmp/b.csv")" -gt 100
"$canyon" envelope --correlator rake >/dev/null 2>&1
check "unknown correlator exit 2" test $? -eq 2
"$canyon" envelope --spacing 3 >/dev/null 2>&1
check "spacing out of range exit 2" test $? -eq 2
# Job files: the shipped ones validate (their data paths are relative to the job file), a bad one
# is exit 1 (bad input) with file and line.
repo="$(cd "$(dirname "$0")/../.." && pwd)"
"$canyon" job check "$repo/jobs/demo.toml" >"$tmp/job.txt" 2>&1
check "demo job valid" test $? -eq 0
check "demo job units" grep -q "work units     40" "$tmp/job.txt"
"$canyon" job check "$repo/jobs/kwuntong.toml" >/dev/null 2>&1
check "kwuntong job valid" test $? -eq 0
sed 's/^heights_m = .*/heights_m = [30, 10]/' "$repo/jobs/demo.toml" >"$tmp/bad.toml"
"$canyon" job check "$tmp/bad.toml" >/dev/null 2>"$tmp/e.txt"
check "bad job exit 1" test $? -eq 1
check "bad job message" grep -q "bad.toml:14: 'grid.heights_m': heights must be strictly increasing" "$tmp/e.txt"

finish "envelope and job"
