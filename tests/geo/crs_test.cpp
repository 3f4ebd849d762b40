#include "canyon/geo/crs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "canyon/geo/ellipsoid.hpp"
#include "test_data.hpp"

using namespace canyon::geo;

TEST(Crs, UtmZoneChoice) {
  EXPECT_EQ(utm_epsg_for(-73.96, 40.77), 32618);  // Manhattan
  EXPECT_EQ(utm_epsg_for(114.22, 22.31), 32650);  // Kwun Tong, Hong Kong
  EXPECT_EQ(utm_epsg_for(151.2, -33.9), 32756);   // Sydney (south)
  EXPECT_EQ(utm_epsg_for(5.3, 60.4), 32632);      // Bergen: Norway exception (would be 31)
  EXPECT_EQ(utm_epsg_for(15.6, 78.2), 32633);     // Svalbard exception
  EXPECT_EQ(utm_epsg_for(180.0, 0.0), 32601);     // antimeridian wraps to zone 1
  EXPECT_THROW(utm_epsg_for(0, 85), std::invalid_argument);
  EXPECT_EQ(utm_for_area(-73.97, 40.76, -73.94, 40.78).epsg(), 32618);
}

// Meridian arc length by Simpson integration of the meridian radius of curvature
// M(phi) = a (1 - e^2) / (1 - e^2 sin^2 phi)^(3/2): an independent reference for UTM northing
// on the central meridian (northing = k0 * arc, easting = 500 km exactly).
double meridian_arc(double lat_rad) {
  const int n = 20000;
  const double h = lat_rad / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = std::sin(i * h);
    const double m = wgs84::kSemiMajorAxis * (1 - wgs84::kEccentricitySq) /
                     std::pow(1 - wgs84::kEccentricitySq * s * s, 1.5);
    sum += m * ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / 3;
}

TEST(Crs, UtmThroughGdalMatchesAnalyticMeridianArc) {
  const CoordinateTransform to_utm(Crs::wgs84(), Crs::from_epsg(32618));
  for (double lat : {0.0, 10.0, 40.7736, 60.0}) {
    const XY p = to_utm.apply({-75.0, lat});  // (lon, lat) order, central meridian of zone 18
    EXPECT_NEAR(p.x, 500000.0, 1e-6) << lat;
    EXPECT_NEAR(p.y, 0.9996 * meridian_arc(lat * kDegToRad), 1e-3) << lat;  // 1 mm
  }
}

// Axis order is explicit: a Crs made from "EPSG:4326" (latitude-first by the authority) still
// takes (lon, lat), so a point in Manhattan lands in zone 18's easting/northing range.
TEST(Crs, AxisOrderIsLonLatForGeographicCrs) {
  const Crs wgs = Crs::from_user_input("EPSG:4326");
  EXPECT_TRUE(wgs.is_geographic());
  const Crs utm = Crs::from_user_input("EPSG:32618");
  EXPECT_TRUE(utm.is_projected());
  EXPECT_DOUBLE_EQ(utm.linear_unit_m(), 1.0);
  const CoordinateTransform fwd(wgs, utm);
  const CoordinateTransform inv(utm, wgs);
  const XY p = fwd.apply({-73.9566, 40.7736});
  EXPECT_GT(p.x, 580000);
  EXPECT_LT(p.x, 590000);
  EXPECT_GT(p.y, 4510000);
  EXPECT_LT(p.y, 4520000);
  const XY back = inv.apply(p);
  EXPECT_NEAR(back.x, -73.9566, 1e-9);
  EXPECT_NEAR(back.y, 40.7736, 1e-9);
}

TEST(Crs, RejectsUnknownDefinitions) {
  EXPECT_THROW(Crs::from_user_input("EPSG:999999"), std::invalid_argument);
  EXPECT_THROW(Crs::from_user_input("not a crs"), std::invalid_argument);
  EXPECT_THROW(Crs::from_user_input(""), std::invalid_argument);
}

// Reading a CityGML file's CRS writes nothing beside it. GDAL's GML driver saves a `.gfs` schema
// next to a file it had to scan unless told not to; as root that lands in the read-only shared
// data (the QGIS project writer reads each building file's CRS this way). A scratch copy of the
// file, in a writable directory, so that a sidecar would appear if the option were lost.
TEST(Crs, OfDatasetWritesNoSidecarBesideAGmlInput) {
  const canyon::test::ScratchDir dir;
  const std::string gml = dir.file("kwuntong.gml");
  std::filesystem::copy_file(canyon::test::shared("city/hk_kwuntong_lod1.gml"), gml);
  const auto crs = Crs::of_dataset(gml);
  ASSERT_TRUE(crs.has_value());
  EXPECT_EQ(crs->epsg(), 32650);
  EXPECT_FALSE(std::filesystem::exists(dir.file("kwuntong.gfs")));
}
