#!/usr/bin/env bash
# Every test script that counts checks with tests/cli/check.sh must end with its verdict: the
# last command is `finish NAME` (which exits 1 when a check failed), and no bare `exit`/`exit 0`
# elsewhere can leave with success before it. Without this a script whose checks all FAIL still
# exits 0 and ctest reports it passed (plan_resolution_test.sh did, until issue 39).
#
# Usage: verdict_lint.sh DIR...   (every *.sh under DIR that sources check.sh)
#        verdict_lint.sh --self-test  (the lint refuses a script without its verdict)
set -u
lint_file() {
  local f="$1" last
  # The last line that is not blank or a comment, outside here-documents' closing words too:
  # a script ending in a here-document ends with its terminator, not with finish.
  last=$(grep -v '^[[:space:]]*$' "$f" | grep -v '^[[:space:]]*#' | tail -1)
  local bad=0
  if ! [[ "$last" =~ ^[[:space:]]*finish([[:space:]]|$) ]]; then
    echo "$f: ends with '$last', not with its verdict (finish NAME)"
    bad=1
  fi
  local early
  early=$(grep -nE '(^|[;&|[:space:]])exit([[:space:]]+0)?[[:space:]]*($|;|#)' "$f" | grep -v 'check ')
  if [ -n "$early" ]; then
    echo "$f: exits with success before its verdict: $early"
    bad=1
  fi
  return $bad
}
if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  printf '. check.sh\ncheck "x" false\n' >"$tmp/no_finish.sh"
  printf '. check.sh\ncheck "x" false\npython3 - <<PY\nprint(1)\nPY\n' >"$tmp/heredoc_last.sh"
  printf '. check.sh\n[ -x foo ] || exit 0\ncheck "x" false\nfinish x\n' >"$tmp/early_exit.sh"
  printf '. check.sh\ncheck "x" true\n# done\nfinish x\n\n' >"$tmp/good.sh"
  rc=0
  for f in no_finish heredoc_last early_exit; do
    if lint_file "$tmp/$f.sh" >/dev/null; then echo "FAIL - $f.sh passed the lint"; rc=1; fi
  done
  lint_file "$tmp/good.sh" || { echo "FAIL - good.sh refused"; rc=1; }
  [ $rc -eq 0 ] && echo "verdict lint self-test passed"
  exit $rc
fi
failed=0 n=0
for dir in "$@"; do
  while IFS= read -r f; do
    grep -qE '^[[:space:]]*(\.|source)[[:space:]].*check\.sh' "$f" || continue
    n=$((n + 1))
    lint_file "$f" || failed=$((failed + 1))
  done < <(find "$dir" -name '*.sh' ! -name check.sh | sort)
done
if [ $n -eq 0 ]; then echo "no test scripts found under $*"; exit 1; fi
if [ $failed -ne 0 ]; then echo "$failed of $n test script(s) can end without a verdict"; exit 1; fi
echo "all $n test scripts end with their verdict"
