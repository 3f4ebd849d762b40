// The sky-view factor against closed forms (open ground, one wall, a street canyon, a deck
// overhead) and against a brute-force count of open sky directions by the scene's exact
// segment test, on a scene with a non-convex building, a courtyard and a raised deck.
#include "canyon/raytrace/sky_view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "canyon/geo/ellipsoid.hpp"
#include "synthetic_scene.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;

namespace {

struct World {
  std::unique_ptr<city::CityModel> model;
  std::unique_ptr<Scene> scene;
};

// Every closed-form case is turned by this angle about the origin (the receiver's vertical),
// so that no edge of the scene lines up with the azimuth samples.
constexpr double kTurnDeg = 17.3;

World world(std::vector<city::Building> buildings, double turn_deg = kTurnDeg) {
  const double c = std::cos(turn_deg * geo::kDegToRad), s = std::sin(turn_deg * geo::kDegToRad);
  const auto turn = [&](city::Ring& ring) {
    for (auto& v : ring) v = {c * v.x - s * v.y, s * v.x + c * v.y};
  };
  for (auto& b : buildings) {
    turn(b.footprint.outer);
    for (auto& ring : b.footprint.holes) turn(ring);
  }
  World w;
  w.model = std::make_unique<city::CityModel>();
  w.model->crs = geo::Crs::from_epsg(32618);
  w.model->buildings = std::move(buildings);
  w.scene = std::make_unique<Scene>(*w.model);
  return w;
}

// (x, y, z) of the unturned case, turned as world() turns the buildings.
Vec3 at(double x, double y, double z) {
  const double c = std::cos(kTurnDeg * geo::kDegToRad), s = std::sin(kTurnDeg * geo::kDegToRad);
  return {c * x - s * y, s * x + c * y, z};
}

// Walls 40 km long stand for infinite ones: a ray misses them only within ~4 d / L rad of the
// street's axis, where they rise less than atan(2H / L) (sin^2 < 2e-5): < 1e-7 of the sky. The
// horizon of an infinite wall has no jump, so the midpoint sum over 1440 azimuths is far more
// accurate than that (5e-9 at worst here, when written). Tolerance 1e-6.
constexpr double kTol = 1e-6;
constexpr double kHalfLength = 20000;

TEST(SkyView, OpenGroundSeesTheWholeSky) {
  // A building lower than the receiver closes nothing above its horizon.
  const World w = world({box("low", 10, 10, 30, 30, 1.5)});
  EXPECT_EQ(sky_view_factor(*w.scene, Vec3(0, 0, 2)), 1.0);
}

// One wall of height H at distance d: at azimuth phi from its normal the horizon is
// atan(a cos phi), a = H / d, so SVF = 1 - (1/2pi) int a^2 cos^2 / (1 + a^2 cos^2) dphi over
// the half facing it = (1 + 1 / sqrt(1 + a^2)) / 2.
TEST(SkyView, OneLongWallFollowsTheClosedForm) {
  for (double d : {5.0, 12.0, 40.0}) {
    for (double height : {10.0, 30.0, 80.0}) {
      const World w = world({box("wall", d, -kHalfLength, d + 10, kHalfLength, height)});
      const double a = (height - 2) / d;
      EXPECT_NEAR(sky_view_factor(*w.scene, Vec3(0, 0, 2)), 0.5 * (1 + 1 / std::sqrt(1 + a * a)),
                  kTol)
          << "d " << d << " H " << height;
    }
  }
}

// The centre of a street canyon of width W between walls of height H: SVF = cos(atan(2H/W))
// (Oke 1988). Off-centre, the two walls add as two single walls.
TEST(SkyView, StreetCanyonFollowsTheClosedForm) {
  const double width = 20, height = 30, z = 1.5;
  const World w =
      world({box("west", -width / 2 - 15, -kHalfLength, -width / 2, kHalfLength, height),
             box("east", width / 2, -kHalfLength, width / 2 + 15, kHalfLength, height)});
  const double a = 2 * (height - z) / width;
  EXPECT_NEAR(sky_view_factor(*w.scene, Vec3(0, 0, z)), 1 / std::sqrt(1 + a * a), kTol);
  const double x = 4;  // 6 m from the east wall, 14 m from the west one
  const double ae = (height - z) / (width / 2 - x), aw = (height - z) / (width / 2 + x);
  const double off = 0.5 / std::sqrt(1 + ae * ae) + 0.5 / std::sqrt(1 + aw * aw);
  EXPECT_NEAR(sky_view_factor(*w.scene, at(x, 0, z)), off, kTol);
}

// Under the middle of a long deck of half-width w whose underside is B above the receiver:
// at azimuth phi from its normal the ray leaves it at w / |cos phi|, the sky below
// atan(B |cos phi| / w) stays open, so SVF = 1 - 1 / sqrt(1 + (B / w)^2). The deck's top does
// not matter: the receiver is under it.
TEST(SkyView, UnderADeckOnlyTheSkyBelowItsEdgesIsOpen) {
  const double half = 10, under = 8, z = 2;
  for (double top : {12.0, 40.0}) {
    const World w =
        world({box("deck", -half, -kHalfLength, half, kHalfLength, z + top, z + under)});
    const double c = under / half;
    EXPECT_NEAR(sky_view_factor(*w.scene, Vec3(0, 0, z)), 1 - 1 / std::sqrt(1 + c * c), kTol);
  }
}

// Brute force on a scene with a non-convex block, a courtyard, a raised deck (crossing the
// block) and a tower, at points in the open, under the deck, in the courtyard and above the
// ground: the cosine-weighted share of directions whose segment from the receiver to 1e5 m away
// the scene's exact test finds clear, along the same 1440 azimuths and at 900 elevations (0.1
// degree). That checks the elevations closed along every azimuth (crossings, parity, decks,
// holes, the union of overlapping prisms). A direction stands for its elevation cell, so each
// horizon or deck edge can misplace up to half a cell; the errors of neighbouring azimuths
// differ in sign, and at 4x finer elevations the difference falls from ~2e-5 to ~3e-6 (checked
// when this test was written). Tolerance 1e-4.
//
// The azimuth sum itself: where a building's vertical edge makes the horizon jump, a sample
// takes the whole jump or none of it, up to half a sample's share of the jump each time
// (1 / 2880 of the sky at 1440 azimuths for a jump from the horizon to the zenith). Against a
// 16x finer sum, within 1.5e-3 at these points (about 6e-4 at the worst of them).
TEST(SkyView, AgreesWithBruteForceOnAnIrregularScene) {
  city::Building ell;  // an L-shaped (non-convex) block
  ell.id = "L";
  ell.footprint.outer = {{8, -6}, {30, -6}, {30, 20}, {20, 20}, {20, 4}, {8, 4}};
  ell.top_m = 35;
  city::Building court = box("court", -40, -30, -10, 5, 22);                 // a courtyard block
  court.footprint.holes = {{{-30, -20}, {-30, -5}, {-20, -5}, {-20, -20}}};  // clockwise
  const World w =
      world({ell, court, box("deck", -12, 6, 40, 16, 14, 9), box("tower", -5, 25, 5, 35, 90)}, 0);
  const int naz = 1440, nel = 900;
  for (const Vec3& r :
       {Vec3(0, 0, 1.5), Vec3(10, 10, 1.5), Vec3(-25, -12, 1.5), Vec3(2, -20, 12)}) {
    double open = 0, all = 0;
    for (int i = 0; i < naz; ++i) {
      const double phi = -geo::kPi + (i + 0.5) * 2 * geo::kPi / naz;
      for (int j = 0; j < nel; ++j) {
        const double e = (j + 0.5) * 0.5 * geo::kPi / nel;
        const double weight = std::sin(e) * std::cos(e);
        all += weight;
        const Vec3 d(std::cos(phi) * std::cos(e), std::sin(phi) * std::cos(e), std::sin(e));
        if (w.scene->segment_blocked(r, r + 1e5 * d) < 0) open += weight;
      }
    }
    const double svf = sky_view_factor(*w.scene, r, naz);
    EXPECT_GT(svf, 0.05);
    EXPECT_LT(svf, 0.95);
    EXPECT_NEAR(svf, open / all, 1e-4) << "at " << r.transpose();
    EXPECT_NEAR(svf, sky_view_factor(*w.scene, r, 16 * naz), 1.5e-3) << "at " << r.transpose();
  }
}

}  // namespace
