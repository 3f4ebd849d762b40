# Shared by the CLI test scripts: `check NAME COMMAND...` runs COMMAND, prints ok/FAIL and
# counts failures; `finish NAME` exits non-zero if any check failed.
failures=0
check() {
  local name="$1"; shift
  if "$@"; then echo "ok   - $name"; else echo "FAIL - $name"; failures=$((failures + 1)); fi
}
finish() {
  if [ "$failures" -ne 0 ]; then echo "$failures check(s) failed"; exit 1; fi
  echo "all $1 CLI checks passed"
}
# `store_content STORE`: the published content of a tile store, every expected unit's rasters'
# checksums in key order, so two stores can be compared with cmp.
store_content() {
  sqlite3 "$1/index.gpkg" "SELECT r.slot_id, r.height_idx, r.tx, r.ty, r.variable, r.sha256
    FROM rasters r JOIN units u USING (slot_id, height_idx, tx, ty)
    JOIN expected_units e USING (slot_id, height_idx, tx, ty)
    WHERE u.fingerprint = e.fingerprint ORDER BY 1, 2, 3, 4, 5"
}
# `probe_demo_cells CANYON DATA CELLS DIR "TIMES" [FLAG...]`: `canyon probe` of the demo's city
# and navigation file (DATA: the shared datasets) at every cell of CELLS (a CSV id,height,lat,lon
# with a header; heights above the ground) and every HH:MM:SS of TIMES on 2026-04-27 UTC, with
# the extra FLAGs: each probe's JSON in DIR/p_ID_HHMMSS.json, each failure a line of
# DIR/probe.err (the map stage's values are checked against these).
probe_demo_cells() {
  local canyon="$1" data="$2" cells="$3" dir="$4" times="$5" id h lat lon t
  shift 5
  tail -n +2 "$cells" | while IFS=, read -r id h lat lon; do
    for t in $times; do
      "$canyon" probe --buildings "$data/city/manhattan_ues_osm.geojson" --height-attr height \
        --nav "$data/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" --time "2026-04-27T${t}Z" \
        --at "$lat,$lon,$h" --agl "$@" --format json >"$dir/p_${id}_${t//:/}.json" \
        2>>"$dir/probe.err" || echo "probe failed at $id $t" >>"$dir/probe.err"
    done
  done
}
