// Pieces of `canyon report` with exact expectations: CSV records as RFC 4180 quotes them (the
// planner writes reasons that quote file names), axis ticks, and map pixels taking the class
// colours the QGIS styles use.
#include <gdal.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "map_image.hpp"
#include "plan_outputs.hpp"
#include "report_data.hpp"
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

using namespace canyon;
using namespace canyon::report;

namespace {

// The page position of cairo's SVG path whose style has `style_part`, its first "M x y".
std::vector<std::pair<double, double>> path_starts(const std::string& svg,
                                                   const std::string& style_part) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t at = svg.find(style_part); at != std::string::npos;
       at = svg.find(style_part, at + 1)) {
    const std::size_t tag = svg.rfind("<path", at);
    const std::size_t d = svg.find("d=\"M ", tag);
    if (tag == std::string::npos || d == std::string::npos) continue;
    double x = 0, y = 0;
    if (std::sscanf(svg.c_str() + d + 5, "%lf %lf", &x, &y) == 2) out.push_back({x, y});
  }
  return out;
}

}  // namespace

// The legend goes to the corner with the fewest data points under it: with every point in the
// top right (where it used to be drawn always), it moves to another corner.
TEST(Report, LegendAvoidsTheData) {
  const test::ScratchDir dir;
  LineChart c;
  c.x_min = c.y_min = 0;
  c.x_max = c.y_max = 10;
  Series s{"points in the top right", "#d73027", {}, {}, false, true};
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(8.5 + 0.03 * i);
    s.y.push_back(8.5 + 0.02 * i);
  }
  c.series = {s};
  const std::string path = dir.file("legend.svg");
  write_line_chart_svg(path, c, 640, 360);
  const std::string svg = test::read_text(path);
  const auto boxes = path_starts(svg, "fill:rgb(100%,100%,100%);fill-opacity:0.85");
  ASSERT_EQ(boxes.size(), 1u) << svg.substr(0, 400);
  // Plot area: x 64 .. 624, y 34 .. 310; the top-right corner starts right of x 400 and above
  // y 100.
  EXPECT_FALSE(boxes[0].first > 400 && boxes[0].second < 100)
      << boxes[0].first << " " << boxes[0].second;
}

// Sky plot labels that would overlap move: two satellites at the same place get labels at
// different heights.
TEST(Report, SkyLabelsDoNotOverlap) {
  const test::ScratchDir dir;
  const std::string path = dir.file("sky.svg");
  write_sky_plot_svg(path, "sky", {{"G01", 45, 45, "#1a9850"}, {"G02", 45.5, 45.2, "#1a9850"}}, 10);
  const std::string svg = test::read_text(path);
  // Labels are glyph runs: <use xlink:href="#glyph..." x=".." y=".."/>; the first glyph of each
  // label sits at its own y.
  std::vector<double> ys;
  for (std::size_t at = svg.find("<use xlink:href=\"#glyph"); at != std::string::npos;
       at = svg.find("<use xlink:href=\"#glyph", at + 1)) {
    const std::size_t y = svg.find(" y=\"", at);
    ys.push_back(std::stod(svg.substr(y + 4)));
  }
  ASSERT_FALSE(ys.empty());
  std::sort(ys.begin(), ys.end());
  ys.erase(
      std::unique(ys.begin(), ys.end(), [](double a, double b) { return std::abs(a - b) < 1; }),
      ys.end());
  // Both points sit at y ~177 (north-east, 45 deg up); no ring or compass label is drawn
  // between y 170 and 192: the two labels must be on two lines there.
  int lines = 0;
  for (double y : ys) lines += y > 170 && y < 192;
  EXPECT_EQ(lines, 2);
}

// The report's maps draw a decomposed LoD2 solid as one outline (the union of its columns),
// not one per column (Shibuya's 4,746 viaduct columns hid the map); other buildings keep their
// own footprint.
TEST(Report, LodSolidColumnsAreDrawnAsTheirOutline) {
  city::CityModel model;
  const auto square = [](double x0, double y0, double x1, double y1) {
    city::Ring r = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return r;
  };
  for (int k = 0; k < 3; ++k) {  // three columns side by side: one 30 x 10 m deck
    city::Building b;
    b.footprint.outer = square(10.0 * k, 0, 10.0 * (k + 1), 10);
    b.solid = 0;
    model.buildings.push_back(b);
  }
  city::Building house;
  house.footprint.outer = square(50, 50, 60, 60);
  model.buildings.push_back(house);
  planner::SlotLayers layers;
  layers.left = -100;
  layers.top = 100;
  layers.pixel = 1;
  layers.layers.resize(1);
  layers.layers[0].grid.width = 200;
  layers.layers[0].grid.height = 200;
  const auto outlines = report::footprints_in(model, layers);
  ASSERT_EQ(outlines.size(), 2u);  // the house, and the deck as one outline
  const auto& deck = outlines.back();
  ASSERT_EQ(deck.rings.size(), 1u);
  double x0 = 1e9, x1 = -1e9, area = 0;
  const auto& r = deck.rings[0];
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    x0 = std::min(x0, r[i].x), x1 = std::max(x1, r[i].x);
    area += r[i].x * r[i + 1].y - r[i + 1].x * r[i].y;
  }
  EXPECT_DOUBLE_EQ(x0, 0.0);
  EXPECT_DOUBLE_EQ(x1, 30.0);
  EXPECT_NEAR(std::abs(area) / 2, 300.0, 1e-9);
}
