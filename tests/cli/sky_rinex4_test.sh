#!/usr/bin/env bash
# RINEX 4 navigation: the shared RINEX 3.04 merged file rewritten as RINEX 4.00 by
# tests/gnss/rinex3_to_rinex4.py (the records' own lines unchanged, "> EPH" lines added, the
# header's ionosphere and time-system lines as ION and STO records, GLONASS FDMA's fourth orbit
# line, and L1NV/GEO CNV1/EOP records canyon reads without computing) gives the same
# `canyon sky` output bit for bit, plain and gzipped; so does the same file with its GPS, QZSS
# and BeiDou records rewritten as the civil messages (CNAV, CNV2, CNV1-3: their orbit equations
# with ADOT = Delta n0 dot = 0 are the legacy ones); the records used and read-and-not-used are
# counted on stderr; bad records name the file, the line and the problem.
set -u
canyon="$1"
data="$2/gnss"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$here/check.sh"
v3="$data/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
python3 "$here/../gnss/rinex3_to_rinex4.py" "$v3" "$tmp/BRD400DLR.rnx" --extras
check "fixture written" grep -q "^> EPH G01 LNAV" "$tmp/BRD400DLR.rnx"
gzip -c "$tmp/BRD400DLR.rnx" >"$tmp/BRD400DLR.rnx.gz"
python3 "$here/../gnss/rinex3_to_rinex4.py" "$v3" "$tmp/civil.rnx" --civil
for m in "G.. CNAV" "G.. CNV2" "C.. CNV1" "C.. CNV2" "C.. CNV3"; do
  check "civil fixture has $m records" grep -q "^> EPH $m" "$tmp/civil.rnx"
done

for t in 2026-04-27T00:00:00Z 2026-04-27T09:30:00Z 2026-04-27T14:00:00Z 2026-04-27T23:50:00Z; do
  "$canyon" sky --nav "$v3" --time "$t" --at 40.7736,-73.9566,30 --format csv >"$tmp/v3.csv" 2>/dev/null
  "$canyon" sky --nav "$tmp/civil.rnx" --time "$t" --at 40.7736,-73.9566,30 --format csv >"$tmp/c.csv" 2>/dev/null
  case "$t" in
    *T09:30* | *T14:00*)
      check "civil messages at $t: same sky bit for bit" cmp -s "$tmp/v3.csv" "$tmp/c.csv" ;;
    *)  # At the day's ends the nearest record is up to 2 h away: past CNAV's 1.5 h half fit
      # interval, so some GPS satellites drop out; every one left is the same bit for bit.
      check "civil messages at $t: every satellite the same bit for bit" \
        test -z "$(comm -13 <(sort "$tmp/v3.csv") <(sort "$tmp/c.csv"))"
      check "civil messages at $t: only GPS satellites missing" \
        test -z "$(comm -23 <(sort "$tmp/v3.csv") <(sort "$tmp/c.csv") | grep -v '^G')" ;;
  esac
  for f in "$tmp/BRD400DLR.rnx" "$tmp/BRD400DLR.rnx.gz"; do
    "$canyon" sky --nav "$f" --time "$t" --at 40.7736,-73.9566,30 --format csv >"$tmp/v4.csv" 2>"$tmp/v4.err"
    check "RINEX 4 $(basename "$f") at $t: same sky bit for bit" cmp -s "$tmp/v3.csv" "$tmp/v4.csv"
  done
done
check "four systems or more in the sky" test "$(tail -n +2 "$tmp/v4.csv" | cut -c1 | sort -u | wc -l)" -ge 4
check "records read and not used counted" grep -q \
  "records read and not used: 1 EOP CNVX, 1 EPH C CNV1 GEO, 1 EPH I L1NV, 1 ION IFNV, 4 ION LNAV, 9 STO LNAV" "$tmp/v4.err"
"$canyon" sky --nav "$tmp/civil.rnx" --time 2026-04-27T14:00:00Z >/dev/null 2>"$tmp/civil.err"
used=$(grep -o "records used:.*" "$tmp/civil.err")
for m in "EPH G CNAV" "EPH G CNV2" "EPH J CNAV" "EPH J CNV2" "EPH C CNV1" "EPH C CNV2" "EPH C CNV3"; do
  check "civil file: $m records used ($used)" grep -qE "[1-9][0-9]* $m" <<<"$used"
done

# Bad records: file, line and problem; exit 1.
bad() {  # bad NAME SED-EXPRESSION EXPECTED-MESSAGE
  sed "$2" "$tmp/BRD400DLR.rnx" >"$tmp/$1.rnx"
  "$canyon" sky --nav "$tmp/$1.rnx" --time 2026-04-27T14:00:00Z >/dev/null 2>"$tmp/e.txt"
  check "$1: exit 1" test $? -eq 1
  check "$1: message" grep -qF "$3" "$tmp/e.txt"
}
line=$(grep -n "^> EPH G01 LNAV" "$tmp/BRD400DLR.rnx" | head -1 | cut -d: -f1)
bad unknown-message "${line}s/LNAV/XNAV/" "$tmp/unknown-message.rnx:$line: unknown navigation message 'XNAV' for G01"
bad unknown-type "${line}s/> EPH/> FOO/" "$tmp/unknown-type.rnx:$line: unknown record type 'FOO'"
bad short-record "$((line + 8))d" "$tmp/short-record.rnx:$line: > EPH G01 LNAV record has 7 data lines, LNAV has 8"
# A bad number in the third orbit line (the record's 4th data line) is reported on its line.
bad bad-field "$((line + 4))s/e+0/x+0/" "$tmp/bad-field.rnx:$((line + 4)): field"
bad wrong-satellite "${line}s/G01 LNAV/G02 LNAV/" "$tmp/wrong-satellite.rnx:$((line + 1)): epoch line is for G01, the record line for G02"
bad no-record-line "$((line))d" "$tmp/no-record-line.rnx:$line: a record begins here without its '> EPH|STO|EOP|ION' line"
finish sky_rinex4
