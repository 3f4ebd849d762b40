#!/usr/bin/env bash
# Issue 24, part 4: what extrapolated orbits change in a published map. The demo job at 2 m, one
# height (2 m above the ground), the 23:00-24:00 UTC slot of 2026-04-27 with 4 epochs, mapped
# from (a) the whole BRDM file (within validity: the truth here, ~1-2 m off), (b) its records
# before 11:30 GPST extrapolated (+11.5 to +12.5 h), (c) its records before 00:30 extrapolated
# (+22.5 to +24 h); (b) and (c) as the nightly maps them (GLONASS beyond its 4 h bound and SBAS
# drop out), and again with (a) restricted to the same satellites, which isolates the orbit
# error. Prints, per comparison, the fraction of street cells whose error_p50_m / error_p95_m /
# cp differ and the median and p95 of the change. Needs /usr/bin/python3 with GDAL.
# Usage: bench/forecast_map.sh [build/release/canyon]   (from the repository root)
set -euo pipefail
canyon="${1:-build/release/canyon}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
shared="$(cd ../shared/datasets && pwd)"
brdm="$shared/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"
# RINEX 3 records of the file whose epoch is before CUTOFF (GPST "YYYY MM DD HH MM SS") and
# whose satellite is among SATS (ids, or system letters).
cut_nav() {  # cut_nav OUT CUTOFF SATS...
  local out="$1" cutoff="$2"
  shift 2
  zcat "$brdm" | /usr/bin/python3 -c '
import sys
cutoff, sats = sys.argv[1], set(sys.argv[2:])
header, keep = True, False
for line in sys.stdin:
    if header:
        sys.stdout.write(line)
        header = "END OF HEADER" not in line
        continue
    if line[:1].isalpha():
        keep = (line[0] in sats or line[:3] in sats) and line[4:23] < cutoff
    if keep:
        sys.stdout.write(line)
' "$cutoff" "$@" >"$out"
}
all="G R E C J I S"
cut_nav "$tmp/all.rnx" "2099 01 01 00 00 00" $all
cut_nav "$tmp/before1130.rnx" "2026 04 27 11 30 00" $all
cut_nav "$tmp/before0030.rnx" "2026 04 27 00 30 00" $all
job() {  # job OUT NAV
  sed -e 's/^heights_m = .*/heights_m = [2]/' -e 's/^start = .*/start = "2026-04-27T23:00:00Z"/' \
    -e 's/^end = .*/end = "2026-04-28T00:00:00Z"/' -e "s|\.\./\.\./shared/datasets|$shared|g" \
    -e "s|^files = \[\".*gnss.*\"\]|files = [\"$2\"]|" -e "s|^store = .*|store = \"$1\"|" \
    -e 's/^\[navigation\]/[navigation]\nextrapolate_hours = 30/' jobs/demo.toml >"$1.toml"
  "$canyon" map "$1.toml" --no-progress >/dev/null
  "$canyon" store info "$1" | grep '^orbits' | sed "s|^orbits *|  $(basename "$1"): |"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
job "$tmp/truth" "$tmp/all.rnx"
job "$tmp/plus12" "$tmp/before1130.rnx"
job "$tmp/plus23" "$tmp/before0030.rnx"
# The truth restricted to each forecast's satellites: the same file without the others' records.
for f in plus12 plus23; do
  # shellcheck disable=SC2046
  cut_nav "$tmp/same_$f.rnx" "2099 01 01 00 00 00" \
    $(sqlite3 "$tmp/$f/index.gpkg" "SELECT group_concat(sat, ' ') FROM slot_orbits")
  job "$tmp/truth_$f" "$tmp/same_$f.rnx"
done
/usr/bin/python3 - "$tmp" <<'PY'
import sys, glob
import numpy as np
from osgeo import gdal
tmp = sys.argv[1]
def band(store, variable):
    vrt = glob.glob(f"{tmp}/{store}/mosaics/*/*/{variable}.vrt")[0]
    ds = gdal.Open(vrt)
    b = ds.GetRasterBand(1)
    a = b.ReadAsArray().astype(float)
    nd = b.GetNoDataValue()
    return np.where(a == nd, np.nan, a) if nd is not None else a
print("| comparison | variable | cells | changed | median change | p95 change |")
print("|---|---|---|---|---|---|")
for label, a, b in [("+12 h, as the nightly maps (vs all satellites)", "truth", "plus12"),
                    ("+23 h, as the nightly maps (vs all satellites)", "truth", "plus23"),
                    ("+12 h, orbit error only (same satellites)", "truth_plus12", "plus12"),
                    ("+23 h, orbit error only (same satellites)", "truth_plus23", "plus23")]:
    for v, tol in (("error_p50_m", 0.01), ("error_p95_m", 0.01), ("cp", 0.0)):
        x, y = band(a, v), band(b, v)
        ok = ~np.isnan(x) & ~np.isnan(y)
        d = np.abs(x[ok] - y[ok])
        changed = np.count_nonzero(d > tol)
        print(f"| {label} | {v} | {ok.sum()} | {100.0 * changed / ok.sum():.2f} % | "
              f"{np.median(d):.3f} | {np.percentile(d, 95):.3f} |")
PY
