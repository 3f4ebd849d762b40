#pragma once
// Map images of the HTML report (PNG, through cairo): one store layer coloured with the same
// classes as the store's QGIS styles, obstacles and no-fix cells in their mask colours, the
// buildings' footprints outlined and routes drawn on top (the paper's Figs. 14 and 16).

#include <string>
#include <vector>

#include "style_classes.hpp"

namespace canyon::report {

struct XY {
  double x = 0, y = 0;  // in the store's CRS
};

// A raster in the store's CRS: cell (col, row) covers [left + col*pixel, ...) from the north.
struct MapRaster {
  const float* values = nullptr;          // rows x cols, NaN = no value
  const std::uint8_t* blocked = nullptr;  // rows x cols, 1 = obstacle (may be null)
  int cols = 0, rows = 0;
  double left = 0, top = 0, pixel = 1;
  const std::vector<gis::StyleClass>* classes = nullptr;
};

struct MapFootprint {
  std::vector<std::vector<XY>> rings;
};

struct MapRoute {
  std::vector<XY> points;
  std::string colour;  // #rrggbb
  bool dashed = false;
};

// Writes a PNG of at most `max_px` pixels on the longer side (one pixel per cell when the
// raster is smaller; nearest cell otherwise): drawn with cairo (no antialiasing), written as an
// 8-bit paletted PNG through GDAL. Throws std::runtime_error naming the file.
void write_map_png(const std::string& path, const MapRaster& raster,
                   const std::vector<MapFootprint>& footprints, const std::vector<MapRoute>& routes,
                   int max_px = 1000);

}  // namespace canyon::report
