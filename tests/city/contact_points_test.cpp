// Contact points against independent references: an analytic square, and a brute-force count
// over every wall of every building (plain double arithmetic, no index, no CGAL; a source
// feature counts once) on random cells of the shared Manhattan and PLATEAU Shibuya models.
#include "canyon/city/contact_points.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "test_data.hpp"

using namespace canyon;

namespace {

city::Building square(const std::string& id, double x0, double y0, double size, double top) {
  city::Building b;
  b.id = id;
  b.footprint.outer = {{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}};
  b.base_m = 0;
  b.top_m = top;
  return b;
}

double point_segment_distance(double px, double py, const geo::XY& a, const geo::XY& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}

// Brute force: distance to every edge of every ring.
double wall_distance(const city::Building& b, double x, double y) {
  double d = INFINITY;
  const auto ring = [&](const city::Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i)
      d = std::min(d, point_segment_distance(x, y, r[i], r[(i + 1) % r.size()]));
  };
  ring(b.footprint.outer);
  for (const auto& h : b.footprint.holes) ring(h);
  return d;
}

double corner_distance(const city::Building& b, double x, double y) {
  double d = INFINITY;
  const auto ring = [&](const city::Ring& r) {
    for (const auto& p : r) d = std::min(d, std::hypot(x - p.x, y - p.y));
  };
  ring(b.footprint.outer);
  for (const auto& h : b.footprint.holes) ring(h);
  return d;
}

}  // namespace

TEST(ContactPoints, AnalyticSquare) {
  city::CityModel m;
  m.buildings = {square("a", 0, 0, 10, 30), square("low", 100, 0, 10, 5)};
  const city::ContactPointIndex idx(m, 10.0);  // the 5 m building is below the layer
  EXPECT_EQ(idx.buildings(), 1u);
  const auto exact = city::ContactMethod::ExactWalls;
  const auto corners = city::ContactMethod::SampledCorners;
  // (5, -3): 3 m from the south wall, sqrt(25 + 9) = 5.83 m from the nearest corners.
  EXPECT_EQ(idx.count(5, -3, 2.999, exact), 0);
  EXPECT_EQ(idx.count(5, -3, 3.0, exact), 1);  // closed: exactly at the radius counts
  EXPECT_EQ(idx.count(5, -3, 5.8, corners), 0);
  EXPECT_EQ(idx.count(5, -3, 5.84, corners), 1);
  // Inside the footprint, 2 m from the west wall.
  EXPECT_EQ(idx.count(2, 5, 1.9, exact), 0);
  EXPECT_EQ(idx.count(2, 5, 2.0, exact), 1);
  // The low building never counts, however close; "a" is 95 m from (105, -1).
  EXPECT_EQ(idx.count(105, -1, 50, exact), 0);
  EXPECT_EQ(idx.count(105, -1, 95.01, exact), 1);
}

// The parts of one source feature (a multi-polygon's polygons) are one building: counted once.
TEST(ContactPoints, PartsOfOneFeatureCountOnce) {
  city::CityModel m;
  m.buildings = {square("a#1", 0, 0, 10, 30), square("a#2", 20, 0, 10, 30),
                 square("b", 40, 0, 10, 30)};
  for (auto& b : m.buildings) b.file = "f.geojson", b.layer = "l";
  m.buildings[0].feature = m.buildings[1].feature = 7;
  m.buildings[2].feature = 8;
  const city::ContactPointIndex idx(m, 10.0);
  EXPECT_EQ(idx.buildings(), 3u);
  for (const auto method : {city::ContactMethod::ExactWalls, city::ContactMethod::SampledCorners}) {
    // Walls 5 m away, corners 7.07 m: both methods see both neighbours within 7.1 m.
    EXPECT_EQ(idx.count(15, 5, 7.1, method), 1) << "both parts of feature 7";
    EXPECT_EQ(idx.count(35, 5, 7.1, method), 2) << "a part of 7 and b";
  }
}

// Brute force over the structures (source features) standing at z.
void expect_brute_force(const city::CityModel& model, const std::vector<double>& zs, int per_z,
                        double r_max, std::uint64_t seed) {
  const auto e = model.extent();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(e.min_x, e.max_x), uy(e.min_y, e.max_y);
  std::uniform_real_distribution<double> ur(0.5, r_max);
  long cells = 0, positive = 0, merged = 0;
  for (double z : zs) {
    const city::ContactPointIndex idx(model, z);
    for (int k = 0; k < per_z; ++k) {
      const double x = ux(rng), y = uy(rng), r = ur(rng);
      std::set<std::tuple<std::string, std::string, long>> walls, corners;
      long parts = 0;
      for (const auto& b : model.buildings) {
        if (!(b.base_m <= z && z < b.top_m)) continue;
        const double dw = wall_distance(b, x, y), dc = corner_distance(b, x, y);
        ASSERT_GT(std::abs(dw - r), 1e-6);
        if (dw <= r) walls.insert({b.file, b.layer, b.feature}), ++parts;
        if (dc <= r) corners.insert({b.file, b.layer, b.feature});
      }
      EXPECT_EQ(idx.count(x, y, r, city::ContactMethod::ExactWalls), static_cast<int>(walls.size()))
          << "cell " << x << "," << y << " r " << r << " z " << z;
      EXPECT_EQ(idx.count(x, y, r, city::ContactMethod::SampledCorners),
                static_cast<int>(corners.size()));
      ++cells;
      positive += !walls.empty();
      merged += parts > static_cast<long>(walls.size());
    }
  }
  std::printf("CP vs brute force: %ld random cells, %ld with CP > 0, %ld with parts merged\n",
              cells, positive, merged);
  EXPECT_GT(positive, cells / 3);  // the test exercises real counts, not only zeros
}

// PLATEAU Shibuya with the LoD2 bridges: a viaduct's columns are one structure.
TEST(ContactPoints, MatchesBruteForceOnPlateauStructures) {
  const auto model = city::load_city({test::shared("city/shibuya_plateau_lod1.gpkg"),
                                      test::shared("city/shibuya_plateau_bridges.gpkg")});
  expect_brute_force(model, {16.0, 25.0}, 60, 60.0, 19);
}

TEST(ContactPoints, MatchesBruteForceOnManhattan) {
  const auto model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
  expect_brute_force(model, {2.0, 45.0}, 150, 120.0, 20261214);
}
