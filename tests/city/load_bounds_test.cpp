// Inputs that would blow up the city loader are bounded before the work: a tangled
// self-intersecting ring (GEOS's MakeValid would run for minutes and split it into thousands of
// pieces), a feature of 100,000 vertices, and implausible numeric heights are each dropped with
// a reason naming the feature; the buildings beside them load.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "canyon/city/city_model.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

std::string ring_json(const std::vector<std::pair<double, double>>& pts) {
  std::ostringstream o;
  o.precision(10);
  o << "[[";
  for (std::size_t i = 0; i <= pts.size(); ++i) {
    const auto& p = pts[i % pts.size()];
    o << (i ? "," : "") << "[" << p.first << "," << p.second << "]";
  }
  return o.str() + "]]";
}

std::string feature(const std::string& id, const std::string& coords, const std::string& height) {
  return R"({"type":"Feature","properties":{"id":")" + id + R"(","height":)" + height +
         R"(},"geometry":{"type":"Polygon","coordinates":)" + coords + "}}";
}

}  // namespace

TEST(CityLoad, BoundsRepairAndHeightsBeforeTheWork) {
  const double lon = -73.955, lat = 40.78, d = 1e-4;  // ~10 m
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<double, double>> tangle, huge,
      box = {{lon, lat}, {lon + d, lat}, {lon + d, lat + d}, {lon, lat + d}};
  for (int i = 0; i < 500; ++i) tangle.emplace_back(lon + 3 * d + d * u(rng), lat + d * u(rng));
  for (int i = 0; i < 100000; ++i) {
    const double a = 2 * M_PI * i / 100000;
    huge.emplace_back(lon - 3 * d + d * std::cos(a), lat + d * std::sin(a));
  }
  std::vector<std::pair<double, double>> box2 = box;
  for (auto& p : box2) p.second += 3 * d;
  test::ScratchDir dir;
  const std::string path =
      dir.write("bad.geojson", R"({"type":"FeatureCollection","features":[)" +
                                   feature("good", ring_json(box), "12") + "," +
                                   feature("tangle", ring_json(tangle), "12") + "," +
                                   feature("huge", ring_json(huge), "12") + "," +
                                   feature("tall", ring_json(box2), "2001") + "]}");
  const city::CityModel m = city::load_city({path});
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(m.buildings[0].id, "good");
  std::map<std::string, std::string> why;
  for (const auto& issue : m.report.dropped) why[issue.id] = issue.what;
  EXPECT_NE(why["tangle"].find("self-intersections: not repaired"), std::string::npos)
      << why["tangle"];
  EXPECT_NE(why["huge"].find("100001 vertices, more than 20000"), std::string::npos) << why["huge"];
  EXPECT_EQ(why["tall"], "no usable height");
}
