// A layer over sloping ground is traced band by band on blocks of cells (banded_layer.hpp).
// Reference: each band's elevation traced as one whole planar layer (the engine's own answer,
// checked against the CGAL engine elsewhere). Blocks, the choice of block size and the
// per-satellite reach culling (shadow_reach.hpp) must not change any pair: class, wall and
// extra path are compared bit for bit.
#include "canyon/raytrace/banded_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <utility>

#include "canyon/city/city_model.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene.hpp"
#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::satellite;

namespace {

// 30 boxes of 8-60 m on a 200 x 200 m block, some far outside the layer (their shadows reach
// it only for low satellites), one tall tower 400 m away.
city::CityModel city_of_boxes() {
  city::CityModel m;
  m.crs = geo::Crs::from_epsg(32654);
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> xy(-100, 100), size(6, 18), top(8, 60);
  for (int k = 0; k < 30; ++k) {
    city::Building b;
    b.id = "b" + std::to_string(k);
    const double x = xy(rng), y = xy(rng), w = size(rng), d = size(rng);
    b.footprint.outer = {{x, y}, {x + w, y}, {x + w, y + d}, {x, y + d}};
    b.top_m = top(rng);
    m.buildings.push_back(b);
  }
  city::Building tower;
  tower.id = "tower";
  tower.footprint.outer = {{400, -20}, {430, -20}, {430, 10}, {400, 10}};
  tower.top_m = 150;
  m.buildings.push_back(tower);
  return m;
}

}  // namespace

TEST(BandedLayer, BlocksGiveWhatEachBandsWholeLayerGives) {
  const city::CityModel model = city_of_boxes();
  const Scene scene(model);
  const auto engine = make_fast_engine(scene);
  GridLayer grid;
  grid.x0 = -60, grid.y0 = -50, grid.spacing = 1.0, grid.nx = 120, grid.ny = 100;
  // A ground rising 6 m across the layer diagonally with a bump: strips of bands that wander,
  // the case where one bounding rectangle per band would cover most of the layer.
  std::vector<double> z(grid.size());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i)
      z[static_cast<std::size_t>(j) * grid.nx + i] =
          1.5 + 0.03 * i + 0.025 * j + 0.8 * std::sin(0.09 * i) * std::cos(0.07 * j);
  const Banding banding = band_cells(z);
  ASSERT_GT(banding.band_z.size(), 10u);
  for (std::size_t c = 0; c < z.size(); ++c)  // the receiver moves by at most half a band
    EXPECT_LE(std::abs(banding.band_z[static_cast<std::size_t>(banding.band_of_cell[c])] - z[c]),
              0.25 + 1e-12);

  std::vector<Vec3> sats;
  const Vec3 c(0, 0, 0);
  for (double el : {8.0, 15.0, 30.0, 55.0, 80.0})
    for (double az : {10.0, 100.0, 200.0, 290.0}) sats.push_back(satellite(c, az + el, el));

  GridResult banded, scratch;
  trace_banded(*engine, grid, banding, sats, banded, scratch);
  // Small blocks everywhere (a call is free), then whole bands (a call costs everything).
  for (double call_cost : {0.0, 1e12}) {
    std::vector<std::vector<CellRect>> rects;
    for (std::size_t b = 0; b < banding.band_z.size(); ++b)
      rects.push_back(band_rectangles(grid, banding, static_cast<int>(b), call_cost));
    GridResult other;
    trace_banded(*engine, grid, banding, sats, other, scratch, rects);
    EXPECT_TRUE(other.cls == banded.cls) << call_cost;
    EXPECT_TRUE(other.wall == banded.wall) << call_cost;
  }

  long compared = 0, reflected = 0;
  for (std::size_t b = 0; b < banding.band_z.size(); ++b) {
    GridLayer whole = grid;
    whole.z = banding.band_z[b];
    const GridResult ref = engine->trace_grid(whole, sats);
    for (std::size_t cell = 0; cell < grid.size(); ++cell) {
      if (static_cast<std::size_t>(banding.band_of_cell[cell]) != b) continue;
      ASSERT_EQ(banded.inside[cell], ref.inside[cell]) << cell;
      for (std::size_t s = 0; s < sats.size(); ++s) {
        const std::size_t p = banded.at(s, cell), q = ref.at(s, cell);
        ASSERT_EQ(banded.cls[p], ref.cls[q]) << "cell " << cell << " satellite " << s;
        ASSERT_EQ(banded.wall[p], ref.wall[q]) << "cell " << cell << " satellite " << s;
        if (ref.wall[q] >= 0) {
          ++reflected;
          ASSERT_EQ(banded.extra_path_m[p], ref.extra_path_m[q]);
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, static_cast<long>(grid.size() * sats.size()));
  EXPECT_GT(reflected, 1000);  // the comparison covers reflections, not only shadows
}

// The memo trace_banded passes from band to band (engine.hpp, TraceMemo): each wall's leg-2
// work for a satellite, made at the lowest layer that needed it, serves the higher layers.
// Reference: every layer traced without a memo. Layers in ascending order (the reuse), then one
// below them with the same memo (work made higher up must not serve it), each on a few blocks
// of cells; class, wall and extra path bit for bit.
TEST(BandedLayer, MemoFromLowerLayersGivesTheSameAnswers) {
  const city::CityModel model = city_of_boxes();
  const Scene scene(model);
  const auto engine = make_fast_engine(scene);
  std::vector<Vec3> sats;
  const Vec3 c(0, 0, 0);
  for (double el : {8.0, 15.0, 30.0, 55.0})
    for (double az : {10.0, 100.0, 200.0, 290.0}) sats.push_back(satellite(c, az + el, el));

  std::unique_ptr<TraceMemo> memo;
  GridResult with, without;
  long compared = 0, reflected = 0;
  for (double z : {1.5, 4.0, 9.0, 22.0, 0.5}) {
    for (const auto& [x0, y0] :
         {std::pair{-60.0, -50.0}, std::pair{0.0, -50.0}, std::pair{-60.0, 10.0}}) {
      GridLayer grid;
      grid.x0 = x0, grid.y0 = y0, grid.spacing = 1.0, grid.nx = 60, grid.ny = 60, grid.z = z;
      engine->trace_grid(grid, sats, with, memo);
      engine->trace_grid(grid, sats, without);
      ASSERT_TRUE(with.inside == without.inside);
      for (std::size_t k = 0; k < without.cls.size(); ++k) {
        ASSERT_EQ(with.cls[k], without.cls[k]) << "z " << z << " pair " << k;
        ASSERT_EQ(with.wall[k], without.wall[k]) << "z " << z << " pair " << k;
        if (without.wall[k] >= 0) {
          ++reflected;
          ASSERT_EQ(with.extra_path_m[k], without.extra_path_m[k]);
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(reflected, 10000);
  EXPECT_EQ(compared, 15L * 3600 * static_cast<long>(sats.size()));
  // A memo made for other satellites is not used: the same memo with the satellites moved far
  // across the sky (their old lists would miss the prisms towards the new directions).
  std::vector<Vec3> moved;
  for (double el : {12.0, 20.0, 40.0, 70.0})
    for (double az : {60.0, 150.0, 250.0, 340.0}) moved.push_back(satellite(c, az + el, el));
  GridLayer grid;
  grid.x0 = -60, grid.y0 = -50, grid.spacing = 1.0, grid.nx = 60, grid.ny = 60, grid.z = 1.5;
  engine->trace_grid(grid, moved, with, memo);
  engine->trace_grid(grid, moved, without);
  EXPECT_TRUE(with.cls == without.cls);
  EXPECT_TRUE(with.wall == without.wall);
}
