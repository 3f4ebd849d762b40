#!/usr/bin/env bash
# Test fixture shared by cli.plan and cli.report: the demo store (jobs/demo.toml, ~30 s from
# scratch, a no-op when up to date) and the demo manifest planned on it, under OUT.
set -euo pipefail
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
out="$3"
mkdir -p "$out"
"$canyon" map "$repo/jobs/demo.toml" --store "$out/store" --no-progress >"$out/map.log" 2>&1
"$canyon" plan --store "$out/store" --manifest "$repo/jobs/demo-manifest.csv" --out "$out/plan" --ka-sweep \
  >"$out/plan.log" 2>&1
echo "demo fixture ready in $out"
