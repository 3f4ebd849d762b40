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
