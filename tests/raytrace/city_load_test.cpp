// City model loading: the shared files, height sources, repairs and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "canyon/city/city_model.hpp"
#include "canyon/city/height_text.hpp"
#include "canyon/core/error.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::city;

TEST(HeightText, ParsesUnitsAndSentinels) {
  EXPECT_DOUBLE_EQ(*parse_height_text("17.5"), 17.5);
  EXPECT_DOUBLE_EQ(*parse_height_text(" 17.5 m "), 17.5);
  EXPECT_DOUBLE_EQ(*parse_height_text("17.5m"), 17.5);
  EXPECT_DOUBLE_EQ(*parse_height_text("17,5"), 17.5);
  EXPECT_NEAR(*parse_height_text("100 ft"), 30.48, 1e-9);
  EXPECT_FALSE(parse_height_text("-9999"));
  EXPECT_FALSE(parse_height_text("9999"));
  EXPECT_FALSE(parse_height_text("0"));
  EXPECT_FALSE(parse_height_text("-3"));
  EXPECT_FALSE(parse_height_text("tall"));
  EXPECT_FALSE(parse_height_text("12 storeys"));
  EXPECT_FALSE(parse_height_text(""));
  EXPECT_FALSE(parse_height_text("1172727"));  // fuzzing regression: implausible, not 1,173 km
  EXPECT_DOUBLE_EQ(*parse_height_text("828"), 828.0);
}

// Upper East Side: 1,286 features of which 47 points (ignored) and 1,239 polygons; 1,228 carry
// a height and a few only building:levels; the rest have neither and are dropped by name.
TEST(CityLoad, ManhattanUpperEastSide) {
  const CityModel m = load_city({test::shared("city/manhattan_ues_osm.geojson")});
  EXPECT_EQ(m.report.features_read, 1286u);
  EXPECT_EQ(m.report.non_polygon_ignored, 47u);
  EXPECT_GE(m.buildings.size(), 1228u);
  EXPECT_LE(m.buildings.size() + m.report.no_height_skipped, 1239u + 10u);  // + multipolygon parts
  EXPECT_EQ(m.crs.epsg(), 32618);
  double max_h = 0;
  std::size_t holes = 0;
  for (const auto& b : m.buildings) {
    max_h = std::max(max_h, b.top_m - b.base_m);
    holes += b.footprint.holes.size();
    EXPECT_GE(b.top_m - b.base_m, 3.0) << b.id;
  }
  EXPECT_NEAR(max_h, 160.0, 0.5);
  EXPECT_GT(holes, 0u);  // courtyards survive
  const auto e = m.extent();
  EXPECT_NEAR(e.max_x - e.min_x, 1050, 60);  // ~1.05 x 0.9 km
  EXPECT_NEAR(e.max_y - e.min_y, 890, 60);
}

TEST(CityLoad, ManhattanBroadway) {
  const CityModel m = load_city({test::shared("city/manhattan_broadway_osm.geojson")});
  EXPECT_EQ(m.buildings.size(), 67u);
  for (const auto& b : m.buildings) {
    EXPECT_GE(b.top_m, 5.0);
    EXPECT_LE(b.top_m, 84.0);
  }
}

// Loading a CityGML file writes nothing beside it (GDAL's GML driver would save a `.gfs` schema
// there; as root, into the read-only shared data). A scratch copy in a writable directory, so
// that a sidecar would appear if the loader lost the option.
TEST(CityLoad, CityGmlLoadWritesNoSidecarBesideTheInput) {
  const test::ScratchDir dir;
  const std::string gml = dir.file("kwuntong.gml");
  std::filesystem::copy_file(test::shared("city/hk_kwuntong_lod1.gml"), gml);
  const CityModel city = load_city({gml}, LoadOptions{});
  EXPECT_FALSE(city.buildings.empty());
  EXPECT_EQ(city.crs.epsg(), 32650);
  EXPECT_FALSE(std::filesystem::exists(dir.file("kwuntong.gfs")));
}

// Kwun Tong CityGML: heights from the solids' Z range equal the Height attribute (to 5 cm, the
// data's own rounding), for every building that has both.
TEST(CityLoad, KwunTongCityGmlHeightsMatchAttribute) {
  const std::string gml = test::shared("city/hk_kwuntong_lod1.gml");
  LoadOptions by_z;
  by_z.height_source = HeightSource::GeometryZ;
  LoadOptions by_attr;
  by_attr.height_source = HeightSource::Attribute;
  by_attr.height_attribute = "Height";
  const CityModel z = load_city({gml}, by_z);
  const CityModel a = load_city({gml}, by_attr);
  EXPECT_EQ(z.crs.epsg(), 32650);
  std::map<std::string, double> attr_height;
  for (const auto& b : a.buildings) attr_height[b.id] = b.top_m - b.base_m;
  int compared = 0;
  for (const auto& b : z.buildings) {
    auto it = attr_height.find(b.id);
    if (it == attr_height.end()) continue;
    EXPECT_NEAR(b.top_m - b.base_m, it->second, 0.05) << b.id;
    ++compared;
  }
  EXPECT_GE(compared, 35);
  // Both layers (Building, Podium) are read by default.
  std::set<std::string> layers;
  for (const auto& b : z.buildings) layers.insert(b.layer);
  EXPECT_EQ(layers.size(), 2u);
}

TEST(CityLoad, RepairsDuplicatesAndNonPolygons) {
  test::ScratchDir dir;
  const std::string path = dir.write("city.geojson", R"({"type":"FeatureCollection","features":[
 {"type":"Feature","properties":{"id":"bowtie","height":"12 m"},
  "geometry":{"type":"Polygon","coordinates":[[[-73.9500,40.7800],[-73.9490,40.7810],[-73.9490,40.7800],[-73.9500,40.7810],[-73.9500,40.7800]]]}},
 {"type":"Feature","properties":{"id":"twin","height":10},
  "geometry":{"type":"Polygon","coordinates":[[[-73.9480,40.7800],[-73.9480,40.7805],[-73.9475,40.7805],[-73.9475,40.7800],[-73.9480,40.7800]]]}},
 {"type":"Feature","properties":{"id":"twin","height":10},
  "geometry":{"type":"Polygon","coordinates":[[[-73.9480,40.7800],[-73.9480,40.7805],[-73.9475,40.7805],[-73.9475,40.7800],[-73.9480,40.7800]]]}},
 {"type":"Feature","properties":{"id":"entrance"},"geometry":{"type":"Point","coordinates":[-73.95,40.78]}},
 {"type":"Feature","properties":{"id":"levels","building:levels":"4"},
  "geometry":{"type":"Polygon","coordinates":[[[-73.9470,40.7800],[-73.9465,40.7800],[-73.9465,40.7805],[-73.9470,40.7805],[-73.9470,40.7800]]]}}
]})");
  const CityModel m = load_city({path});
  EXPECT_EQ(m.report.non_polygon_ignored, 1u);
  EXPECT_EQ(m.report.duplicates_dropped, 1u);
  ASSERT_FALSE(m.report.repaired.empty());
  bool bowtie_repaired = false, twin_reoriented = false;
  for (const auto& r : m.report.repaired) {
    bowtie_repaired |= r.id == "bowtie" && r.what.find("self-intersection") != std::string::npos;
    twin_reoriented |= r.id == "twin" && r.what.find("orientation") != std::string::npos;
  }
  EXPECT_TRUE(bowtie_repaired);
  EXPECT_TRUE(twin_reoriented);  // given clockwise
  // The bow-tie becomes two triangles; "levels" gets 4 x 3 m.
  int bowtie_parts = 0;
  for (const auto& b : m.buildings) {
    if (b.id.rfind("bowtie", 0) == 0) ++bowtie_parts;
    if (b.id == "levels" || b.id == "bowtie#1") {
      EXPECT_DOUBLE_EQ(b.top_m, 12.0) << b.id;
    }
  }
  EXPECT_EQ(bowtie_parts, 2);
}

namespace {
template <typename F>
void expect_error(F f, const std::string& words) {
  try {
    f();
    FAIL() << "no error, expected: " << words;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(CityLoad, BadInputIsAClearError) {
  test::ScratchDir dir;
  expect_error([&] { load_city({dir.file("missing.geojson")}); }, "missing.geojson: cannot open");
  LoadOptions layer;
  layer.layers = {"Roads"};
  expect_error([&] { load_city({test::shared("city/hk_kwuntong_lod1.gml")}, layer); },
               "no layer 'Roads' (layers: Building, Podium)");
  const std::string no_height =
      dir.write("noheight.geojson", R"({"type":"FeatureCollection","features":[
 {"type":"Feature","properties":{"name":"x"},"geometry":{"type":"Polygon","coordinates":[[[0,0],[0.001,0],[0.001,0.001],[0,0]]]}}]})");
  expect_error([&] { load_city({no_height}); }, "has no height source");
  // CSV with a WKT column: a layer with geographic coordinates and no CRS at all.
  const std::string no_crs = dir.write(
      "nocrs.csv",
      "WKT,height\n\"POLYGON((-73.95 40.78,-73.949 40.78,-73.949 40.781,-73.95 40.78))\",10\n");
  expect_error([&] { load_city({no_crs}); }, "has no CRS");
  LoadOptions assume;
  assume.assume_crs = "EPSG:4326";
  EXPECT_EQ(load_city({no_crs}, assume).buildings.size(), 1u);
  const std::string empty =
      dir.write("empty.geojson", R"({"type":"FeatureCollection","features":[]})");
  expect_error([&] { load_city({empty}); }, "is empty");
  const std::string junk = dir.write("junk.geojson", "this is not geojson");
  expect_error([&] { load_city({junk}); }, "junk.geojson: not a vector dataset");
}
