// Roof-edge diffraction paths against geometry worked out by hand: a single knife edge (the
// excess path and v of ITU-R P.526 for a source at infinity), the Deygout choice among two
// edges, a deck the path passes under, and a satellite in view.
#include "canyon/raytrace/diffraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using canyon::test::satellite;

namespace {

using World = canyon::test::BoxCity;

// An edge at distance t (along the ground) and height h above the receiver, a satellite at
// infinity at elevation el: the path over the edge is longer than the direct one by
// |E| - E . s, and v sqrt(lambda) = c sqrt(2 / d1), c = |E| sin(a - el) the edge's clearance
// above the direct ray, d1 = |E| cos(a - el) along it, a = atan(h / t).
struct OneEdge {
  double excess, v_sqrt;
};
OneEdge one_edge(double t, double h, double el) {
  const double e = std::hypot(t, h), a = std::atan2(h, t);
  return {e - (t * std::cos(el) + h * std::sin(el)),
          e * std::sin(a - el) * std::sqrt(2.0 / (e * std::cos(a - el)))};
}

}  // namespace

// A slab 10 m east of the receiver, 30 m tall; the receiver at 2 m. Tolerances: the satellite is
// 2e7 m away, not at infinity (its direction from the edge differs by |E| / 2e7 rad: < 1e-5 m
// of path), and the path is stored in floats (~5e-7 relative).
TEST(Diffraction, SingleKnifeEdgeAsTrigonometry) {
  World w({box("slab", 10, -50, 20, 50, 30)});
  const Vec3 r(0, 0, 2);
  for (double el : {20.0, 40.0, 60.0, 70.0}) {
    const DiffractionPath d = roof_diffraction(*w.scene, r, satellite(r, 90, el));
    ASSERT_TRUE(d.valid()) << el;
    EXPECT_EQ(d.edges(), 1) << el;
    const OneEdge x = one_edge(10, 28, el * M_PI / 180);
    EXPECT_NEAR(d.excess_m, x.excess, 1e-4) << el;
    EXPECT_NEAR(d.v_sqrt_m[0], x.v_sqrt, 1e-4) << el;
  }
  // The roof edge seen at atan(28 / 10) = 70.35 deg: above it the satellite is in view.
  EXPECT_FALSE(roof_diffraction(*w.scene, r, satellite(r, 90, 71)).valid());
  // Towards the west nothing stands: no path to report.
  EXPECT_FALSE(roof_diffraction(*w.scene, r, satellite(r, 270, 10)).valid());
}

// Two slabs east of the receiver: near (t = 10, h = 18) and far (t = 40, h = 58), a satellite
// at 20 deg. Deygout: the main edge is the one with the larger v over the direct ray; the
// sub-path receiver -> main edge or main edge -> satellite gives the second edge if it rises
// above that sub-path. Here the far edge is the main one (v larger), and the near edge rises
// above the line from the receiver to it: both are on the path.
TEST(Diffraction, DeygoutPicksTheMainEdgeThenTheSubPathEdge) {
  World w({box("near", 10, -50, 12, 50, 20), box("far", 40, -50, 50, 50, 60)});
  const Vec3 r(0, 0, 2);
  const double el = 20 * M_PI / 180;
  const OneEdge near = one_edge(10, 18, el), far = one_edge(40, 58, el);
  ASSERT_GT(far.v_sqrt, near.v_sqrt);
  // The near edge above the line receiver -> far edge: clearance above that chord and v with
  // both distances finite, v sqrt(lambda) = c sqrt(2 (d1 + d2) / (d1 d2)).
  const double chord = std::hypot(40.0, 58.0);
  const double along = (10 * 40 + 18 * 58) / chord;
  const double clearance = (40 * 18 - 58 * 10) / chord;
  ASSERT_GT(clearance, 0);
  const double v_near = clearance * std::sqrt(2 * chord / (along * (chord - along)));
  // The path receiver -> near edge -> far edge -> satellite.
  const double path = std::hypot(10.0, 18.0) + std::hypot(30.0, 40.0);
  const double excess = path - (40 * std::cos(el) + 58 * std::sin(el));

  const DiffractionPath d = roof_diffraction(*w.scene, r, satellite(r, 90, 20));
  ASSERT_TRUE(d.valid());
  EXPECT_EQ(d.edges(), 2);
  EXPECT_NEAR(d.v_sqrt_m[0], far.v_sqrt, 1e-4);
  EXPECT_NEAR(d.v_sqrt_m[1], v_near, 1e-4);
  EXPECT_TRUE(std::isnan(d.v_sqrt_m[2]));
  EXPECT_NEAR(d.excess_m, excess, 1e-4);
  // Longer than over the far edge alone (the near edge bends it more).
  EXPECT_GT(d.excess_m, far.excess);
}

// A deck from 15 to 16 m over x in [10, 20] and a building behind it: at 30 deg the ray passes
// under the deck (13.5 m at its far side) and is blocked by the building only.
TEST(Diffraction, DeckPassedUnderIsNoEdge) {
  World w({box("deck", 10, -50, 20, 50, 16, 15), box("tower", 60, -50, 70, 50, 80)});
  const Vec3 r(0, 0, 2);
  const DiffractionPath d = roof_diffraction(*w.scene, r, satellite(r, 90, 30));
  ASSERT_TRUE(d.valid());
  EXPECT_EQ(d.edges(), 1);
  const OneEdge x = one_edge(60, 78, 30 * M_PI / 180);
  EXPECT_NEAR(d.excess_m, x.excess, 1e-4);
  EXPECT_NEAR(d.v_sqrt_m[0], x.v_sqrt, 1e-4);
}
