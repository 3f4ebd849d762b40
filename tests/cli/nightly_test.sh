#!/usr/bin/env bash
# The nightly recipe (jobs/cron/nightly.sh) for the day after the shared BRDM file: a copy of the
# demo job (one height, 8 m, 4 six-hour slots, one epoch each) mapped from that file alone. With
# the script's default extrapolation every slot is published with the satellites it should
# have (those `canyon sky --extrapolate-h` lists above the mask at the slot's epoch, each
# recorded with source "extrapolated" and its age); with NIGHTLY_EXTRAPOLATE_H=0 the job fails
# (exit 1) and says why. Usage: nightly_test.sh CANYON SOURCE_DIR SHARED_DATASETS
set -u
canyon="$1"
src="$2"
shared="$3"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$here/check.sh"
sed -e 's/^resolution_m = .*/resolution_m = 8.0/' -e 's/^heights_m = .*/heights_m = [30]/' \
  -e 's/^slot_minutes = .*/slot_minutes = 360/' -e 's/^epochs_per_slot = .*/epochs_per_slot = 1/' \
  -e "s|\.\./\.\./shared/datasets|$shared|g" -e "s|^store = .*|store = \"$tmp/store\"|" \
  "$src/jobs/demo.toml" >"$tmp/job.toml"
export NIGHTLY_DAY=2026-04-28  # the shared BRDM file is 2026-04-27's

# KEEP: slots of April 2026 are older than the default week; keep them to look at.
keep=100000d
NIGHTLY_EXTRAPOLATE_H=0 bash "$src/jobs/cron/nightly.sh" "$canyon" "$tmp/job.toml" "$keep" >"$tmp/off.out" 2>"$tmp/off.err"
check "without extrapolation: exit 1" test $? -eq 1
# 00:00 is still within the last records' validity; 06:00 is not.
check "without extrapolation: says why" grep -q "no navigation data for the slot starting 2026-04-28T06:00:00Z: only 0 satellites.*extrapolate_hours" "$tmp/off.err"
check "without extrapolation: nothing published" test ! -e "$tmp/store/index.gpkg" -o -z "$(sqlite3 "$tmp/store/index.gpkg" 'SELECT id FROM slots WHERE published_at IS NOT NULL' 2>/dev/null)"

# A thin sky: at 02:00 the file's Galileo records are still valid (4 h) but GPS, GLONASS and
# BeiDou are not; without extrapolation the job is refused, saying so (not mapped from 9).
sed -e 's/^start = .*/start = "2026-04-28T02:00:00Z"/' -e 's/^end = .*/end = "2026-04-28T03:00:00Z"/' \
  -e 's/^slot_minutes = .*/slot_minutes = 60/' "$tmp/job.toml" >"$tmp/thin.toml"
"$canyon" job check "$tmp/thin.toml" >/dev/null 2>"$tmp/thin.err"
check "thin sky: exit 1" test $? -eq 1
check "thin sky: says why" grep -q "thin sky for the slot starting 2026-04-28T02:00:00Z: at 2026-04-28T02:00:00Z [0-9] MEO satellites are above the 10 deg mask where the navigation files' [0-9]* healthy MEO satellites put ~3[0-9]; e.g. G01: nearest healthy record 4.00 h away, beyond its validity (extrapolation is off)" "$tmp/thin.err"

# The job written start="..." (no blanks, valid TOML) and the default KEEP (7 days): the window
# is still the day asked for (--window, not a rewrite of the file), and the prune counts the
# week from the day mapped, not from today's clock, so the slots just mapped stay.
sed -e 's/^start = \(.*\)/start=\1/' -e 's/^end = \(.*\)/end=\1/' "$tmp/job.toml" >"$tmp/job2.toml"
mv "$tmp/job2.toml" "$tmp/job.toml"
check "the job copy has start= without blanks" grep -q '^start="2026-04-27T14:00:00Z"' "$tmp/job.toml"
bash "$src/jobs/cron/nightly.sh" "$canyon" "$tmp/job.toml" >"$tmp/on.out" 2>"$tmp/on.err"
check "with extrapolation: exit 0" test $? -eq 0
check "the day asked for was mapped (not the job's own window)" test \
  "$(sqlite3 "$tmp/store/index.gpkg" "SELECT min(start_utc) || ' ' || max(end_utc) FROM slots WHERE published_at IS NOT NULL")" = \
  "2026-04-28T00:00:00Z 2026-04-29T00:00:00Z"
check "pruned from the day mapped: none of its slots" grep -q "^pruned 0 slot(s) ending before 2026-04-22T00:00:00Z" "$tmp/on.out"
"$canyon" store prune "$tmp/store" --older-than 1d --now 2026-04-29T13:00:00Z --dry-run >"$tmp/dry.txt"
check "store prune --now: the two slots ending before 2026-04-28T13:00Z" test "$(grep -c '^would prune slot' "$tmp/dry.txt")" -eq 2
check "with extrapolation: no warning on stderr (GDAL reads the index's header)" test -z "$(grep -i warning "$tmp/on.err")"
check "four slots published" test "$(sqlite3 "$tmp/store/index.gpkg" 'SELECT count(*) FROM slots WHERE published_at IS NOT NULL')" -eq 4
"$canyon" store info "$tmp/store" >"$tmp/info.txt"
check "store info shows the orbits" grep -q "^orbits .*satellites: .*extrapolated (records" "$tmp/info.txt"
"$canyon" report --store "$tmp/store" --out "$tmp/report" --slot 2026-04-28T12:00:00Z >/dev/null 2>&1
check "the report shows them" grep -q "orbits</th><td class=\"text\">[0-9]* satellites: [0-9]* extrapolated (records 1[0-9].[0-9] to" "$tmp/report/index.html"
# A plan over two slots: the report of one of them says the others' routes are not drawn.
row=$(sed -n 2p "$src/jobs/demo-manifest.csv" | cut -d, -f2-5)
printf 'id,start_lat,start_lon,dest_lat,dest_lon,departure\nnight,%s,2026-04-28T01:00:00Z\nnoon,%s,2026-04-28T13:00:00Z\n' \
  "$row" "$row" >"$tmp/two.csv"
"$canyon" plan --store "$tmp/store" --manifest "$tmp/two.csv" --out "$tmp/two" >/dev/null 2>&1
"$canyon" report --store "$tmp/store" --plan "$tmp/two" --slot 2026-04-28T12:00:00Z --out "$tmp/report2" \
  >"$tmp/report2.out" 2>&1
check "a plan over two slots: the report says which routes it does not draw" \
  grep -q "routes of the plan were planned on other slots (20260428T000000Z): the maps" "$tmp/report2/index.html"
for hour in 00 06 12 18; do
  t="2026-04-28T$hour:00:00Z"
  slot=$(sqlite3 "$tmp/store/index.gpkg" "SELECT id FROM slots WHERE start_utc = '$t'")
  "$canyon" sky --nav "$shared/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --time "$t" \
    --at 40.77825,-73.9545,0 --mask 10 --extrapolate-h 36 --format csv 2>/dev/null |
    tail -n +2 | cut -d, -f1 | sort >"$tmp/sky.txt"
  sqlite3 "$tmp/store/index.gpkg" "SELECT sat FROM slot_orbits WHERE slot_id = '$slot' ORDER BY sat" >"$tmp/slot.txt"
  check "slot $t: $(wc -l <"$tmp/slot.txt") satellites, at least 20" test "$(wc -l <"$tmp/slot.txt")" -ge 20
  check "slot $t: the satellites sky lists above the mask" cmp -s "$tmp/sky.txt" "$tmp/slot.txt"
  # At 00:00 the file's last records are still valid (source ephemeris); later, all extrapolated.
  if [ "$hour" != 00 ]; then
    check "slot $t: every orbit extrapolated, aged 2-24.5 h" test -z "$(sqlite3 "$tmp/store/index.gpkg" \
      "SELECT sat FROM slot_orbits WHERE slot_id = '$slot' AND (source != 'extrapolated' OR age_min_h < 2 OR age_max_h > 24.5)")"
  fi
done
check "GLONASS only where within its 4 h bound" test -z "$(sqlite3 "$tmp/store/index.gpkg" \
  "SELECT sat FROM slot_orbits WHERE sat LIKE 'R%' AND age_max_h > 4")"

# With a (predicted) SP3 covering the day: its orbits take precedence for GPS (source
# sp3-predicted), broadcast extrapolation for the others. The fixture: the BRDM file's GPS
# orbits propagated to the day every 15 min, written as an SP3 flagged predicted.
brdm="$shared/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
: >"$tmp/sky.txt"
for m in $(seq 0 15 1440); do
  t=$(date -u -d "2026-04-28T00:00:00Z + $m minutes" +%Y-%m-%dT%H:%M:%S)
  echo "# $t" >>"$tmp/sky.txt"
  "$canyon" sky --nav "$brdm" --time "$t GPST" --extrapolate-h 36 --format csv 2>/dev/null >>"$tmp/sky.txt"
done
python3 "$here/../gnss/sky_to_sp3.py" "$tmp/sky.txt" "$tmp/ultra.sp3" --predicted
rm -rf "$tmp/store"
NIGHTLY_SP3="$tmp/ultra.sp3" bash "$src/jobs/cron/nightly.sh" "$canyon" "$tmp/job.toml" "$keep" >"$tmp/sp3.out" 2>"$tmp/sp3.err"
check "with an SP3: exit 0" test $? -eq 0
check "with an SP3: GPS from it, labelled sp3-predicted" test -z "$(sqlite3 "$tmp/store/index.gpkg" \
  "SELECT sat FROM slot_orbits WHERE sat LIKE 'G%' AND source != 'sp3-predicted'")"
check "with an SP3: 20+ GPS orbits from it" test "$(sqlite3 "$tmp/store/index.gpkg" \
  "SELECT count(*) FROM slot_orbits WHERE source = 'sp3-predicted'")" -ge 20
"$canyon" store info "$tmp/store" >"$tmp/info2.txt"
check "with an SP3: store info counts them" grep -q "^orbits .*satellites: [0-9]* sp3-predicted, .* extrapolated (records" "$tmp/info2.txt"
check "with an SP3: the others extrapolated" test "$(sqlite3 "$tmp/store/index.gpkg" \
  "SELECT count(*) FROM slot_orbits WHERE sat NOT LIKE 'G%' AND source = 'extrapolated'")" -ge 20
finish nightly
