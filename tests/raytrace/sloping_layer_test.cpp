// A layer whose cells stand at their own heights (GridLayer::heights: a flight level over
// sloping ground), traced in one call per satellite. References, both exact and independent of
// the layer: Scene::segment_blocked per cell for the direct path's raster
// (exit_height_raster.hpp), and the fast engine's pair trace (every wall a candidate, the legs
// walking the scene index) per cell and satellite for the whole answer: class, reflecting wall
// and extra path, bit for bit. The tracer's shortcuts (rasters, regions over a range of
// heights, leg lists) may only leave work to the exact tests, never change an answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/city/terrain.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene.hpp"
#include "exit_height_raster.hpp"
#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using canyon::test::satellite;
using detail::DirectState;

namespace {

// Ground rising 30 m to the north-east across 300 m, with a ridge east of the layer.
double ground(double x, double y) {
  const double slope = 0.05 * (x + 150) + 0.05 * (y + 150);
  const double ridge = (x > 120 && x < 200) ? 25.0 * std::sin((x - 120) / 80 * geo::kPi) : 0.0;
  return std::max(0.0, slope) + ridge;
}

// Boxes standing on that ground (each from the ground at its lowest corner), a courtyard block,
// a deck raised 6 m above the ground and a tower outside the layer; terrain blocks where the
// ground rises above the receivers' cone.
struct Hillside {
  city::CityModel model;
  std::unique_ptr<Scene> scene;
  GridLayer grid;
  std::vector<double> z;  // per cell: ground + 2 m
  // `occluding_ground`: the ground's blocks in the scene (the two engines model those
  // differently: blocks below the ground for the fast one, the TIN's triangles for CGAL's).
  explicit Hillside(bool occluding_ground = true) {
    model.crs = geo::Crs::from_epsg(32650);
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> xy(-90, 90), size(6, 16), tall(6, 45);
    for (int k = 0; k < 24; ++k) {
      const double x = xy(rng), y = xy(rng), w = size(rng), d = size(rng);
      const double base = ground(x, y);
      model.buildings.push_back(
          box("b" + std::to_string(k), x, y, x + w, y + d, base + tall(rng), base));
    }
    city::Building court = box("court", -40, 60, 0, 100, ground(-40, 60) + 30, ground(-40, 60));
    court.footprint.holes = {{{-30, 70}, {-30, 90}, {-10, 90}, {-10, 70}}};
    model.buildings.push_back(court);
    const double deck = ground(30, -80);
    model.buildings.push_back(box("deck", 30, -80, 70, -60, deck + 12, deck + 6));
    model.buildings.push_back(
        box("tower", 260, -30, 290, 0, ground(260, -30) + 140, ground(260, -30)));
    std::vector<city::GroundPoint> pts;
    for (double x = -400; x <= 400; x += 10)
      for (double y = -400; y <= 400; y += 10) pts.push_back({x, y, ground(x, y)});
    model.terrain = std::make_shared<const city::Terrain>(
        city::Terrain::from_points(pts, -380, -380, 380, 380, 1.0));
    grid.x0 = -100, grid.y0 = -100, grid.spacing = 1.0, grid.nx = 200, grid.ny = 200;
    SceneOptions o;
    if (occluding_ground) o.terrain.receivers = std::array<double, 4>{-100, -100, 100, 100};
    o.terrain.receiver_agl_m = 2;
    o.terrain.mask_deg = 5;
    o.terrain.block_m = 4;
    scene = std::make_unique<Scene>(model, o);
    z.resize(grid.size());
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        z[static_cast<std::size_t>(j) * grid.nx + i] =
            ground(grid.x0 + i * grid.spacing, grid.y0 + j * grid.spacing) + 2.0;
  }
};

std::vector<Vec3> skies() {
  std::vector<Vec3> sats;
  for (double el : {7.0, 12.0, 20.0, 35.0, 60.0, 85.0})
    for (double az : {15.0, 80.0, 100.0, 170.0, 230.0, 300.0})
      sats.push_back(satellite(Vec3(0, 0, 0), az + el, el));
  // Two near the horizon, across the slope and down it: the receivers' feet spread by
  // kilometres (at 0.05 deg, 30 m of relief puts them 34 km apart, past the raster's size
  // limit: the exact test decides those).
  sats.push_back(satellite(Vec3(0, 0, 0), 225, 0.8));
  sats.push_back(satellite(Vec3(0, 0, 0), 200, 0.05));
  return sats;
}

}  // namespace

// Every cell the exit-height raster calls Visible or Blocked gets that answer from the exact
// segment test; Uncertain (within 1e-5 m of a bound, or squares a face only touches) stays a
// small share, since a raster that leaves everything Uncertain would be correct and useless.
TEST(SlopingLayer, ExitHeightStatesAgreeWithTheExactTest) {
  const Hillside h;
  ASSERT_GT(h.scene->prisms().size(), static_cast<std::size_t>(h.scene->building_prisms()) + 50);
  const GridLayer g = with_heights(h.grid, h.z);
  std::size_t cells = 0, uncertain = 0, blocked = 0, wrong = 0;
  std::vector<DirectState> state;
  const std::vector<Vec3> sats = skies();
  std::vector<std::size_t> sat_uncertain(sats.size(), 0), sat_cells(sats.size(), 0);
  for (std::size_t k = 0; k < sats.size(); ++k) {
    const Vec3& sat = sats[k];
    detail::direct_states_at_heights(*h.scene, g, sat, state);
    ASSERT_EQ(state.size(), g.size());
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Vec3 r = g.cell(i, j);
        if (h.scene->prism_containing(r) >= 0) continue;
        ++sat_cells[k];
        const DirectState s = state[static_cast<std::size_t>(j) * g.nx + i];
        if (s == DirectState::Uncertain) ++sat_uncertain[k];
        // The two near the horizon (the last) are checked for right answers, not counted in
        // the share.
        const bool counted = k + 2 < sats.size();
        cells += counted;
        if (s == DirectState::Uncertain) {
          uncertain += counted;
          continue;
        }
        const bool exact = h.scene->segment_blocked(r, sat) >= 0;
        blocked += exact && counted;
        if (exact != (s == DirectState::Blocked) && ++wrong <= 5)
          ADD_FAILURE() << "cell " << i << "," << j << " at " << r.z() << " m: raster says "
                        << (s == DirectState::Blocked ? "blocked" : "visible");
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
  // At 0.8 deg the raster still answers most receivers; at 0.05 deg the feet spread past its
  // size limit and every receiver goes to the exact test (checked above to be right).
  EXPECT_LT(sat_uncertain[sats.size() - 2], sat_cells[sats.size() - 2] / 2);
  EXPECT_EQ(sat_uncertain.back(), sat_cells.back());
  EXPECT_GT(blocked, cells / 10);  // buildings and the ridge do shadow the hillside
  // More than a plane's raster leaves (shadow_raster_test: < 5 %): across a square a wall's
  // exit height varies by the square's width times tan(elevation), so the receivers within about
  // a square of where the ground crosses a shadow's edge are left to the exact test; measured
  // 10.5 % on this deliberately dense, steep scene (1 m squares, 24 buildings, a ridge).
  EXPECT_LT(uncertain, cells / 8);
  std::printf("sloping raster: %zu cells x satellites, %.2f %% blocked, %.2f %% uncertain\n", cells,
              100.0 * blocked / cells, 100.0 * uncertain / cells);
}

// The whole layer in one call against each cell traced alone at its own height.
TEST(SlopingLayer, OneCallGivesEachCellsOwnTrace) {
  const Hillside h;
  const auto engine = make_fast_engine(*h.scene);
  const std::vector<Vec3> sats = skies();
  // A 160 x 120 part of the layer, off the grid's origin (tiles cut across the hillside).
  GridLayer part = h.grid;
  part.x0 = -83.5, part.y0 = -61.0, part.nx = 160, part.ny = 120;
  std::vector<double> z(part.size());
  for (int j = 0; j < part.ny; ++j)
    for (int i = 0; i < part.nx; ++i)
      z[static_cast<std::size_t>(j) * part.nx + i] =
          ground(part.x0 + i, part.y0 + j) + 2.0 + 0.7 * std::sin(0.3 * i) * std::cos(0.2 * j);
  const GridLayer g = with_heights(part, z);
  const GridResult res = engine->trace_grid(g, sats);
  long compared = 0, reflected = 0, inside = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      const Vec3 r = g.cell(i, j);
      ASSERT_EQ(res.inside[c] != 0, h.scene->prism_containing(r) >= 0) << i << "," << j;
      if (res.inside[c]) {
        ++inside;
        continue;
      }
      for (std::size_t s = 0; s < sats.size(); ++s) {
        const TraceResult t = engine->trace(r, sats[s]);
        const std::size_t k = res.at(s, c);
        ASSERT_EQ(res.cls[k], t.cls) << "cell " << i << "," << j << " satellite " << s;
        ASSERT_EQ(res.wall[k], t.reflection ? t.reflection->wall : -1)
            << "cell " << i << "," << j << " satellite " << s;
        if (t.reflection) {
          ++reflected;
          ASSERT_EQ(res.extra_path_m[k], static_cast<float>(t.reflection->extra_path_m));
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(inside, 100);       // some cells fall in buildings
  EXPECT_GT(reflected, 20000);  // reflections are compared, not only shadows
  std::printf("sloping layer: %ld pairs, %ld reflected\n", compared, reflected);
}

// Independent of the fast engine's primitives: the CGAL reference engine (engine.hpp) on a
// part of the hillside, cell by cell at the cells' own heights. As on planar layers
// (engines_agree_test.cpp): the same class on >= 99.9 % of the pairs, extra paths within 1 cm.
// The buildings only: the engines' terrain differs by design (terrain_test.cpp checks each).
TEST(SlopingLayer, AgreesWithTheReferenceEngine) {
  const Hillside h(false);
  const auto fast = make_fast_engine(*h.scene);
  const auto reference = make_reference_engine(*h.scene);
  std::vector<Vec3> sats;
  for (double el : {9.0, 25.0, 50.0})
    for (double az : {40.0, 130.0, 220.0, 310.0}) sats.push_back(satellite(Vec3(0, 0, 0), az, el));
  GridLayer part = h.grid;
  part.x0 = -30.5, part.y0 = -40.5, part.spacing = 1.5, part.nx = 60, part.ny = 60;
  std::vector<double> z(part.size());
  for (int j = 0; j < part.ny; ++j)
    for (int i = 0; i < part.nx; ++i)
      z[static_cast<std::size_t>(j) * part.nx + i] =
          ground(part.x0 + 1.5 * i, part.y0 + 1.5 * j) + 2.0;
  const GridLayer g = with_heights(part, z);
  const GridResult a = fast->trace_grid(g, sats), b = reference->trace_grid(g, sats);
  std::size_t pairs = 0, same = 0, both = 0, close = 0;
  for (std::size_t c = 0; c < g.size(); ++c) {
    ASSERT_EQ(a.inside[c], b.inside[c]) << c;
    if (a.inside[c]) continue;
    for (std::size_t s = 0; s < sats.size(); ++s) {
      const std::size_t k = a.at(s, c);
      ++pairs;
      same += a.cls[k] == b.cls[k];
      if (!std::isnan(a.extra_path_m[k]) && !std::isnan(b.extra_path_m[k])) {
        ++both;
        close += std::abs(a.extra_path_m[k] - b.extra_path_m[k]) <= 0.01;
      }
    }
  }
  EXPECT_GT(pairs, 30000u);
  EXPECT_GT(both, 1000u);
  EXPECT_GE(static_cast<double>(same) / static_cast<double>(pairs), 0.999);
  EXPECT_GE(static_cast<double>(close) / static_cast<double>(both), 0.999);
  std::printf("sloping vs reference: %zu pairs, %.4f %% same class, %zu both reflect\n", pairs,
              100.0 * static_cast<double>(same) / static_cast<double>(pairs), both);
}

// Every cell at one height through `heights`: the same answers as the planar layer (which other
// tests check against the CGAL engine), although found by the sloping path's rasters.
TEST(SlopingLayer, EqualHeightsGiveThePlanarLayersAnswers) {
  const Hillside h;
  const auto engine = make_fast_engine(*h.scene);
  const std::vector<Vec3> sats = skies();
  GridLayer planar = h.grid;
  planar.z = 32.0;
  const GridResult a = engine->trace_grid(planar, sats);
  const GridResult b =
      engine->trace_grid(with_heights(planar, std::vector<double>(planar.size(), 32.0)), sats);
  EXPECT_TRUE(a.inside == b.inside);
  EXPECT_TRUE(a.cls == b.cls);
  EXPECT_TRUE(a.wall == b.wall);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.wall.size(); ++k)
    if (a.wall[k] >= 0 && a.extra_path_m[k] != b.extra_path_m[k]) ++differ;
  EXPECT_EQ(differ, 0u);
}

// Scene::shared_to, which lets the exit-height raster leave out the buried part of a terrain
// block's wall: brute force over every pair of blocks, a wall's neighbour is the block with an
// edge of the same two corners in the opposite direction, and shared_to is its top (-inf
// without one); a building's wall has none.
TEST(SlopingLayer, TerrainWallsKnowTheBlockBeyondThem) {
  const Hillside h;
  const Scene& scene = *h.scene;
  const int first = scene.building_prisms();
  const auto& prisms = scene.prisms();
  std::size_t shared = 0;
  for (const Wall& w : scene.terrain_walls()) {
    double expect = -std::numeric_limits<double>::infinity();
    for (std::size_t p = static_cast<std::size_t>(first); p < prisms.size(); ++p) {
      const auto& ring = prisms[p].rings[0];
      for (std::size_t k = 0; k < ring.size(); ++k) {
        if (ring[k] == w.b && ring[(k + 1) % ring.size()] == w.a) expect = prisms[p].top;
      }
    }
    EXPECT_EQ(scene.shared_to(w), expect);
    shared += std::isfinite(expect);
  }
  EXPECT_GT(shared, scene.terrain_walls().size() / 2);  // most blocks have neighbours
  for (const Wall& w : scene.walls())
    EXPECT_EQ(scene.shared_to(w), -std::numeric_limits<double>::infinity());
}
