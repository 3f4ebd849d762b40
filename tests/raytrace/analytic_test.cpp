// Analytic cases with synthetic buildings: both engines must reproduce what trigonometry says.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/raytrace/engine.hpp"
#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using canyon::test::satellite;

namespace {

class Analytic : public ::testing::TestWithParam<const char*> {
 protected:
  void build(std::vector<city::Building> buildings) {
    model_ = std::make_unique<city::CityModel>();
    model_->crs = geo::Crs::from_epsg(32618);
    model_->buildings = std::move(buildings);
    scene_ = std::make_unique<Scene>(*model_);
    engine_ = std::string(GetParam()) == "fast" ? make_fast_engine(*scene_)
                                                : make_reference_engine(*scene_);
  }
  std::unique_ptr<city::CityModel> model_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<Engine> engine_;
};

// A 10 x 10 m box, 20 m tall; receiver 5 m west of it at 2 m; satellite due east. The ray
// reaches the west face at z = 2 + 5 tan(el): blocked iff that is <= 20 m, i.e.
// el <= atan(18 / 5) = 74.4759 deg (the roof edge itself blocks: prisms are closed).
TEST_P(Analytic, BoxLosBoundaryWhereTrigonometryPutsIt) {
  build({box("b", 0, 0, 10, 10, 20)});
  const Vec3 r(-5, 5, 2);
  const double boundary = std::atan(18.0 / 5.0) * geo::kRadToDeg;
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, boundary - 0.01)).cls, SignalClass::BLOCKED);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, boundary + 0.01)).cls, SignalClass::LOS);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, boundary - 0.01)).blocked_by, 0);
  // Diagonal approach over the roof corner: the box seen at azimuth 45 deg from (-5, -5).
  const Vec3 c(-5, -5, 2);
  const double corner = std::atan(18.0 / std::hypot(5.0, 5.0)) * geo::kRadToDeg;
  EXPECT_EQ(engine_->trace(c, satellite(c, 45, corner - 0.01)).cls, SignalClass::BLOCKED);
  EXPECT_EQ(engine_->trace(c, satellite(c, 45, corner + 0.01)).cls, SignalClass::LOS);
  // Inside the building: nothing is traced.
  EXPECT_TRUE(engine_->trace(Vec3(5, 5, 2), satellite(r, 90, 45)).receiver_inside);
}

// A 10 km long, 500 m tall wall (x in [0, 1]); receiver d metres west of its west face.
// Extra path of the specular reflection = 2 d cos(el) cos(daz), daz between the wall normal
// (azimuth 270) and the satellite azimuth; exact for a satellite at infinity, and the finite
// distance changes it by ~ (2d)^2 / (2 * 2e7 m) < 0.1 mm here. Tolerance 1 mm.
TEST_P(Analytic, InfiniteWallExtraPathFormula) {
  build({box("wall", 0, -5000, 1, 5000, 500)});
  for (double d : {3.0, 17.5, 60.0}) {
    for (double el : {10.0, 35.0, 70.0}) {
      for (double az : {200.0, 250.0, 270.0, 300.0, 340.0}) {
        const Vec3 r(-d, 0, 2);
        const TraceResult t = engine_->trace(r, satellite(r, az, el));
        ASSERT_EQ(t.cls, SignalClass::MULTIPATH) << d << " " << el << " " << az;
        ASSERT_TRUE(t.reflection);
        const double expected =
            2 * d * std::cos(el * geo::kDegToRad) * std::cos((az - 270.0) * geo::kDegToRad);
        EXPECT_NEAR(t.reflection->extra_path_m, expected, 1e-3) << d << " " << el << " " << az;
        EXPECT_NEAR(t.reflection->point.x(), 0.0, 1e-6);
        // The reflection point is where R -> S' (S mirrored) meets the wall plane, at the
        // fraction d / (d + d_S) of the way, with d_S = d + D cos(el) cos(daz) for the satellite
        // at distance D: z = 2 + d D sin(el) / (2 d + D cos(el) cos(daz)). (The infinite-distance
        // value d tan(el) / cos(daz) is a few cm higher at 480 m up.)
        const double ce = std::cos(el * geo::kDegToRad), se = std::sin(el * geo::kDegToRad);
        const double cd = std::cos((az - 270.0) * geo::kDegToRad);
        EXPECT_NEAR(t.reflection->point.z(),
                    2 + d * test::kSatDistance * se / (2 * d + test::kSatDistance * ce * cd), 1e-3);
      }
    }
  }
}

// Short wall (y in [0, 10]): receiver at (-10, 5). With the satellite at azimuth 315 the
// mirrored ray meets the wall plane at y = 5 + 10 = 15: outside the face, no reflection; at 290
// it meets it at y = 5 + 10 tan(20 deg) = 8.64: inside.
TEST_P(Analytic, ReflectionPointOutsideTheFaceIsNoReflection) {
  build({box("short", 0, 0, 1, 10, 20)});
  const Vec3 r(-10, 5, 2);
  const TraceResult outside = engine_->trace(r, satellite(r, 315, 20));
  EXPECT_EQ(outside.cls, SignalClass::LOS);
  EXPECT_FALSE(outside.reflection);
  const TraceResult inside = engine_->trace(r, satellite(r, 290, 20));
  ASSERT_TRUE(inside.reflection);
  EXPECT_NEAR(inside.reflection->point.y(), 5 + 10 * std::tan(20 * geo::kDegToRad), 1e-3);
  // Above the top: at el = 60 deg the point would be at z = 2 + 10.64 * tan(60) = 20.4 > 20.
  EXPECT_FALSE(engine_->trace(r, satellite(r, 290, 60)).reflection);
}

// A second building on the leg receiver -> reflection point (at x = -5 the leg is at
// y = 6.82, z = 3.9) removes the reflection off the far wall; the direct path (westwards) is
// untouched. The blocker's own west face (4 m away) is then the reflector:
// extra = 2 * 4 * cos(20) * cos(20).
TEST_P(Analytic, LegBlockedBySecondBuildingIsNoReflection) {
  build({box("short", 0, 0, 1, 10, 20), box("blocker", -6, 5, -4, 8, 30)});
  const Vec3 r(-10, 5, 2);
  const TraceResult t = engine_->trace(r, satellite(r, 290, 20));
  EXPECT_EQ(t.cls, SignalClass::MULTIPATH);
  ASSERT_TRUE(t.reflection);
  EXPECT_EQ(scene_->walls()[static_cast<std::size_t>(t.reflection->wall)].prism, 1);
  const double c20 = std::cos(20 * geo::kDegToRad);
  EXPECT_NEAR(t.reflection->extra_path_m, 2 * 4 * c20 * c20, 1e-3);
  // A blocker too low for the leg (2 m) leaves the far wall's reflection in place, and the
  // blocker's own face (shorter path) now lies below the ray: extra = 2 * 10 * cos^2(20).
  build({box("short", 0, 0, 1, 10, 20), box("low", -6, 5, -4, 8, 2.5)});
  const TraceResult low = engine_->trace(r, satellite(r, 290, 20));
  ASSERT_TRUE(low.reflection);
  EXPECT_EQ(scene_->walls()[static_cast<std::size_t>(low.reflection->wall)].prism, 0);
  EXPECT_NEAR(low.reflection->extra_path_m, 2 * 10 * c20 * c20, 1e-3);
}

// Receiver on the inner side of a wall gets no reflection from it: behind the building from
// the satellite, the direct path is blocked too.
TEST_P(Analytic, ReceiverBehindTheWallIsNoReflection) {
  build({box("short", 0, 0, 1, 10, 20)});
  const Vec3 r(5, 5, 2);
  const TraceResult t = engine_->trace(r, satellite(r, 290, 20));
  EXPECT_EQ(t.cls, SignalClass::BLOCKED);
  EXPECT_FALSE(t.reflection);
}

// NLOS: the direct path east is blocked by A; the reflection off B's east face (20 m west)
// passes over A. Extra path = 2 * 20 * cos(30 deg).
TEST_P(Analytic, NlosThroughAWallReflection) {
  build({box("A", 10, -50, 20, 50, 15), box("B", -21, -50, -20, 50, 100)});
  const Vec3 r(0, 0, 2);
  const TraceResult t = engine_->trace(r, satellite(r, 90, 30));
  EXPECT_EQ(t.cls, SignalClass::NLOS);
  ASSERT_TRUE(t.reflection);
  EXPECT_NEAR(t.reflection->extra_path_m, 40 * std::cos(30 * geo::kDegToRad), 1e-3);
  EXPECT_EQ(scene_->walls()[static_cast<std::size_t>(t.reflection->wall)].prism, 1);
}

// A courtyard (hole) wall reflects into the courtyard, and an elevated deck (base 8 m) blocks
// a receiver under it from the sky above while a receiver above it sees the sky.
TEST_P(Analytic, CourtyardAndElevatedStructure) {
  city::Building ring = box("ring", 0, 0, 40, 40, 30);
  ring.footprint.holes = {{{10, 10}, {10, 30}, {30, 30}, {30, 10}}};  // clockwise hole
  city::Building deck = box("deck", 100, 0, 120, 40, 10, 8);
  build({ring, deck});
  const Vec3 in_yard(15, 20, 2);
  const TraceResult t = engine_->trace(in_yard, satellite(in_yard, 90, 60));
  ASSERT_TRUE(t.reflection);  // off the yard's west wall (x = 10), whose outside faces east
  EXPECT_NEAR(t.reflection->extra_path_m, 2 * 5 * std::cos(60 * geo::kDegToRad), 1e-3);
  const Vec3 under(110, 20, 2);
  EXPECT_EQ(engine_->trace(under, satellite(under, 0, 80)).cls, SignalClass::BLOCKED);
  const Vec3 above(110, 20, 12);
  EXPECT_EQ(engine_->trace(above, satellite(above, 0, 80)).cls, SignalClass::LOS);
  EXPECT_FALSE(engine_->trace(under, satellite(under, 0, 80)).receiver_inside);
}

INSTANTIATE_TEST_SUITE_P(Engines, Analytic, ::testing::Values("fast", "reference"),
                         [](const auto& param_info) { return std::string(param_info.param); });

}  // namespace
