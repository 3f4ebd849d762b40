#!/usr/bin/env bash
# Receiver profiles on the demo area: maps jobs/demo.toml at 2 m above ground once per built-in
# profile and compares them with the paper's receiver: mean and 95th percentile of the worst
# horizontal error over street cells, and how each profile ranks the cells (Spearman rank
# correlation with the paper's map). Usage: bash bench/profile_compare.sh build/release/canyon
set -euo pipefail
canyon="$(realpath "$1")"
repo="$(cd "$(dirname "$0")/.." && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
profiles=(paper ublox-m8t smartphone smartphone-l1l5 survey-grade)
for p in "${profiles[@]}"; do
  # The demo job, one height, the [receiver] table replaced by the profile.
  sed -e 's/^heights_m = .*/heights_m = [2]/' -e '/^\[receiver\]/,/^\[output\]/{/^\[output\]/!d}' \
    -e "s|^\[output\]|[receiver]\nprofile = \"$p\"\n\n[output]|" \
    -e "s|^store = .*|store = \"$tmp/$p\"|" \
    -e "s|\.\./\.\./shared|$repo/../shared|g" "$repo/jobs/demo.toml" >"$tmp/$p.toml"
  /usr/bin/time -f "$p: %e s" "$canyon" map "$tmp/$p.toml" --no-progress >/dev/null
  gdal_translate -q -of ENVI -ot Float32 "$tmp/$p/mosaics/"*/h002m/error_max_m.vrt "$tmp/$p.bin"
done
python3 - "$tmp" "${profiles[@]}" <<'PY'
import array, sys
d = sys.argv[1]
names = tuple(sys.argv[2:])
maps = {}
for p in names:
    a = array.array("f")
    a.frombytes(open("%s/%s.bin" % (d, p), "rb").read())
    maps[p] = a
valid = [i for i in range(len(maps["paper"])) if all(maps[p][i] > -9000 for p in names)]
def ranks(v):
    order = sorted(range(len(v)), key=v.__getitem__)
    r = [0.0] * len(v)
    for k, i in enumerate(order): r[i] = k
    return r
def corr(a, b):
    n = len(a); ma = sum(a) / n; mb = sum(b) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    va = sum((x - ma) ** 2 for x in a); vb = sum((y - mb) ** 2 for y in b)
    return cov / (va * vb) ** 0.5
base = ranks([maps["paper"][i] for i in valid])
print("profile            cells   mean_m   p95_m   >20 m   Spearman vs paper")
for p in names:
    v = sorted(maps[p][i] for i in valid)
    rho = corr(base, ranks([maps[p][i] for i in valid]))
    print("%-16s %7d %8.2f %7.2f %6.1f%% %8.3f" % (p, len(v), sum(v) / len(v), v[int(0.95 * (len(v) - 1))],
                                                 100.0 * sum(1 for x in v if x > 20) / len(v), rho))
PY
