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
