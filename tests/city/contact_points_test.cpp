// Contact points against independent references: an analytic square, and a brute-force count
// over every wall of every building (plain double arithmetic, no index, no CGAL) on random cells
// of the shared Manhattan model.
#include "canyon/city/contact_points.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

// Brute force: distance to every edge of every ring; a building counts when it stands at z.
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

TEST(ContactPoints, MatchesBruteForceOnManhattan) {
  const auto model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
  const auto e = model.extent();
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> ux(e.min_x, e.max_x), uy(e.min_y, e.max_y);
  std::uniform_real_distribution<double> ur(0.5, 120.0);
  long cells = 0, positive = 0, corner_less = 0;
  for (double z : {2.0, 45.0}) {
    const city::ContactPointIndex idx(model, z);
    for (int k = 0; k < 150; ++k) {
      const double x = ux(rng), y = uy(rng), r = ur(rng);
      int brute_walls = 0, brute_corners = 0;
      for (const auto& b : model.buildings) {
        if (!(b.base_m <= z && z < b.top_m)) continue;
        // Tolerance: the brute force rounds; skip the (measure-zero) cases within 1 um of r.
        const double dw = wall_distance(b, x, y), dc = corner_distance(b, x, y);
        ASSERT_GT(std::abs(dw - r), 1e-6);
        brute_walls += dw <= r;
        brute_corners += dc <= r;
      }
      EXPECT_EQ(idx.count(x, y, r, city::ContactMethod::ExactWalls), brute_walls)
          << "cell " << x << "," << y << " r " << r << " z " << z;
      EXPECT_EQ(idx.count(x, y, r, city::ContactMethod::SampledCorners), brute_corners);
      ++cells;
      positive += brute_walls > 0;
      corner_less += brute_corners < brute_walls;
    }
  }
  std::printf(
      "CP vs brute force: %ld random cells (2 heights), %ld with CP > 0, sampled corners "
      "undercount %ld of them\n",
      cells, positive, corner_less);
  EXPECT_GE(cells, 200);
  EXPECT_GT(positive, cells / 3);  // the test exercises real counts, not only zeros
}
