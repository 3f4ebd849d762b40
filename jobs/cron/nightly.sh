#!/usr/bin/env bash
# Nightly map regeneration: maps tomorrow's (UTC) window with a copy of a job file (canyon map
# --window: whatever the job's [time] start and end say), then prunes slots that ended more than
# KEEP before the end of the day mapped (not of the day it runs: a re-run of an old day keeps it). Exit status is canyon map's: 0 done, 1 bad job or inputs
# or failed units (the message says which; a re-run retries only failed units), 2 bad usage,
# 130 interrupted.
# Usage: jobs/cron/nightly.sh CANYON JOB [KEEP=7d]
#
# Tonight's broadcast file ends tonight, and its records are valid for +-2 h (GPS; 30 min for
# GLONASS): tomorrow's sky has to be propagated from them. Unless the job sets
# [navigation] extrapolate_hours itself, the copy gets extrapolate_hours = $NIGHTLY_EXTRAPOLATE_H
# (default 36: the whole of tomorrow from a file whose last records are up to 12 h old). The
# published slots record each satellite's orbit source and age (`canyon store info`); see
# docs/forecast.md for how far such orbits are off (a few hundred metres after a day) and what
# that changes in a map (a few pairs in 100,000). Set NIGHTLY_EXTRAPOLATE_H=0 to refuse to map
# from extrapolated orbits: the job then fails (exit 1) naming the uncovered epoch.
# With an ultra-rapid (or any) SP3 covering tomorrow, set NIGHTLY_SP3=FILE: it is added to the
# copy's navigation.files (a one-line array) and takes precedence over broadcast orbits
# wherever it covers an epoch (source sp3, or sp3-predicted for its predicted half).
# NIGHTLY_DAY=YYYY-MM-DD maps that day instead of tomorrow (re-runs, tests).
set -euo pipefail
canyon="$1"
job="$2"
keep="${3:-7d}"
extrapolate="${NIGHTLY_EXTRAPOLATE_H:-36}"
day="${NIGHTLY_DAY:-$(date -u -d tomorrow +%Y-%m-%d)}"
next=$(date -u -d "$day + 1 day" +%Y-%m-%d)
tonight="$(dirname "$job")/.nightly-$(basename "$job" .toml)-$day.toml"
# Same directory as the job, so its relative data paths still resolve.
cp "$job" "$tonight"
trap 'rm -f "$tonight"' EXIT
if ! grep -q '^extrapolate_hours *=' "$tonight" && [ "$extrapolate" != 0 ]; then
  sed -i "s/^\[navigation\]/[navigation]\nextrapolate_hours = $extrapolate/" "$tonight"
fi
if [ -n "${NIGHTLY_SP3:-}" ]; then
  sp3=$(realpath "$NIGHTLY_SP3")
  awk -v sp3="$sp3" '
    /^\[/ { section = $0 }
    section == "[navigation]" && /^files *= *\[.*\] *$/ && !done { sub(/\] *$/, ", \"" sp3 "\"]"); done = 1 }
    { print }
    END { if (!done) { print "nightly.sh: no one-line navigation.files array to add NIGHTLY_SP3 to" > "/dev/stderr"; exit 2 } }
  ' "$tonight" >"$tonight.tmp" && mv "$tonight.tmp" "$tonight"
fi
status=0
"$canyon" map "$tonight" --window "${day}T00:00:00Z/${next}T00:00:00Z" --no-progress || status=$?
store=$(sed -n 's/^store *= *"\(.*\)" *$/\1/p' "$job")
if [ -z "$store" ]; then
  echo "nightly.sh: $job: no output.store = \"...\" line: not pruning" >&2
  exit 1
fi
case "$store" in /*) ;; *) store="$(dirname "$job")/$store" ;; esac
[ "$status" -eq 0 ] && "$canyon" store prune "$store" --older-than "$keep" --now "${next}T00:00:00Z"
exit "$status"
