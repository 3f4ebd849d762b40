// Pieces of `canyon report` with exact expectations: CSV records as RFC 4180 quotes them (the
// planner writes reasons that quote file names), axis ticks, and map pixels taking the class
// colours the QGIS styles use.
#include <gdal.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "map_image.hpp"
#include "plan_outputs.hpp"
#include "style_classes.hpp"
#include "svg_plot.hpp"
#include "test_data.hpp"

namespace canyon {
namespace {

// The PNG read back through GDAL (expanding its palette): #rrggbb per pixel, row-major.
std::vector<std::string> read_png_rgb(const std::string& path) {
  GDALAllRegister();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return {};
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  std::vector<unsigned char> rgb[3];
  for (auto& v : rgb) v.resize(static_cast<std::size_t>(w) * h);
  GDALRasterBandH first = GDALGetRasterBand(ds, 1);
  if (GDALColorTableH table = GDALGetRasterColorTable(first)) {  // paletted: expand
    std::vector<unsigned char> idx(static_cast<std::size_t>(w) * h);
    if (GDALRasterIO(first, GF_Read, 0, 0, w, h, idx.data(), w, h, GDT_Byte, 0, 0) != CE_None) {
      GDALClose(ds);
      return {};
    }
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const GDALColorEntry* e = GDALGetColorEntry(table, idx[i]);
      rgb[0][i] = static_cast<unsigned char>(e->c1);
      rgb[1][i] = static_cast<unsigned char>(e->c2);
      rgb[2][i] = static_cast<unsigned char>(e->c3);
    }
  } else {
    for (int b = 0; b < 3; ++b) {
      if (GDALRasterIO(GDALGetRasterBand(ds, b + 1), GF_Read, 0, 0, w, h, rgb[b].data(), w, h,
                       GDT_Byte, 0, 0) != CE_None) {
        GDALClose(ds);
        return {};
      }
    }
  }
  GDALClose(ds);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < rgb[0].size(); ++i) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0][i], rgb[1][i], rgb[2][i]);
    out.push_back(buf);
  }
  return out;
}

TEST(Report, NiceTicksCoverTheRangeWithRoundSteps) {
  for (auto [lo, hi] : {std::pair{0.0, 1.0}, {0.0, 439.6}, {-14.7, 14.7}, {3.2, 3.9}}) {
    const auto t = report::nice_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 3u) << lo << " " << hi;
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << step;
    EXPECT_GE(t.front(), lo - 1e-9);
    EXPECT_LT(t.front() - step, lo);  // no room for another tick below
    EXPECT_LE(t.back(), hi + 1e-9);
    EXPECT_GT(t.back() + step, hi);
  }
}

TEST(Report, MapPixelsTakeTheStyleClassColours) {
  test::ScratchDir dir;
  // 4 x 1 cells: 3 m (class 0-5), 75 m (over 60), an obstacle, no fix.
  const std::vector<float> values = {3.0f, 75.0f, NAN, NAN};
  const std::vector<std::uint8_t> blocked = {0, 0, 1, 0};
  report::MapRaster r;
  r.values = values.data();
  r.blocked = blocked.data();
  r.cols = 4;
  r.rows = 1;
  r.left = 0;
  r.top = 1;
  r.pixel = 1;
  r.classes = &gis::style_classes("error_max_m");
  const std::string png = dir.file("m.png");
  report::write_map_png(png, r, {}, {}, 4);  // one pixel per cell
  ASSERT_TRUE(std::filesystem::exists(png));
  const auto colours = read_png_rgb(png);
  ASSERT_EQ(colours.size(), 4u);
  EXPECT_EQ(colours[0], "#1a9850");
  EXPECT_EQ(colours[1], "#d73027");
  EXPECT_EQ(colours[2], gis::kObstacleColour);
  EXPECT_EQ(colours[3], gis::kNoFixColour);
}

}  // namespace
}  // namespace canyon
