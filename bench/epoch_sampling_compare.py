#!/usr/bin/python3
"""Agreement of one store's per-cell error percentiles with a reference store's (Issue 41).

Reads mosaics/<slot>/<layer>/error_p50_m.vrt and error_p95_m.vrt of both stores with GDAL and
prints, per statistic, over the cells where both have a value: the median |difference| (m),
the median difference (store - reference: a sampling's bias), the share of cells that differ by
more than 1 m, and Spearman's rank correlation (ties get their average rank, as scipy does).
Usage: epoch_sampling_compare.py REFERENCE_STORE STORE SLOT LAYER
"""
import sys

import numpy as np
from osgeo import gdal

gdal.UseExceptions()


def read(store, slot, layer, band):
    ds = gdal.Open(f"{store}/mosaics/{slot}/{layer}/{band}.vrt")
    b = ds.GetRasterBand(1)
    a = b.ReadAsArray().astype(np.float64)
    nodata = b.GetNoDataValue()
    if nodata is not None:
        a[a == nodata] = np.nan
    return a


def ranks(x):
    order = np.argsort(x, kind="mergesort")
    r = np.empty(len(x))
    r[order] = np.arange(len(x), dtype=np.float64)
    # Average ranks over runs of equal values.
    xs = x[order]
    start = 0
    for end in np.flatnonzero(np.diff(xs) != 0).tolist() + [len(xs) - 1]:
        if end > start:
            r[order[start:end + 1]] = 0.5 * (start + end)
        start = end + 1
    return r


def main():
    ref, other, slot, layer = sys.argv[1:5]
    out = []
    for band in ("error_p95_m", "error_p50_m"):
        a, b = read(ref, slot, layer, band), read(other, slot, layer, band)
        ok = np.isfinite(a) & np.isfinite(b)
        a, b = a[ok], b[ok]
        d = np.abs(a - b)
        rho = np.corrcoef(ranks(a), ranks(b))[0, 1]
        out.append(f"{band[6:9]} |d| {np.median(d):4.2f} m  bias {np.median(b - a):+5.2f} m  "
                   f">1m {100 * np.mean(d > 1):4.1f} %  rho {rho:.3f}")
    print(f"{int(ok.sum())} cells  " + "  |  ".join(out))


if __name__ == "__main__":
    main()
