// Second-order reflections against geometry worked out by hand: a street canyon between two
// long slabs, where above one elevation the signal of a satellite behind the receiver's facade
// comes down the street off the far facade and then the near one, and below it none does;
// a footbridge that cuts the middle leg; and the reflection law at both bounce points.
#include "canyon/raytrace/double_reflection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "canyon/raytrace/engine.hpp"
#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using canyon::test::satellite;

namespace {

using World = canyon::test::BoxCity;

// A north-south street 20 m wide between two 40 m slabs (x in [-20, 0] and [20, 40]); the
// receiver 5 m from the western facade at 2 m. A satellite due east at elevation el: every
// path rises at el and must pass the eastern slab's facade (x = 20) above its 40 m top on the
// way out. Direct: after 15 m of ground (tan el >= 38 / 15, 68.5 deg). Off the western facade:
// after 5 + 20 = 25 m (56.7 deg). Off the eastern facade and then the western one: after
// 15 + 20 + 20 = 55 m (tan el >= 38 / 55, 34.6 deg), with the western bounce below that
// facade's top, 35 m out (tan el <= 38 / 35, 47.4 deg). At azimuth az every run of ground is
// 1 / sin(az) longer. The receiver's image in x = 20 and that image's in x = 0 is R - (40, 0, 0),
// so the path is longer than the direct one by 40 cos(el) sin(az), for a satellite at infinity.
std::vector<city::Building> canyon_street() {
  return {box("west", -20, -200, 0, 200, 40), box("east", 20, -200, 40, 200, 40)};
}

}  // namespace

// Tolerances: the satellite is 2e7 m away, not at infinity (|R - R''|^2 / 2D = 4e-5 m of path,
// 2e-6 rad of direction); the geometry is otherwise exact to rounding (~1e-12 m here).
TEST(DoubleReflection, StreetCanyonAsTrigonometry) {
  World w(canyon_street());
  const auto engine = make_fast_engine(*w.scene);
  const Vec3 r(5, 0, 2);
  for (double az : {80.0, 90.0, 100.0}) {
    for (double el : {36.0, 40.0, 45.0}) {
      const Vec3 s = satellite(r, az, el);
      // No direct path and no single reflection: what the double reflection is for.
      ASSERT_EQ(engine->trace(r, s).cls, SignalClass::BLOCKED) << az << " " << el;
      const DoubleReflection d = shortest_double_reflection(*w.scene, r, s);
      ASSERT_TRUE(d.valid()) << az << " " << el;
      const Wall& near = w.scene->walls()[static_cast<std::size_t>(d.near_wall)];
      const Wall& far = w.scene->walls()[static_cast<std::size_t>(d.far_wall)];
      EXPECT_NEAR(near.normal.x(), -1.0, 1e-12);  // the eastern slab's facade, facing west
      EXPECT_NEAR(far.normal.x(), 1.0, 1e-12);    // the western slab's, facing the satellite
      EXPECT_NEAR(d.near_point.x(), 20.0, 1e-9);
      EXPECT_NEAR(d.far_point.x(), 0.0, 1e-9);
      const double a = az * M_PI / 180, e = el * M_PI / 180;
      EXPECT_NEAR(d.extra_path_m, 40 * std::cos(e) * std::sin(a), 1e-4) << az << " " << el;
      // The legs' own lengths (not the image's) give the same excess.
      const double legs = (d.near_point - r).norm() + (d.far_point - d.near_point).norm() +
                          (s - d.far_point).norm();
      EXPECT_NEAR(legs - (s - r).norm(), d.extra_path_m, 1e-6);
      // The reflection law at each bounce: the outgoing direction is the incoming one mirrored
      // in the wall's plane (the vertical component unchanged).
      const auto mirror = [](Vec3 v, const Vec2& n) {
        v.head<2>() -= 2.0 * v.head<2>().dot(n) * n;
        return v;
      };
      const Vec3 in1 = (d.near_point - r).normalized(),
                 out1 = (d.far_point - d.near_point).normalized();
      const Vec3 out2 = (s - d.far_point).normalized();
      EXPECT_LT((mirror(in1, near.normal) - out1).norm(), 1e-9);
      EXPECT_LT((mirror(out1, far.normal) - out2).norm(), 1e-9);
      // Each leg rises at the satellite's elevation (seen from R: 1e-5 rad for its distance).
      EXPECT_NEAR(std::atan2(out1.z(), out1.head<2>().norm()), e, 1e-5);
    }
  }
}

TEST(DoubleReflection, NoneBelowTheElevationThatClearsTheSlab) {
  World w(canyon_street());
  const Vec3 r(5, 0, 2);
  const double threshold = std::atan(38.0 / 55.0) * 180 / M_PI;  // due east
  EXPECT_FALSE(shortest_double_reflection(*w.scene, r, satellite(r, 90, threshold - 0.05)).valid());
  EXPECT_TRUE(shortest_double_reflection(*w.scene, r, satellite(r, 90, threshold + 0.05)).valid());
  // Above the western bounce's limit the signal would meet the western facade above its top.
  EXPECT_FALSE(shortest_double_reflection(*w.scene, r, satellite(r, 90, 47.6)).valid());
  // A satellite in the west: the same two facades the other way round (the western one seen
  // from the receiver, the eastern one facing the satellite), past the western slab's facade
  // (x = 0) above 40 m after 5 + 20 + 20 m of ground, the eastern bounce below 40 m after 25 m:
  // tan el in [38 / 45, 38 / 25]. The receiver's images: (-5, 0, 2) in x = 0, then (45, 0, 2)
  // in x = 20, 40 m to the east.
  const DoubleReflection west = shortest_double_reflection(*w.scene, r, satellite(r, 270, 45));
  ASSERT_TRUE(west.valid());
  EXPECT_NEAR(west.near_point.x(), 0.0, 1e-9);
  EXPECT_NEAR(west.far_point.x(), 20.0, 1e-9);
  EXPECT_NEAR(west.extra_path_m, 40 * std::cos(45 * M_PI / 180), 1e-4);
}

// A footbridge across the street (base 15 m, top 30 m, x in [8, 12]): at 35 deg due east the
// leg from the eastern facade back to the western one crosses it at 18-21 m and is cut; the
// first leg (4-7 m there) passes under it.
TEST(DoubleReflection, ABridgeCutsTheMiddleLeg) {
  std::vector<city::Building> b = canyon_street();
  World open(b);
  b.push_back(box("bridge", 8, -3, 12, 3, 30, 15));
  World bridged(b);
  const Vec3 r(5, 0, 2);
  const Vec3 s = satellite(r, 90, 35);
  ASSERT_TRUE(shortest_double_reflection(*open.scene, r, s).valid());
  EXPECT_FALSE(shortest_double_reflection(*bridged.scene, r, s).valid());
  // Nothing at all with the satellite below the horizon.
  EXPECT_FALSE(shortest_double_reflection(*open.scene, r, satellite(r, 90, -5)).valid());
}

namespace {

// Every ordered pair of walls, by the image method written out again, legs shortened by 1 mm at
// the bounces as the search does: the search's shortest path without its reach and its wedges.
DoubleReflection every_pair(const Scene& scene, const Vec3& r, const Vec3& s) {
  DoubleReflection best;
  const auto& walls = scene.walls();
  const auto front = [](const Wall& w, const Vec3& p) { return (p.head<2>() - w.a).dot(w.normal); };
  const auto image = [](const Wall& w, Vec3 p, double d) {
    p.head<2>() -= 2 * d * w.normal;
    return p;
  };
  const auto on = [](const Wall& w, const Vec3& p) {
    const Vec2 e = w.b - w.a;
    const double u = (p.head<2>() - w.a).dot(e) / e.squaredNorm();
    return u >= 0 && u <= 1 && p.z() >= w.base && p.z() <= w.top;
  };
  const auto shrunk = [](const Vec3& p, const Vec3& q) {
    const Vec3 d = (q - p).normalized() * 1e-3;
    return std::pair<Vec3, Vec3>{p + d, q - d};
  };
  for (std::size_t i = 0; i < walls.size(); ++i) {
    for (std::size_t j = 0; j < walls.size(); ++j) {
      const Wall &a = walls[i], &b = walls[j];
      const double dr = front(a, r), ds = front(b, s);
      if (i == j || !(dr > 0) || !(ds > 0)) continue;
      const Vec3 i1 = image(a, r, dr);
      const double d1 = front(b, i1);
      if (!(d1 > 0)) continue;
      const Vec3 i2 = image(b, i1, d1);
      const Vec3 p2 = s + (i2 - s) * (ds / (ds + d1));
      const double dp = front(a, p2);
      if (!on(b, p2) || !(dp > 0)) continue;
      const Vec3 p1 = p2 + (i1 - p2) * (dp / (dp + dr));
      if (!on(a, p1) || !(front(b, p1) > 0)) continue;
      const double extra = (s - i2).norm() - (s - r).norm();
      if (best.valid() && !(extra < best.extra_path_m - 1e-6)) continue;
      const auto [r0, r1] = shrunk(r, p1);
      const auto [m0, m1] = shrunk(p1, p2);
      if (scene.segment_blocked(r, r1) >= 0 || scene.segment_blocked(m0, m1) >= 0 ||
          scene.segment_blocked(p2 + (s - p2).normalized() * 1e-3, s) >= 0)
        continue;
      best.near_wall = static_cast<int>(i), best.far_wall = static_cast<int>(j);
      best.near_point = p1, best.far_point = p2, best.extra_path_m = extra;
    }
  }
  return best;
}

}  // namespace

// A block grid of 16 boxes of 12 to 75 m between 14 m streets, and a courtyard tower: the
// search against every pair of walls, for receivers in the streets and a courtyard and
// satellites all round the sky. Tolerance: the excess path by the image distances, 2e7 m
// long, is good to ~1e-8 m here; 1e-6 m for the different way it is summed.
TEST(DoubleReflection, SearchAgreesWithEveryPair) {
  std::vector<city::Building> b;
  const double heights[16] = {12, 40, 25, 75, 30, 18, 60, 22, 45, 15, 35, 70, 20, 55, 28, 50};
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) {
      const double x0 = ix * 40.0, y0 = iy * 40.0;
      b.push_back(box("b" + std::to_string(iy * 4 + ix), x0, y0, x0 + 26, y0 + 26 - 4 * (ix % 2),
                      heights[iy * 4 + ix]));
    }
  }
  World w(std::move(b));
  int valid = 0, pairs = 0;
  for (const Vec3& r : {Vec3(33, 13, 1.5), Vec3(13, 33, 2), Vec3(73, 73, 10), Vec3(-5, 60, 2),
                        Vec3(112, 33, 1.5)}) {
    for (double az = 0; az < 360; az += 15) {
      for (double el : {12.0, 20.0, 30.0, 45.0, 60.0}) {
        const Vec3 s = satellite(r, az, el);
        const DoubleReflection got = shortest_double_reflection(*w.scene, r, s);
        const DoubleReflection want = every_pair(*w.scene, r, s);
        ++pairs;
        ASSERT_EQ(got.valid(), want.valid()) << r.transpose() << " az " << az << " el " << el;
        if (!want.valid()) continue;
        ++valid;
        EXPECT_NEAR(got.extra_path_m, want.extra_path_m, 1e-6) << az << " " << el;
        EXPECT_LT((got.near_point - want.near_point).norm(), 1e-6);
        EXPECT_LT((got.far_point - want.far_point).norm(), 1e-6);
      }
    }
  }
  // Not a vacuous agreement: a good share of the sky has a double reflection here (70 of 600).
  EXPECT_GT(valid, pairs / 10) << valid << " of " << pairs;
}
