// KML building models (GNSS-RUMS, Google Earth): extruded rings whose altitude is the roof,
// above mean sea level (absolute) or above the ground (relativeToGround).
#include <gtest/gtest.h>

#include <string>

#include "canyon/city/city_model.hpp"
#include "canyon/core/error.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

std::string placemark(const std::string& name, const std::string& mode, double alt,
                      const std::string& geometry = "LineString", int extrude = 1) {
  const std::string coords = "114.1770,22.2990," + std::to_string(alt) + " 114.1772,22.2990," +
                             std::to_string(alt) + " 114.1772,22.2992," + std::to_string(alt) +
                             " 114.1770,22.2992," + std::to_string(alt) + " 114.1770,22.2990," +
                             std::to_string(alt);
  std::string g =
      geometry == "Polygon"
          ? "<Polygon><extrude>" + std::to_string(extrude) + "</extrude><altitudeMode>" + mode +
                "</altitudeMode><outerBoundaryIs><LinearRing><coordinates>" + coords +
                "</coordinates></LinearRing></outerBoundaryIs></Polygon>"
          : "<LineString><extrude>" + std::to_string(extrude) + "</extrude><altitudeMode>" + mode +
                "</altitudeMode><coordinates>" + coords + "</coordinates></LineString>";
  return "<Placemark><name>" + name + "</name>" + g + "</Placemark>";
}

std::string kml(const std::string& body) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?><kml xmlns=\"http://www.opengis.net/kml/2.2\">"
         "<Document>" +
         body + "</Document></kml>";
}

}  // namespace

// The shared GNSS-RUMS model: 39 placemarks, roofs 18-118 m above mean sea level. On a 4 m
// ground each building is its roof minus 4 m tall; b7a's ring, whose ends are 3 cm apart, is
// closed and says so.
TEST(Kml, GnssRumsModelAbsoluteRoofs) {
  city::LoadOptions o;
  o.terrain.ground_m = 4.0;
  const city::CityModel m = city::load_city({test::shared("city/hk_tst_gnssrums.kml")}, o);
  ASSERT_EQ(m.buildings.size(), 39u);
  double lo = 1e9, hi = -1e9;
  for (const auto& b : m.buildings) {
    EXPECT_DOUBLE_EQ(b.base_m, 4.0) << b.id;
    lo = std::min(lo, b.top_m), hi = std::max(hi, b.top_m);
    if (b.id == "b17") {
      EXPECT_DOUBLE_EQ(b.top_m, 58.0);
    }
  }
  EXPECT_DOUBLE_EQ(lo, 18.0);
  EXPECT_DOUBLE_EQ(hi, 118.0);
  bool closed = false;
  for (const auto& r : m.report.repaired)
    closed = closed || (r.id == "b7a" && r.what.find("ring closed") != std::string::npos);
  EXPECT_TRUE(closed);
  // Without a ground the absolute roofs stand on nothing: an error that says what to give.
  try {
    city::load_city({test::shared("city/hk_tst_gnssrums.kml")});
    FAIL() << "no error without a ground";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("--ground-m"), std::string::npos) << e.problem();
  }
}

// relativeToGround: the altitude is the height, on whatever ground there is; a Polygon works as
// a ring does; clampToGround and non-extruded rings are no buildings (dropped, with a reason).
TEST(Kml, RelativeToGroundPolygonsAndRejections) {
  test::ScratchDir dir;
  const std::string path =
      dir.write("rel.kml", kml(placemark("a", "relativeToGround", 30) +
                               placemark("b", "relativeToGround", 12, "Polygon") +
                               placemark("flat", "clampToGround", 0) +
                               placemark("air", "absolute", 50, "LineString", 0)));
  city::LoadOptions o;
  o.terrain.ground_m = 7.0;
  const city::CityModel m = city::load_city({path}, o);
  ASSERT_EQ(m.buildings.size(), 2u);
  EXPECT_EQ(m.buildings[0].id, "a");
  EXPECT_DOUBLE_EQ(m.buildings[0].base_m, 7.0);
  EXPECT_DOUBLE_EQ(m.buildings[0].top_m, 37.0);
  EXPECT_DOUBLE_EQ(m.buildings[1].top_m, 19.0);
  ASSERT_EQ(m.report.dropped.size(), 2u);
  EXPECT_NE(m.report.dropped[0].what.find("clampToGround"), std::string::npos);
  EXPECT_NE(m.report.dropped[1].what.find("not extruded"), std::string::npos);
}

// An absolute roof at or below its ground is an error naming the placemark.
TEST(Kml, RoofBelowTheGroundNamesThePlacemark) {
  test::ScratchDir dir;
  const std::string path = dir.write(
      "low.kml", kml(placemark("tall", "absolute", 40) + placemark("sunk", "absolute", 5)));
  city::LoadOptions o;
  o.terrain.ground_m = 6.0;
  try {
    city::load_city({path}, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("placemark 'sunk'"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find("not above its ground at 6 m"), std::string::npos) << e.problem();
  }
}
