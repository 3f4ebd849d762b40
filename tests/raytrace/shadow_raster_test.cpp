// The fast engine's direct-path shadow raster against the exact segment test, cell by cell:
// every cell the raster calls Visible or Blocked must get that answer from
// Scene::segment_blocked (the brute-force reference here: one exact 2.5D test per cell), with
// no exception. Uncertain cells (within 1e-5 m of a shadow edge, or rows through a projected
// vertex) go to the exact test in the engine, so they cannot disagree; the test also bounds
// their share, since a raster that leaves everything Uncertain would be correct and useless.
#include "shadow_raster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/city/terrain.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_sky.hpp"
#include "synthetic_scene.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using detail::DirectState;

namespace {

struct Tally {
  std::size_t cells = 0, uncertain = 0, wrong = 0, blocked = 0;
};

void compare(const Scene& scene, const GridLayer& g, const Vec3& sat, Tally& t) {
  const auto state = detail::direct_shadow_raster(scene, g, sat);
  ASSERT_EQ(state.size(), g.size());
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Vec3 r = g.cell(i, j);
      if (scene.prism_containing(r) >= 0) continue;  // receivers inside trace nothing
      const DirectState s = state[static_cast<std::size_t>(j) * g.nx + i];
      ++t.cells;
      if (s == DirectState::Uncertain) {
        ++t.uncertain;
        continue;
      }
      const bool blocked = scene.segment_blocked(r, sat) >= 0;
      t.blocked += blocked;
      if (blocked != (s == DirectState::Blocked)) {
        if (++t.wrong <= 5) {
          ADD_FAILURE() << "cell " << i << "," << j << " z " << g.z << ": raster says "
                        << (s == DirectState::Blocked ? "blocked" : "visible");
        }
      }
    }
  }
}

}  // namespace

// Every satellite above 5 deg at 14:00Z over 200 x 200 m of the shared Manhattan model at 1 m,
// at street level, 30 m and 60 m.
TEST(ShadowRaster, AgreesWithTheExactTestOnManhattan) {
  const auto model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
  const Scene scene(model);
  GridLayer g;
  g.spacing = 1.0;
  g.nx = g.ny = 200;
  g.x0 = 588110.0;
  g.y0 = 4514560.0;
  const SceneFrame frame(model.crs, g.x0 + 100, g.y0 + 100, 0.0);
  const std::vector<Vec3> sats = test::manhattan_satellites(frame, "2026-04-27T14:00:00Z");
  ASSERT_GE(sats.size(), 20u);
  Tally tally;
  for (double z : {2.0, 30.0, 60.0}) {
    g.z = z;
    for (const Vec3& s : sats) compare(scene, g, s, tally);
  }
  EXPECT_EQ(tally.wrong, 0u);
  EXPECT_GT(tally.blocked, tally.cells / 10);  // street canyons: plenty of shadow
  // Edges are 1-D: the 1e-5 m band holds almost no cell centres; rows through a projected
  // vertex hold more. Measured: see the printout (bound set well above it).
  EXPECT_LT(tally.uncertain, tally.cells / 20);
  std::printf("shadow raster: %zu cells x satellites, %.2f %% uncertain, %.1f %% blocked\n",
              tally.cells, 100.0 * tally.uncertain / tally.cells,
              100.0 * tally.blocked / tally.cells);
}

// Synthetic cases: a courtyard building (a hole), an elevated deck (base above the layer: its
// shadow starts away from its footprint and receivers under it lose the sky above it), a
// layer cutting through a building, grid-aligned edges that put cell centres exactly on shadow
// lines, and low and high satellites in several azimuths.
TEST(ShadowRaster, AgreesWithTheExactTestOnSyntheticBuildings) {
  city::CityModel model;
  model.crs = geo::Crs::from_epsg(32618);
  city::Building court = box("court", 10, 10, 50, 50, 40);
  court.footprint.holes = {{{20, 20}, {20, 40}, {40, 40}, {40, 20}}};  // clockwise
  model.buildings = {court, box("deck", 60, 0, 70, 80, 12, 8),
                     box("tower", 75.5, 60.25, 90, 75, 90)};
  const Scene scene(model);
  GridLayer g;
  g.spacing = 0.5;
  g.nx = g.ny = 240;
  g.x0 = -10;
  g.y0 = -10;
  Tally tally;
  for (double z : {0.0, 5.0, 10.0, 40.0}) {
    g.z = z;
    for (double az : {0.0, 37.0, 90.0, 135.0, 200.0, 270.0, 315.0}) {
      for (double el : {8.0, 30.0, 60.0, 89.0}) {
        const double a = az * geo::kDegToRad, e = el * geo::kDegToRad;
        const Vec3 c(50, 50, z);
        const Vec3 sat =
            c + 2.0e7 * Vec3(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
        compare(scene, g, sat, tally);
      }
    }
  }
  EXPECT_EQ(tally.wrong, 0u);
  EXPECT_GT(tally.blocked, tally.cells / 20);
  EXPECT_LT(tally.uncertain, tally.cells / 10);
  std::printf("synthetic: %zu cells x satellites, %.2f %% uncertain\n", tally.cells,
              100.0 * tally.uncertain / tally.cells);
}

// A small layer (a band block of a sloping layer is one) among towers up to 750 m away in every
// direction: the raster visits only the prisms whose shadow can reach the layer (the strip from
// it towards the satellite), so a tower whose shadow does reach it must still be found. The
// satellites' azimuths include the towers' bearings, at elevations low enough for 90-150 m
// towers to shadow the layer from there (150 m casts 1.07 km at 8 deg): the test fails if any
// of those shadows is lost, and checks that some are there.
TEST(ShadowRaster, AgreesWithTheExactTestOnASmallLayerAmongFarTowers) {
  city::CityModel model;
  model.crs = geo::Crs::from_epsg(32618);
  for (int k = 0; k < 8; ++k) {
    const double bearing = 45.0 * k * geo::kDegToRad;
    const double d = 150.0 + 100.0 * k;  // 150 .. 850 m
    const double x = d * std::sin(bearing), y = d * std::cos(bearing);
    model.buildings.push_back(
        box("tower" + std::to_string(k), x - 10, y - 10, x + 10, y + 10, k % 2 ? 90.0 : 150.0));
  }
  model.buildings.push_back(box("deck", -15, 180, 15, 220, 40, 30));  // raised, 200 m north
  const Scene scene(model);
  GridLayer g;
  g.spacing = 0.5;
  g.nx = g.ny = 40;
  g.x0 = g.y0 = -10;
  Tally tally;
  for (double z : {0.0, 20.0}) {
    g.z = z;
    for (int k = 0; k < 16; ++k) {
      for (double el : {8.0, 12.0, 20.0, 45.0}) {
        const double a = 22.5 * k * geo::kDegToRad, e = el * geo::kDegToRad;
        const Vec3 sat =
            2.0e7 * Vec3(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
        compare(scene, g, sat, tally);
      }
    }
  }
  EXPECT_EQ(tally.wrong, 0u);
  EXPECT_GT(tally.blocked, tally.cells / 50);  // far shadows do cover the layer
  EXPECT_LT(tally.uncertain, tally.cells / 10);
  std::printf("far towers: %zu cells x satellites, %.2f %% blocked, %.2f %% uncertain\n",
              tally.cells, 100.0 * tally.blocked / tally.cells,
              100.0 * tally.uncertain / tally.cells);
}

// Terrain blocks (2 m boxes of the ground that rises above the receivers' cone) are filled as
// one convex shadow each, not roof and walls: a ridge east of the layer, 30 m high, and a
// building between, at satellites low in the east (the ridge's shadow covers the layer) and
// elsewhere. Layers on the flat ground at 1.5 m and 6 m.
TEST(ShadowRaster, AgreesWithTheExactTestOverTerrainBlocks) {
  const auto ridge_z = [](double x, double y) {
    const double crest = 30.0 - 0.002 * y * y;  // a crest bending down to the north and south
    if (x <= 40 || x >= 160) return 0.0;
    return std::max(0.0, x <= 100 ? crest * (x - 40) / 60 : crest * (160 - x) / 60);
  };
  std::vector<city::GroundPoint> pts;
  for (double x = -300; x <= 300; x += 10)
    for (double y = -300; y <= 300; y += 10) pts.push_back({x, y, ridge_z(x, y)});
  city::CityModel model;
  model.crs = geo::Crs::from_epsg(32654);
  model.buildings = {box("hall", 10, -10, 25, 5, 18)};
  model.terrain = std::make_shared<const city::Terrain>(
      city::Terrain::from_points(pts, -280, -280, 280, 280, 1.0));
  GridLayer g;
  g.spacing = 0.5;
  g.nx = 80, g.ny = 120;
  g.x0 = -20, g.y0 = -30;
  SceneOptions o;
  o.terrain.receivers = std::array<double, 4>{g.x0, g.y0, g.x0 + 40, g.y0 + 60};
  o.terrain.receiver_agl_m = 1.5;
  o.terrain.mask_deg = 5;
  o.terrain.block_m = 2;
  const Scene scene(model, o);
  ASSERT_GT(scene.prisms().size(), 100u + static_cast<std::size_t>(scene.building_prisms()));
  Tally tally;
  for (double z : {1.5, 6.0}) {
    g.z = z;
    for (double az : {60.0, 80.0, 95.0, 110.0, 130.0, 270.0}) {
      for (double el : {6.0, 9.0, 14.0, 25.0})
        compare(scene, g, canyon::test::satellite(Vec3(0, 0, 0), az, el), tally);
    }
  }
  EXPECT_EQ(tally.wrong, 0u);
  EXPECT_GT(tally.blocked, tally.cells / 5);  // the ridge does shadow the layer
  EXPECT_LT(tally.uncertain, tally.cells / 10);
  std::printf("terrain: %zu cells x satellites, %.2f %% blocked, %.2f %% uncertain\n", tally.cells,
              100.0 * tally.blocked / tally.cells, 100.0 * tally.uncertain / tally.cells);
}
