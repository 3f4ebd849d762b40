#!/usr/bin/env bash
# One exit-status convention for every subcommand (README, "Exit status"): 0 done, 1 bad input
# or data (a file that cannot be read or is wrong, a failed request or unit), 2 bad usage (an
# unknown flag, a value out of range), 130 interrupted (SIGINT/SIGTERM; the map stage keeps its
# finished units and a re-run resumes).
set -u
canyon="$(realpath "$1")"
data="$(realpath "$2")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check.sh"

status() {  # status WANT NAME COMMAND...: runs COMMAND, checks its exit status
  local want="$1" name="$2"
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  check "$name: exit $want (got $rc)" test "$rc" -eq "$want"
}
nav="$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
city="$data/city/manhattan_broadway_osm.geojson"
t="2026-04-27T14:00:00Z"

# Usage: an unknown flag, or a value out of its range, for every subcommand.
for cmd in sky city probe envelope job map store gridbench plan sample report validate errormodel; do
  status 2 "$cmd --no-such-flag" "$canyon" "$cmd" --no-such-flag
done
status 2 "sky: time without a scale" "$canyon" sky --nav "$nav" --time 2026-04-27T14:00:00
status 2 "probe: --spacing out of range" "$canyon" probe --buildings "$city" --nav "$nav" \
  --time "$t" --at 40.7359,-73.9911,2 --agl --spacing 3
status 2 "envelope: unknown correlator" "$canyon" envelope --correlator rake
status 2 "plan: --ka out of range" "$canyon" plan --store "$tmp" --manifest "$tmp/m.csv" --ka 2

# Every number flag of every subcommand (as its --help lists them, FLOAT) refuses nan, inf and
# -inf with exit 2 and a message naming the flag (CLI11's own range and sign checks let NaN
# through: every comparison with it is false).
leaks=0
for cmd in "sky" "city info" "city export" "probe" "envelope" "job check" "map" "store export" \
  "store verify" "gridbench" "plan" "sample" "report" "validate" "errormodel fit"; do
  opts=$("$canyon" $cmd --help 2>/dev/null | grep -oE '^\s+(-[a-z], )?--[a-z0-9-]+ FLOAT' |
    grep -oE -- '--[a-z0-9-]+')
  for o in $opts; do
    for v in nan inf -inf; do
      "$canyon" $cmd "$o=$v" >/dev/null 2>"$tmp/nan.err"
      rc=$?
      if [ $rc -ne 2 ] || ! grep -q -- "$o" "$tmp/nan.err"; then
        echo "  $cmd $o=$v: exit $rc: $(head -c 100 "$tmp/nan.err")"
        leaks=$((leaks + 1))
      fi
    done
  done
done
check "every FLOAT flag refuses non-finite values naming the flag (exit 2)" test "$leaks" -eq 0
status 2 "receiver flags (text) refuse nan too" "$canyon" probe --buildings "$city" --nav "$nav" \
  --time "$t" --at 40.7359,-73.9911,2 --agl --spacing nan

# Output folders (the map store's rule for every --out): new, empty or the command's own. `/`,
# a folder of other files and another command's output are refused before any work, exit 1,
# and nothing is written there.
mkdir -p "$tmp/data"
printf 'site_id,lat,lon\ns1,35.659052,139.700623\n' >"$tmp/data/sites.csv"
shib=(--buildings "$data/city/shibuya_plateau_lod1.gpkg" --nav "$nav"
      --from 2026-04-27T19:00:00Z --to 2026-04-27T19:00:00Z --no-progress)
status 1 "validate --out / refused" "$canyon" validate --sites "$tmp/data/sites.csv" "${shib[@]}" --out /
check "validate --out /: says why" grep -q "^canyon validate: error: /: not empty and not an output folder of 'canyon validate'" "$tmp/err"
status 1 "validate --out the folder holding the sites file refused" \
  "$canyon" validate --sites "$tmp/data/sites.csv" "${shib[@]}" --out "$tmp/data"
check "the sites file is intact" test "$(head -1 "$tmp/data/sites.csv")" = "site_id,lat,lon"
status 0 "validate into a new folder" "$canyon" validate --sites "$tmp/data/sites.csv" "${shib[@]}" --out "$tmp/v"
status 0 "validate again into its own folder" "$canyon" validate --sites "$tmp/data/sites.csv" "${shib[@]}" --out "$tmp/v"
cp "$tmp/v/sites.csv" "$tmp/v-sites.csv"
status 1 "validate reading its own output as the sites file refused" \
  "$canyon" validate --sites "$tmp/v/sites.csv" "${shib[@]}" --out "$tmp/v"
check "... naming the input" grep -q "sites.csv: is an input of this run" "$tmp/err"
check "... which is intact" cmp -s "$tmp/v/sites.csv" "$tmp/v-sites.csv"
status 1 "plan --out / refused" "$canyon" plan --store "$tmp" --manifest "$tmp/m.csv" --out /
status 1 "plan --out validate's folder refused" "$canyon" plan --store "$tmp" --manifest "$tmp/m.csv" --out "$tmp/v"
check "... naming the owner" grep -q "written by 'canyon validate', not by 'canyon plan'" "$tmp/err"
status 1 "store export --out / refused" "$canyon" store export "$tmp" --out /
status 1 "report --out / refused" "$canyon" report --validation "$tmp/v" --out /
check "nothing written into /" bash -c "! test -e /sites.csv && ! test -e /catalog.json && ! test -e /routes.geojson && ! test -e /index.html"

# Bad input: a file that is missing or is not what it should be.
status 1 "sky: missing nav file" "$canyon" sky --nav "$tmp/none.rnx" --time "$t"
status 1 "city info: missing file" "$canyon" city info "$tmp/none.geojson"
status 1 "probe: missing buildings" "$canyon" probe --buildings "$tmp/none.geojson" --nav "$nav" \
  --time "$t" --at 40.7359,-73.9911,2 --agl
printf 'not toml [\n' >"$tmp/bad.toml"
status 1 "job check: bad job file" "$canyon" job check "$tmp/bad.toml"
status 1 "map: bad job file" "$canyon" map "$tmp/bad.toml"
status 1 "store info: not a store" "$canyon" store info "$tmp"
status 1 "store verify: not a store" "$canyon" store verify "$tmp"
status 1 "store merge: not a store" "$canyon" store merge "$tmp"
status 1 "store prune: not a store" "$canyon" store prune "$tmp" --older-than 1d
status 1 "gridbench: missing map" "$canyon" gridbench --map "$tmp/none.map" --scen "$tmp/none.scen"
status 1 "plan: not a store" "$canyon" plan --store "$tmp" --manifest "$tmp/none.csv"
printf 'id,lat,lon\np,40.7,-73.9\n' >"$tmp/points.csv"
status 1 "sample: not a store" "$canyon" sample --store "$tmp" --points "$tmp/points.csv"
status 1 "report: not a store" "$canyon" report --store "$tmp"
status 1 "validate: missing sites file" "$canyon" validate --sites "$tmp/none.csv" \
  --buildings "$city" --nav "$nav" --from "$t" --to "$t" --out "$tmp/v"

# Done.
status 0 "sky" "$canyon" sky --nav "$nav" --time "$t"
status 0 "envelope" "$canyon" envelope

# Interrupted: SIGINT while a map job computes gives 130; a re-run resumes and completes.
cat >"$tmp/long.toml" <<TOML
[area]
bbox = [-73.9556, 40.7795, -73.9536, 40.7810]
[grid]
resolution_m = 1
tile_size_cells = 16
heights_m = [2, 10, 20, 30, 45, 60, 80, 100]
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T15:00:00Z"
epochs_per_slot = 4
[buildings]
files = ["$data/city/manhattan_ues_osm.geojson"]
[navigation]
files = ["$nav"]
[output]
store = "$tmp/long-store"
TOML
"$canyon" map "$tmp/long.toml" --no-progress >"$tmp/long.out" 2>"$tmp/long.err" &
pid=$!
for _ in $(seq 1 200); do  # until the first unit is written
  [ -n "$(find "$tmp/long-store/rasters" -name '*.tif' 2>/dev/null | head -1)" ] && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
rc=$?
check "map: SIGINT is exit 130 (got $rc)" test "$rc" -eq 130
check "map: says how to resume" grep -q "interrupted; completed units are kept, re-run to resume" "$tmp/long.err"
"$canyon" map "$tmp/long.toml" --no-progress >"$tmp/resume.out" 2>"$tmp/resume.err"
check "map: the re-run completes (exit 0)" test $? -eq 0
check "map: the re-run reuses the finished units" grep -qE "[0-9]+ computed, [1-9][0-9]* up to date, 0 failed" "$tmp/resume.out"

# One error runner (issue 39): every subcommand's --help ends with the exit statuses and shows
# each option's default; GDAL's and PROJ's own messages carry the command's prefix.
for cmd in "sky" "city" "city info" "probe" "envelope" "job" "job check" "map" "store" \
  "store info" "store verify" "store prune" "store merge" "store upgrade" "store export" \
  "gridbench" "plan" "sample" "report" "validate" "errormodel" "errormodel fit"; do
  "$canyon" $cmd --help >"$tmp/help" 2>&1
  check "$cmd --help ends with the exit statuses" bash -c "tail -1 '$tmp/help' | grep -q '^Exit status: 0 '"
done
"$canyon" plan --help >"$tmp/help" 2>&1
check "plan --help shows defaults (--ka 0.7, --mu 3.7)" \
  bash -c "grep -qE -- '--ka FLOAT.*=0.7' '$tmp/help' && grep -qE -- '--mu FLOAT.*=3.7' '$tmp/help'"
CPL_DEBUG=ON "$canyon" city info "$city" >/dev/null 2>"$tmp/debug.err"
check "GDAL's debug lines (CPL_DEBUG=ON) are routed, each with the command's prefix" \
  test "$(grep -c 'GDAL debug' "$tmp/debug.err")" -gt 0 -a "$(grep -vc '^canyon city info: ' "$tmp/debug.err")" -eq 0

finish "exit status"
