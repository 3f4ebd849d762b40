#!/usr/bin/env bash
# Nightly map regeneration: writes tomorrow's (UTC) window into a copy of a job file and runs it,
# then prunes slots older than a week. Exit status is canyon map's: 0 done, 1 failed units
# (re-run to retry only those), 2 bad job (fix the job or its inputs), 130 interrupted.
# Usage: jobs/cron/nightly.sh CANYON JOB [KEEP=7d]
set -euo pipefail
canyon="$1"
job="$2"
keep="${3:-7d}"
day=$(date -u -d tomorrow +%Y-%m-%d)
next=$(date -u -d "tomorrow + 1 day" +%Y-%m-%d)
tonight="$(dirname "$job")/.nightly-$(basename "$job" .toml)-$day.toml"
# Same directory as the job, so its relative data paths still resolve.
sed -e "s/^start = .*/start = \"${day}T00:00:00Z\"/" -e "s/^end = .*/end = \"${next}T00:00:00Z\"/" \
  "$job" >"$tonight"
trap 'rm -f "$tonight"' EXIT
status=0
"$canyon" map "$tonight" --no-progress || status=$?
store=$(sed -n 's/^store = "\(.*\)"/\1/p' "$job")
case "$store" in /*) ;; *) store="$(dirname "$job")/$store" ;; esac
[ "$status" -eq 0 ] && "$canyon" store prune "$store" --older-than "$keep"
exit "$status"
