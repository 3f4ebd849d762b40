#include "map_image.hpp"

#include <cairo.h>
#include <cpl_error.h>
#include <gdal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "colour.hpp"

namespace canyon::report {
namespace {

// Opaque pixel of cairo's ARGB32 format.
std::uint32_t argb(const char* hex) {
  return 0xff000000u | rgb_of(hex);
}

// An 8-bit paletted PNG through GDAL (MEM dataset + colour table, CreateCopy to PNG).
void write_paletted_png(const std::string& path, int w, int h, std::vector<std::uint8_t>& index,
                        const std::vector<std::uint32_t>& palette) {
  GDALAllRegister();
  GDALDriverH mem = GDALGetDriverByName("MEM"), png = GDALGetDriverByName("PNG");
  if (!mem || !png) throw std::runtime_error(path + ": GDAL has no MEM or PNG driver");
  GDALDatasetH ds = GDALCreate(mem, "", w, h, 1, GDT_Byte, nullptr);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALColorTableH table = GDALCreateColorTable(GPI_RGB);
  for (std::size_t i = 0; i < palette.size(); ++i) {
    const GDALColorEntry e{static_cast<short>((palette[i] >> 16) & 255),
                           static_cast<short>((palette[i] >> 8) & 255),
                           static_cast<short>(palette[i] & 255), 255};
    GDALSetColorEntry(table, static_cast<int>(i), &e);
  }
  GDALSetRasterColorTable(band, table);
  GDALDestroyColorTable(table);
  CPLErr err = GDALRasterIO(band, GF_Write, 0, 0, w, h, index.data(), w, h, GDT_Byte, 0, 0);
  GDALDatasetH out = err == CE_None
                         ? GDALCreateCopy(png, path.c_str(), ds, FALSE, nullptr, nullptr, nullptr)
                         : nullptr;
  const std::string msg = CPLGetLastErrorMsg();
  GDALClose(ds);
  if (!out) throw std::runtime_error(path + ": cannot write PNG: " + msg);
  GDALClose(out);
  std::error_code ec;
  std::filesystem::remove(path + ".aux.xml", ec);  // GDAL's sidecar, not part of the report
}

// The cells' class colours (obstacles and no-fix cells in the mask colours), nearest cell per
// pixel.
void fill_cells(unsigned char* data, int stride, int w, int h, double scale, const MapRaster& r) {
  const std::uint32_t obstacle = argb(gis::kObstacleColour), nofix = argb(gis::kNoFixColour);
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    const int cy = std::min(r.rows - 1, static_cast<int>((y + 0.5) / scale));
    for (int x = 0; x < w; ++x) {
      const int cx = std::min(r.cols - 1, static_cast<int>((x + 0.5) / scale));
      const std::size_t i = static_cast<std::size_t>(cy) * r.cols + cx;
      const float v = r.values[i];
      if (r.blocked && r.blocked[i]) {
        row[x] = obstacle;
      } else if (std::isnan(v)) {
        row[x] = nofix;
      } else {
        row[x] = argb(gis::class_colour(*r.classes, v));
      }
    }
  }
}

// Map metres to image pixels.
struct PixelFrame {
  double left, top, px_per_m;
  void operator()(const XY& p, double& x, double& y) const {
    x = (p.x - left) * px_per_m;
    y = (top - p.y) * px_per_m;
  }
};

void draw_footprints(cairo_t* cr, const std::vector<MapFootprint>& footprints,
                     const PixelFrame& to_px, double scale) {
  cairo_set_line_width(cr, std::max(0.6, 0.8 * scale));
  cairo_set_source_rgba(cr, 0.15, 0.15, 0.15, 0.9);
  for (const MapFootprint& f : footprints) {
    for (const auto& ring : f.rings) {
      for (std::size_t k = 0; k < ring.size(); ++k) {
        double x, y;
        to_px(ring[k], x, y);
        if (k == 0) {
          cairo_move_to(cr, x, y);
        } else {
          cairo_line_to(cr, x, y);
        }
      }
      cairo_close_path(cr);
    }
    cairo_stroke(cr);
  }
}

// Each route over a white casing, its start a filled circle, its destination a ring.
void draw_routes(cairo_t* cr, const std::vector<MapRoute>& routes, const PixelFrame& to_px) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const MapRoute& route : routes) {
    if (route.points.size() < 2) continue;
    // A white casing under each route keeps it visible over every error class.
    for (int pass = 0; pass < 2; ++pass) {
      const double dash[] = {8, 5};
      cairo_set_dash(cr, dash, route.dashed && pass == 1 ? 2 : 0, 0);
      if (pass == 0) {
        cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
        cairo_set_line_width(cr, 5);
      } else {
        set_source_colour(cr, route.colour);
        cairo_set_line_width(cr, 2.6);
      }
      for (std::size_t k = 0; k < route.points.size(); ++k) {
        double x, y;
        to_px(route.points[k], x, y);
        if (k == 0) {
          cairo_move_to(cr, x, y);
        } else {
          cairo_line_to(cr, x, y);
        }
      }
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
    double x, y;  // start: filled circle; destination: ring
    to_px(route.points.front(), x, y);
    set_source_colour(cr, route.colour);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 4, 0, 2 * M_PI);
    cairo_fill(cr);
    to_px(route.points.back(), x, y);
    cairo_set_line_width(cr, 2);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 5, 0, 2 * M_PI);
    cairo_stroke(cr);
  }
}

// The image's pixels as palette indices, if it has at most 256 colours.
bool to_palette(const unsigned char* data, int stride, int w, int h,
                std::vector<std::uint8_t>& index, std::vector<std::uint32_t>& palette) {
  std::unordered_map<std::uint32_t, std::uint8_t> slot;
  bool fits = true;
  for (int y = 0; y < h && fits; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t c = row[x] | 0xff000000u;
      auto it = slot.find(c);
      if (it == slot.end()) {
        if (palette.size() == 256) {
          fits = false;
          break;
        }
        it = slot.emplace(c, static_cast<std::uint8_t>(palette.size())).first;
        palette.push_back(c);
      }
      index[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
            static_cast<std::size_t>(x)] = it->second;
    }
  }
  return fits;
}

}  // namespace

void write_map_png(const std::string& path, const MapRaster& r,
                   const std::vector<MapFootprint>& footprints, const std::vector<MapRoute>& routes,
                   int max_px) {
  if (r.cols <= 0 || r.rows <= 0 || !r.values || !r.classes) {
    throw std::runtime_error(path + ": empty raster, nothing to draw");
  }
  // Scale so that the longer side fits max_px; at least 1 pixel per cell for small rasters,
  // upscaled (up to 4 pixels per cell) so small areas stay readable.
  const int longer = std::max(r.cols, r.rows);
  const double scale = std::clamp(static_cast<double>(max_px) / longer, 0.05, 4.0);
  const int w = std::max(1, static_cast<int>(std::lround(r.cols * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(r.rows * scale)));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::runtime_error(path + ": cannot allocate a " + std::to_string(w) + " x " +
                             std::to_string(h) + " image");
  }
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  fill_cells(data, stride, w, h, scale, r);
  cairo_surface_mark_dirty(surface);

  cairo_t* cr = cairo_create(surface);
  // No antialiasing: every pixel keeps one of a few exact colours, so the image is written as
  // a small paletted PNG (below).
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  const PixelFrame to_px{r.left, r.top, scale / r.pixel};
  draw_footprints(cr, footprints, to_px, scale);
  draw_routes(cr, routes, to_px);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  // Palette: the distinct colours of the image (class colours, mask colours, outlines, routes).
  std::vector<std::uint8_t> index(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::vector<std::uint32_t> palette;
  const bool fits = to_palette(data, stride, w, h, index, palette);
  if (!fits) {  // more than 256 colours (cannot happen without antialiasing): plain RGB PNG
    const cairo_status_t st = cairo_surface_write_to_png(surface, path.c_str());
    cairo_surface_destroy(surface);
    if (st != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": cannot write PNG: " + cairo_status_to_string(st));
    return;
  }
  cairo_surface_destroy(surface);
  write_paletted_png(path, w, h, index, palette);
}

}  // namespace canyon::report
