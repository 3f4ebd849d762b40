#include "canyon/geo/ellipsoid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "canyon/geo/local_frame.hpp"

using namespace canyon::geo;

// Round trip over a grid covering poles, the equator, the antimeridian, below-ground and GEO
// heights. Tolerance 1 mm (the bound); the iteration is good to ~1e-9 m.
TEST(Ellipsoid, GeodeticEcefRoundTripBelowOneMillimetre) {
  double worst = 0;
  for (double lat = -90; lat <= 90; lat += 7.5) {
    for (double lon = -180; lon < 180; lon += 15) {
      for (double h : {-1000.0, 0.0, 30.0, 8848.0, 20200e3, 35786e3}) {
        const Geodetic g = Geodetic::from_degrees(lat, lon, h);
        const Ecef r = to_ecef(g);
        const Ecef back = to_ecef(to_geodetic(r));
        worst = std::max(worst, (back - r).norm());
      }
    }
  }
  EXPECT_LT(worst, 1e-3);
}

// Exact analytic cases: on the equator at lon 0, ECEF = (a + h, 0, 0); at the pole
// z = b + h.
TEST(Ellipsoid, AnalyticPoints) {
  const Ecef eq = to_ecef(Geodetic::from_degrees(0, 0, 100));
  EXPECT_NEAR(eq.x(), wgs84::kSemiMajorAxis + 100, 1e-9);
  EXPECT_NEAR(eq.y(), 0, 1e-9);
  EXPECT_NEAR(eq.z(), 0, 1e-9);
  const Ecef pole = to_ecef(Geodetic::from_degrees(90, 0, 0));
  EXPECT_NEAR(pole.z(), wgs84::kSemiMinorAxis, 1e-6);
  const Geodetic g = to_geodetic(Ecef(0, 0, -wgs84::kSemiMinorAxis - 5));
  EXPECT_NEAR(g.lat_deg(), -90, 1e-12);
  EXPECT_NEAR(g.height_m, 5, 1e-6);
}

// ENU of known points: a point straight up is (0, 0, h); a point displaced along the local
// north tangent by d is (0, d, ~0); the frame is orthonormal.
TEST(LocalFrame, EnuOfKnownPoints) {
  const Geodetic origin = Geodetic::from_degrees(40.7736, -73.9566, 30);
  const EnuFrame frame(origin);
  const Eigen::Vector3d up = frame.to_enu(to_ecef({origin.lat_rad, origin.lon_rad, 130}));
  EXPECT_NEAR(up.x(), 0, 1e-6);
  EXPECT_NEAR(up.y(), 0, 1e-6);
  EXPECT_NEAR(up.z(), 100, 1e-6);

  // North unit vector in ECEF from its analytic definition.
  const double sl = std::sin(origin.lat_rad), cl = std::cos(origin.lat_rad);
  const double so = std::sin(origin.lon_rad), co = std::cos(origin.lon_rad);
  const Eigen::Vector3d north(-sl * co, -sl * so, cl);
  const Eigen::Vector3d enu = frame.to_enu(frame.origin_ecef() + 250.0 * north);
  EXPECT_NEAR(enu.x(), 0, 1e-6);
  EXPECT_NEAR(enu.y(), 250, 1e-6);
  EXPECT_NEAR(enu.z(), 0, 1e-6);

  const Eigen::Vector3d p(123.4, -567.8, 91.0);
  EXPECT_LT((frame.to_enu(frame.to_ecef(p)) - p).norm(), 1e-6);
}

TEST(LocalFrame, AzimuthElevationConventions) {
  const auto north = azimuth_elevation({0, 1, 0});
  EXPECT_NEAR(north.azimuth_rad, 0, 1e-12);
  EXPECT_NEAR(north.elevation_rad, 0, 1e-12);
  const auto east_up = azimuth_elevation({1, 0, 1});
  EXPECT_NEAR(east_up.azimuth_rad * kRadToDeg, 90, 1e-9);
  EXPECT_NEAR(east_up.elevation_rad * kRadToDeg, 45, 1e-9);
  const auto west = azimuth_elevation({-1, 0, 0});
  EXPECT_NEAR(west.azimuth_rad * kRadToDeg, 270, 1e-9);
  const auto zenith = azimuth_elevation({0, 0, 5});
  EXPECT_NEAR(zenith.elevation_rad * kRadToDeg, 90, 1e-9);
}
