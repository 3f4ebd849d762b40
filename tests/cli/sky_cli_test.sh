#!/usr/bin/env bash
# End-to-end checks of `canyon sky`: output contract, exit codes and error messages.
set -u
canyon="$1"
data="$2/gnss"
schema="$(cd "$(dirname "$0")/../.." && pwd)/schemas/sky.schema.json"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

# CSV contract: header columns in order; az/el empty without --at.
"$canyon" sky --nav "$data/brdc1820.10n" --time 2010-07-01T06:00:00Z --format csv \
  >"$tmp/out.csv" 2>"$tmp/err.txt"
check "csv exit 0" test $? -eq 0
check "csv header" test "$(head -1 "$tmp/out.csv")" = "sat,source,x_m,y_m,z_m,clock_s,az_deg,el_deg,age_h"
check "csv rows" test "$(tail -n +2 "$tmp/out.csv" | wc -l)" -ge 25
check "no az/el without --at" test -z "$(tail -n +2 "$tmp/out.csv" | awk -F, '$7!="" || $8!=""')"
check "G01 screened and reported" grep -q "G01 record at .* screened out" "$tmp/err.txt"
check "unavailable satellites named" grep -q "G25: all" "$tmp/err.txt"

# With --at and --mask only satellites at or above the mask are listed.
"$canyon" sky --nav "$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --time 2026-04-27T12:00:00Z \
  --at 40.7736,-73.9566,30 --mask 15 --format csv >"$tmp/mask.csv" 2>/dev/null
check "mask exit 0" test $? -eq 0
check "all above mask" test -z "$(tail -n +2 "$tmp/mask.csv" | awk -F, '$8 < 15')"
check "several systems" test "$(tail -n +2 "$tmp/mask.csv" | cut -c1 | sort -u | wc -l)" -ge 4

# JSON parses and carries the same satellites.
"$canyon" sky --nav "$data/brdc1820.10n" --time 2010-07-01T06:00:00Z --format json \
  >"$tmp/out.json" 2>/dev/null
check "json valid" python3 -c "import json,sys; d=json.load(open('$tmp/out.json')); sys.exit(0 if len(d['satellites'])==$(($(wc -l <"$tmp/out.csv") - 1)) else 1)"

check "json matches schemas/sky.schema.json" /usr/bin/python3 -c "
import json, jsonschema
jsonschema.validate(json.load(open('$tmp/out.json')), json.load(open('$schema')))"
"$canyon" sky --nav "$data/brdc1820.10n" --time 2010-07-01T06:00:00Z --at 40.77,-73.96,30 \
  --format json >"$tmp/at.json" 2>/dev/null
check "json with observer matches schema" /usr/bin/python3 -c "
import json, jsonschema
jsonschema.validate(json.load(open('$tmp/at.json')), json.load(open('$schema')))"

# Almanac input is detected from content, whatever the name.
cp "$data/almanac.yuma.week0132.147456.txt" "$tmp/nav.rnx"
"$canyon" sky --nav "$tmp/nav.rnx" --time 2021-10-19T00:00:00Z --format csv >"$tmp/alm.csv" 2>/dev/null
check "almanac source column" test "$(tail -n +2 "$tmp/alm.csv" | cut -d, -f2 | sort -u)" = "almanac"

# Bad input: non-zero exit, message names file and line.
head -n 19 "$data/brdc1820.10n" >"$tmp/trunc.10n"
"$canyon" sky --nav "$tmp/trunc.10n" --time 2010-07-01T06:00:00Z >"$tmp/o.txt" 2>"$tmp/e.txt"
rc=$?
check "truncated exit 1" test $rc -eq 1
check "truncated message" grep -q "trunc.10n:19: truncated record" "$tmp/e.txt"
check "no partial output" test ! -s "$tmp/o.txt"
"$canyon" sky --nav "$data/brdc1820.10n" --time 2010-07-01T06:00:00 >/dev/null 2>"$tmp/e.txt"
check "time without scale exit 2" test $? -eq 2
check "time message" grep -q "append 'Z'" "$tmp/e.txt"
"$canyon" sky --nav "$data/brdc1820.10n" --time 2010-07-01T06:00:00Z --at 95,0 >/dev/null 2>&1
check "bad --at exit 2" test $? -eq 2
# Extrapolation (--extrapolate-h): the day after the BRDM file is empty without it; with it every
# GPS/Galileo/BeiDou satellite is there, labelled, with its record's age; GLONASS beyond 4 h not.
brdm="$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
"$canyon" sky --nav "$brdm" --time 2026-04-28T20:00:00Z --format csv >"$tmp/x0.csv" 2>"$tmp/x0.err"
check "next day without extrapolation: no satellite" test "$(tail -n +2 "$tmp/x0.csv" | wc -l)" -eq 0
check "next day without extrapolation: says it is off" grep -q "beyond its validity (extrapolation is off)" "$tmp/x0.err"
"$canyon" sky --nav "$brdm" --time 2026-04-28T20:00:00Z --extrapolate-h 30 --format csv >"$tmp/x1.csv" 2>"$tmp/x1.err"
check "next day extrapolated: 80 or more satellites" test "$(tail -n +2 "$tmp/x1.csv" | wc -l)" -ge 80
check "next day extrapolated: all labelled" test "$(tail -n +2 "$tmp/x1.csv" | cut -d, -f2 | sort -u)" = "extrapolated"
check "next day extrapolated: ages 20-26 h" test -z "$(tail -n +2 "$tmp/x1.csv" | awk -F, '$9 < 20 || $9 > 26')"
check "next day extrapolated: no GLONASS, no SBAS" test -z "$(tail -n +2 "$tmp/x1.csv" | grep '^[RS]')"
check "GLONASS refused by its bound" grep -q "R05: nearest healthy record .* beyond its validity and the 4.00 h extrapolation limit" "$tmp/x1.err"
"$canyon" sky --nav "$brdm" --time 2026-04-28T20:00:00Z --extrapolate-h 30 --format json >"$tmp/x1.json" 2>/dev/null
check "json: extrapolate_h and age_h, schema valid" /usr/bin/python3 -c "
import json, jsonschema
d = json.load(open('$tmp/x1.json'))
jsonschema.validate(d, json.load(open('$schema')))
assert d['extrapolate_h'] == 30
assert all(s['source'] == 'extrapolated' and 20 <= s['age_h'] <= 26 for s in d['satellites'])
"
"$canyon" sky --nav "$brdm" --time 2026-04-28T20:00:00Z --extrapolate-h -1 >/dev/null 2>&1
check "negative --extrapolate-h: exit 2" test $? -eq 2

"$canyon" sky --help >"$tmp/help.txt" 2>&1
check "help exit 0" test $? -eq 0
check "help lists --nav" grep -q -- "--nav" "$tmp/help.txt"

finish "sky"
