"""The demo store's QGIS project and the plan's routes, opened in real QGIS (Debian's
python3-qgis, headless). Usage: qgis_project_test.py STORE PLAN_DIR SCRATCH_DIR

What a GIS analyst does with them, checked with QGIS itself rather than with the XML:
- the project opens without a warning (none about a newer version), every layer is valid;
- the project CRS is valid and is the store's (store_meta in index.gpkg);
- every layer's CRS is what its source declares (QGIS opens the source again on its own and we
  compare), and its extent, transformed to the project CRS, overlaps the store's grid;
- every layer rendered alone over the grid is not blank, and a styled raster shows only its
  style's colours (discrete classes: each opaque pixel is one class colour, +-2 per channel for
  8-bit rounding); a vector layer shows its symbol's colours;
- each mosaic's .qml loads into the layer without error;
- routes.geojson and the tile grid open on their own, with the same checks.
"""
import glob
import os
import sqlite3
import sys

from qgis.core import (Qgis, QgsApplication, QgsCoordinateReferenceSystem,
                       QgsCoordinateTransform, QgsMapRendererSequentialJob, QgsMapSettings,
                       QgsProject, QgsRasterLayer, QgsRectangle, QgsRenderContext,
                       QgsVectorLayer)
from qgis.PyQt.QtCore import QSize
from qgis.PyQt.QtGui import QColor

store, plan_dir, scratch = sys.argv[1:4]
os.makedirs(scratch, exist_ok=True)
failures = []


def project_version():
    from qgis.core import QgsProjectVersion
    return QgsProjectVersion(Qgis.QGIS_VERSION)


def check(name, ok, detail=""):
    print(("ok   - " if ok else "FAIL - ") + name + ("" if ok else ": " + str(detail)))
    if not ok:
        failures.append(name)


app = QgsApplication([], False)
app.initQgis()
log = []
QgsApplication.messageLog().messageReceived.connect(
    lambda message, tag, level: log.append((level, tag, message)))

# The store's grid, read from its index (not from the project).
meta = dict(sqlite3.connect(os.path.join(store, "index.gpkg")).execute(
    "SELECT key, value FROM store_meta"))
store_crs = QgsCoordinateReferenceSystem.fromWkt(meta["crs_wkt"])
x0, y0, res = float(meta["origin_x"]), float(meta["origin_y"]), float(meta["resolution_m"])
grid = QgsRectangle(x0, y0, x0 + res * int(meta["cells_x"]), y0 + res * int(meta["cells_y"]))
check("store CRS valid", store_crs.isValid(), meta["srs_id"])

project = QgsProject.instance()
# QGIS reports some problems (a newer project version) through QgsLogger on stderr, others
# through the message log: watch both while reading.
captured = os.path.join(scratch, "read-stderr.txt")
saved_stderr = os.dup(2)
with open(captured, "w") as f:
    os.dup2(f.fileno(), 2)
    read_ok = project.read(os.path.join(store, "canyon.qgs"))
    os.dup2(saved_stderr, 2)
warnings = [m for m in log if m[0] >= Qgis.Warning]
warnings += [line for line in open(captured) if "warning" in line.lower()]
check("project reads", read_ok)
check("no warning while reading", not warnings, warnings[:5])
check("written for this QGIS or older", project.lastSaveVersion() <= project_version(),
      project.lastSaveVersion().text())
check("project CRS valid", project.crs().isValid())
check("project CRS is the store's", project.crs() == store_crs,
      (project.crs().authid(), store_crs.authid()))

layers = list(project.mapLayers().values())
mosaics = glob.glob(os.path.join(store, "mosaics", "*", "*", "*.vrt"))
check("every published mosaic is a layer", len([l for l in layers if l.providerType() == "gdal"])
      == len(mosaics), (len(layers), len(mosaics)))


def style_colours(layer):
    """The colours the layer's renderer paints, as (r, g, b) tuples; None if not discrete."""
    r = layer.renderer()
    if isinstance(layer, QgsVectorLayer):
        colours = []
        for sym in r.symbols(QgsRenderContext()) if hasattr(r, "symbols") else []:
            for i in range(sym.symbolLayerCount()):
                sl = sym.symbolLayer(i)
                colours.append(sl.color())
                if hasattr(sl, "strokeColor"):
                    colours.append(sl.strokeColor())
        return [c.getRgb()[:3] for c in colours if c.alpha() > 0], False
    if r.type() == "singlebandpseudocolor":
        items = r.shader().rasterShaderFunction().colorRampItemList()
        return [i.color.getRgb()[:3] for i in items], True
    if r.type() == "paletted":
        return [c.color.getRgb()[:3] for c in r.classes() if c.color.alpha() > 0], True
    return None, False


def render(layer, name, extent_crs):
    settings = QgsMapSettings()
    settings.setLayers([layer])
    settings.setDestinationCrs(extent_crs)
    settings.setExtent(grid)
    settings.setOutputSize(QSize(236, 212))
    settings.setBackgroundColor(QColor(0, 0, 0, 0))
    job = QgsMapRendererSequentialJob(settings)
    job.start()
    job.waitForFinished()
    image = job.renderedImage()
    image.save(os.path.join(scratch, name + ".png"))
    # Opaque pixels (their colour is the style's, unblended), and how many are painted at all
    # (a thin antialiased outline has few opaque ones).
    opaque, painted = [], 0
    for y in range(image.height()):
        for x in range(image.width()):
            c = image.pixelColor(x, y)
            painted += c.alpha() > 0
            if c.alpha() == 255:
                opaque.append((c.red(), c.green(), c.blue()))
    return opaque, painted, image.width() * image.height()


def painted_cells(layer, width, height):
    """Cells of the raster, read at width x height over the grid, that its style paints: not
    nodata and, for a palette, of a class with a visible colour."""
    provider = layer.dataProvider()
    block = provider.block(1, grid, width, height)
    hidden = set()
    if layer.renderer().type() == "paletted":
        hidden = {c.value for c in layer.renderer().classes() if c.color.alpha() == 0}
    count = 0
    for y in range(height):
        for x in range(width):
            if not block.isNoData(y, x) and block.value(y, x) not in hidden:
                count += 1
    return count


def near(c, colours, tol):
    return any(all(abs(a - b) <= tol for a, b in zip(c, s)) for s in colours)


def check_layer(layer, label):
    check(label + ": valid", layer.isValid())
    if not layer.isValid():
        return
    # The CRS QGIS finds in the source itself, opened again without the project.
    src = layer.source()
    fresh = (QgsRasterLayer(src, "fresh", "gdal") if layer.providerType() == "gdal"
             else QgsVectorLayer(src, "fresh", "ogr"))
    check(label + ": CRS is the source's", layer.crs() == fresh.crs() and layer.crs().isValid(),
          (layer.crs().authid(), fresh.crs().authid()))
    to_project = QgsCoordinateTransform(layer.crs(), project.crs(), project)
    extent = to_project.transformBoundingBox(layer.extent())
    check(label + ": extent overlaps the grid", extent.intersects(grid),
          (extent.toString(1), grid.toString(1)))
    pixels, painted, n = render(layer, label.replace(" ", "_").replace("/", "_"), project.crs())
    if isinstance(layer, QgsRasterLayer):
        # As many pixels painted as the raster has cells its style paints, read at the same
        # size over the same extent (nearest neighbour both ways; 2 % for edge cells).
        expected = painted_cells(layer, 236, 212)
        check(label + ": rendering shows the data", abs(painted - expected) <= 0.02 * n
              and (painted > 0) == (expected > 0), (painted, expected, n))
    else:
        check(label + ": rendering not blank", painted >= 0.005 * n, (painted, n))
    colours, discrete = style_colours(layer)
    if colours and pixels:
        if discrete:
            off = [p for p in pixels if not near(p, colours, 2)]
            check(label + ": only the style's colours", not off, off[:3])
        else:
            shown = sum(1 for p in pixels if near(p, colours, 40))
            check(label + ": the symbol's colours", shown >= 0.5 * len(pixels),
                  (shown, len(pixels), colours))


for layer in layers:
    name = layer.name()
    check_layer(layer, name)
    if layer.providerType() == "gdal":
        qml = os.path.splitext(layer.source())[0] + ".qml"
        if os.path.exists(qml):
            fresh = QgsRasterLayer(layer.source(), "styled", "gdal")
            message, ok = fresh.loadNamedStyle(qml)
            check(name + ": .qml loads", ok and fresh.renderer().type() == layer.renderer().type(),
                  message)

# Outside the project: the plan's routes and the tile grid, opened as a user would.
routes = QgsVectorLayer(os.path.join(plan_dir, "routes.geojson"), "routes", "ogr")
check("routes: features", routes.isValid() and routes.featureCount() > 0)
check_layer(routes, "routes.geojson")
tiles = QgsVectorLayer(os.path.join(store, "index.gpkg") + "|layername=tiles", "tiles", "ogr")
check_layer(tiles, "index.gpkg tiles")
check("tile grid CRS is the store's", tiles.crs() == store_crs, tiles.crs().authid())

print(f"{len(failures)} check(s) failed")
sys.stdout.flush()
# Not app.exitQgis(): QGIS 3.22's teardown from Python can abort after the checks are done.
os._exit(1 if failures else 0)
