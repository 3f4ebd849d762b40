// Which footprints the shadow rasters may fill as one convex hull (convex_ring.hpp). Calling a
// ring convex when it is not would make rasters say Blocked where nothing blocks, so the test
// is checked on crafted rings at the edges of its tolerance, and on every footprint of the
// shared Manhattan model against two independent facts: a convex ring's hull holds no point
// outside the ring (sampled), and a ring that is not convex has less area than its hull (but for
// a few degenerate ones, left out on purpose).
#include "convex_ring.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "canyon/city/city_model.hpp"
#include "geometry2d.hpp"
#include "manhattan_sky.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using detail::is_convex_ring;

namespace {

std::vector<Vec2> regular(int n, double r, int turns = 1) {
  std::vector<Vec2> ring;
  for (int k = 0; k < n * turns; ++k) {
    const double t = 2 * M_PI * k / n;
    ring.emplace_back(1000 + r * std::cos(t), 2000 + r * std::sin(t));
  }
  return ring;
}

// Even-odd point in ring (an independent test from the one under test).
bool inside(const std::vector<Vec2>& ring, const Vec2& p) {
  bool in = false;
  for (std::size_t k = 0, j = ring.size() - 1; k < ring.size(); j = k++) {
    const Vec2& a = ring[k];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      in = !in;
    }
  }
  return in;
}

double distance_to_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  double d = 1e300;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2& a = ring[k];
    const Vec2& b = ring[(k + 1) % ring.size()];
    const double t =
        std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-300), 0.0, 1.0);
    d = std::min(d, (a + t * (b - a) - p).norm());
  }
  return d;
}

}  // namespace

TEST(ConvexRing, CraftedRings) {
  const std::vector<Vec2> square = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_TRUE(is_convex_ring(square));
  EXPECT_FALSE(is_convex_ring({{0, 0}, {0, 10}, {10, 10}, {10, 0}}));          // clockwise
  EXPECT_TRUE(is_convex_ring({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}));   // collinear vertex
  EXPECT_TRUE(is_convex_ring({{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}}));  // repeated vertex
  EXPECT_FALSE(is_convex_ring({{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}}));  // an L
  // A dent far below every raster margin (1e-5 m) is within the tolerance; one of 1e-6 m is not.
  EXPECT_TRUE(is_convex_ring({{0, 0}, {5, 1e-12}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_FALSE(is_convex_ring({{0, 0}, {5, 1e-6}, {10, 0}, {10, 10}, {0, 10}}));
  // A pentagram turns the same way at every vertex but crosses itself; a square wound twice
  // has every vertex on the left of every edge but twice its hull's area.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) star.push_back(regular(5, 10)[static_cast<std::size_t>(2 * k % 5)]);
  EXPECT_FALSE(is_convex_ring(star));
  EXPECT_FALSE(is_convex_ring(regular(4, 10, 2)));
  // Degenerate rings, and the size the O(n^2) test stops at.
  EXPECT_FALSE(is_convex_ring({{0, 0}, {10, 0}}));
  EXPECT_FALSE(is_convex_ring({{0, 0}, {5, 0}, {10, 0}}));
  EXPECT_TRUE(is_convex_ring(regular(64, 10)));
  EXPECT_FALSE(is_convex_ring(regular(65, 10)));
}

TEST(ConvexRing, ManhattanFootprints) {
  const city::CityModel model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
  const Scene scene(model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t convex = 0, outside = 0, samples = 0, others = 0, missed = 0;
  for (int k = 0; k < scene.building_prisms(); ++k) {
    const Prism& p = scene.prisms()[static_cast<std::size_t>(k)];
    const std::vector<Vec2>& ring = p.rings[0];
    const std::vector<Vec2> hull = detail::convex_hull(ring);
    if (!p.convex) {
      // Not convex, or not tested (holes, more than 64 vertices). Leaving a convex ring out
      // only costs speed: rings with a degenerate spike (a vertex sticking out along an edge,
      // 0.2 mm in one footprint here) have their hull's area and are left out, as they should
      // be by a test that only trusts what it can prove. Few of them.
      if (p.rings.size() == 1 && ring.size() <= 64) {
        ++others;
        missed += !(detail::signed_area(ring) < detail::signed_area(hull) * (1 - 1e-12));
      }
      continue;
    }
    ++convex;
    EXPECT_EQ(p.rings.size(), 1u);
    // Points of the hull (fans from its first vertex) farther than 1e-6 m from the ring's
    // outline must be inside the ring.
    for (int n = 0; n < 200; ++n) {
      const std::size_t t = 1 + static_cast<std::size_t>(unit(rng) * (hull.size() - 2));
      double a = unit(rng), b = unit(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vec2 q = hull[0] + a * (hull[t] - hull[0]) + b * (hull[t + 1] - hull[0]);
      if (distance_to_ring(ring, q) < 1e-6) continue;
      ++samples;
      outside += !inside(ring, q);
    }
  }
  EXPECT_EQ(outside, 0u);
  // The model's rectangles and simple blocks (281 of its 1,231 footprints, measured).
  EXPECT_GT(convex, 200u);
  EXPECT_GT(others, 500u);
  EXPECT_LT(missed, others / 100);
  EXPECT_GT(samples, convex * 150);
}
