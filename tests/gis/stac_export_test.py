"""`canyon store export` on the demo store, checked with GDAL and the STAC JSON schemas.
Usage: stac_export_test.py CANYON STORE SCRATCH SCHEMAS_DIR   (Debian's python3: osgeo,
numpy, jsonschema)

- catalog.json validates against STAC 1.0.0's catalog schema, every item against the item
  schema and the projection and raster extension schemas v1.1.0 (vendored in
  schemas/vendor/ with their licences; resolved offline by their $id);
- one item per published slot, one asset per (height, variable) mosaic of the store, datetime
  range = the slot's;
- every asset is a COG (GDAL's LAYOUT=COG, 256 px blocks, overviews), in the store's CRS, with
  the item's proj:transform and proj:shape, the asset's nodata, and the same cell values as the
  store's mosaic (exactly: a lossless copy);
- a second export rewrites nothing; the schemas do reject a broken item (the check can fail).
"""
import glob
import json
import os
import sqlite3
import subprocess
import shutil
import sys

import jsonschema
import numpy as np
from osgeo import gdal, osr

canyon, store, scratch, schemas = sys.argv[1:5]
gdal.UseExceptions()
out = os.path.join(scratch, "export")
failures = []


def check(name, ok, detail=""):
    print(("ok   - " if ok else "FAIL - ") + name + ("" if ok else ": " + str(detail)))
    if not ok:
        failures.append(name)


run = subprocess.run([canyon, "store", "export", store, "--out", out], capture_output=True, text=True)
check("export exit 0", run.returncode == 0, run.stderr[-500:])

# Every vendored schema under its $id, so references resolve without the network.
registry = {}
for path in glob.glob(os.path.join(schemas, "vendor", "**", "*.json"), recursive=True):
    doc = json.load(open(path))
    if "$id" in doc:
        registry[doc["$id"].rstrip("#")] = doc


def validator(schema_id):
    schema = registry[schema_id]
    resolver = jsonschema.RefResolver(base_uri=schema_id, referrer=schema, store=registry)
    return jsonschema.Draft7Validator(schema, resolver=resolver)


item_v = validator("https://schemas.stacspec.org/v1.0.0/item-spec/json-schema/item.json")
catalog_v = validator("https://schemas.stacspec.org/v1.0.0/catalog-spec/json-schema/catalog.json")
ext_v = {u: validator(u) for u in ("https://stac-extensions.github.io/projection/v1.1.0/schema.json",
                                   "https://stac-extensions.github.io/raster/v1.1.0/schema.json")}


def errors(v, doc):
    return [e.message for e in v.iter_errors(doc)]


catalog = json.load(open(os.path.join(out, "catalog.json")))
check("catalog: STAC 1.0.0 catalog schema", not errors(catalog_v, catalog), errors(catalog_v, catalog)[:3])

db = sqlite3.connect(os.path.join(store, "index.gpkg"))
meta = dict(db.execute("SELECT key, value FROM store_meta"))
published = {r[0]: (r[1], r[2]) for r in db.execute(
    "SELECT id, start_utc, end_utc FROM slots WHERE published_version IS NOT NULL")}
items = [l for l in catalog["links"] if l["rel"] == "item"]
check("one item per published slot", sorted(l["title"] for l in items) == sorted(published),
      ([l["title"] for l in items], list(published)))
assets_checked = 0
for link in items:
    path = os.path.normpath(os.path.join(out, link["href"]))
    item = json.load(open(path))
    sid = item["id"]
    check(f"{sid}: STAC item schema", not errors(item_v, item), errors(item_v, item)[:3])
    for url in item["stac_extensions"]:
        check(f"{sid}: extension {url.split('/')[-3]}", not errors(ext_v[url], item),
              errors(ext_v[url], item)[:3])
    p = item["properties"]
    check(f"{sid}: datetime range is the slot's",
          (p["start_datetime"], p["end_datetime"]) == published[sid] and p["datetime"] is None)
    mosaics = glob.glob(os.path.join(store, "mosaics", sid, "*", "*.vrt"))
    check(f"{sid}: an asset per mosaic", len(item["assets"]) == len(mosaics),
          (len(item["assets"]), len(mosaics)))
    for key, a in item["assets"].items():
        cog = os.path.normpath(os.path.join(os.path.dirname(path), a["href"]))
        label, variable = os.path.relpath(cog, os.path.dirname(path)).split(os.sep)
        source = os.path.join(store, "mosaics", sid, label, variable.replace(".tif", ".vrt"))
        d, s = gdal.Open(cog), gdal.Open(source)
        ok = d.GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE") == "COG"
        ok = ok and d.GetRasterBand(1).GetBlockSize() == [256, 256]
        ok = ok and (d.RasterXSize <= 512 or d.GetRasterBand(1).GetOverviewCount() > 0)
        srs = osr.SpatialReference(wkt=d.GetProjection())
        srs.AutoIdentifyEPSG()
        ok = ok and int(srs.GetAuthorityCode(None)) == p["proj:epsg"] == int(meta["srs_id"])
        gt = d.GetGeoTransform()
        ok = ok and list(gt) == [p["proj:transform"][k] for k in (2, 0, 1, 5, 3, 4)]
        ok = ok and [d.RasterYSize, d.RasterXSize] == p["proj:shape"]
        band = d.GetRasterBand(1)
        ok = ok and band.GetNoDataValue() == a["raster:bands"][0].get("nodata")
        x, y = band.ReadAsArray(), s.GetRasterBand(1).ReadAsArray()
        same = x.shape == y.shape and np.array_equal(x, y, equal_nan=True)
        unit = d.GetRasterBand(1).GetUnitType()
        ok = ok and (unit == "m" if variable.startswith(("error_", "ground_")) else True)
        # The store's style beside it, as beside the store's own mosaic.
        styled = os.path.join(store, "mosaics", sid, label, variable.replace(".tif", ".qml"))
        ok = ok and os.path.exists(styled) and open(cog.replace(".tif", ".qml")).read() == open(styled).read()
        ok = ok and a.get("canyon:height_m") is not None and a.get("canyon:height_reference") in ("ground", "geoid", "ellipsoid")
        check(f"{sid} {key}: COG, CRS, transform, shape, nodata, values, unit, style, height", ok and same,
              (d.GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), gt, p["proj:transform"], same))
        assets_checked += 1

print(f"  {len(items)} item(s), {assets_checked} asset(s) checked")
again = subprocess.run([canyon, "store", "export", store, "--out", out], capture_output=True, text=True)
check("second export rewrites nothing", again.returncode == 0 and " 0 COG(s) written" in again.stdout,
      again.stdout)
broken = json.load(open(os.path.normpath(os.path.join(out, items[0]["href"]))))
del broken["stac_version"]
broken["bbox"] = [1, 2, 3]
check("the schemas reject a broken item", len(errors(item_v, broken)) >= 2, errors(item_v, broken))
bad = subprocess.run([canyon, "store", "export", store, "--out", out, "--slot", "19990101T000000Z"],
                     capture_output=True, text=True)
check("unknown slot: exit 1 and says so", bad.returncode == 1 and "no published slot with id 19990101T000000Z" in bad.stderr,
      (bad.returncode, bad.stderr))

# A COG damaged after the export is written again (its SHA-256 is in the item), to the same
# values as before.
def read(path):
    d = gdal.Open(path)  # kept alive while its band is read (GDAL's Python bindings need it)
    return d.GetRasterBand(1).ReadAsArray()


first_item = os.path.normpath(os.path.join(out, items[0]["href"]))
asset = next(iter(json.load(open(first_item))["assets"].values()))
cog = os.path.normpath(os.path.join(os.path.dirname(first_item), asset["href"]))
before = read(cog)
with open(cog, "r+b") as f:
    f.seek(os.path.getsize(cog) - 64)
    f.write(b"\xff" * 64)
again = subprocess.run([canyon, "store", "export", store, "--out", out], capture_output=True, text=True)
check("a damaged COG is written again", again.returncode == 0 and " 1 COG(s) written" in again.stdout,
      again.stdout + again.stderr)
check("... with the values it had", np.array_equal(read(cog), before,
                                                   equal_nan=True))

# Two exports into one folder at once: the second waits for the first (the folder's lock), both
# finish, and the COGs are the ones a single export makes.
both = os.path.join(scratch, "export-both")
procs = [subprocess.Popen([canyon, "store", "export", store, "--out", both], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True) for _ in range(2)]
codes = [p.wait() for p in procs]
check("two exports into one folder: both exit 0", codes == [0, 0], codes)
same = True
for path in glob.glob(os.path.join(out, "*", "*", "*.tif")):
    twin = os.path.join(both, os.path.relpath(path, out))
    a, b = read(path), read(twin)
    same = same and np.array_equal(a, b, equal_nan=True) and os.path.getsize(path) == os.path.getsize(twin)
check("... and their COGs equal a single export's", same)
# What the second export sees when it starts just after the first: a folder holding only the
# first's lock and its marker being written. That is a run just begun, not a foreign folder.
begun = os.path.join(scratch, "export-begun")
shutil.rmtree(begun, ignore_errors=True)
os.makedirs(begun)
open(os.path.join(begun, ".canyon-export.lock"), "w").write("pid 1 on host since then\n")
open(os.path.join(begun, ".canyon-part..canyon-output"), "w").write("store exp")
run = subprocess.run([canyon, "store", "export", store, "--out", begun], capture_output=True, text=True)
check("a folder with only another export's lock and half-written marker: exported into", run.returncode == 0,
      run.stderr[-300:])
check("... no temporary file left", not glob.glob(os.path.join(both, "**", ".canyon-part*"), recursive=True))

# A slot the store no longer publishes (pruned since the last export): its folder goes; a folder
# that is not an export's stays.
sid0 = items[0]["href"].split("/")[1]
gone = os.path.join(out, "19990101T000000Z")
shutil.copytree(os.path.join(out, sid0), gone)
os.rename(os.path.join(gone, sid0 + ".json"), os.path.join(gone, "19990101T000000Z.json"))
os.makedirs(os.path.join(out, "notes"), exist_ok=True)
open(os.path.join(out, "notes", "notes.json"), "w").write("{}")
again = subprocess.run([canyon, "store", "export", store, "--out", out], capture_output=True, text=True)
check("a pruned slot's folder is removed, others kept", again.returncode == 0 and not os.path.exists(gone)
      and os.path.exists(os.path.join(out, "notes", "notes.json")) and "removed 1 slot folder" in again.stdout,
      again.stdout + again.stderr)

# A store raster changed behind the index's back is refused, not exported (a copy of the store:
# the fixture stays intact).
copy = os.path.join(scratch, "store-copy")
shutil.rmtree(copy, ignore_errors=True)
shutil.copytree(store, copy, symlinks=True)
tile = sorted(glob.glob(os.path.join(copy, "rasters", "**", "*.tif"), recursive=True))[0]
with open(tile, "r+b") as f:
    f.seek(os.path.getsize(tile) // 2)
    f.write(b"\x00\x11\x22\x33")
tampered = subprocess.run([canyon, "store", "export", copy, "--out", os.path.join(scratch, "export-tampered")],
                          capture_output=True, text=True)
check("a tampered store raster: exit 1 naming it", tampered.returncode == 1 and
      "does not match its checksum in the store's index" in tampered.stderr, tampered.stderr[-400:])

print(f"{len(failures)} check(s) failed")
sys.exit(1 if failures else 0)
