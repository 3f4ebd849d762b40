// Terrain and raised structures against trigonometry, in both engines: a ridge that hides low
// satellites and cuts reflected paths, a building on a 10 % slope (loaded as a city model
// would be: ground from the base vertices, the prism down to its lowest ground), and a deck
// over a street (signals pass under it; under it, it is an obstacle above).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "canyon/city/city_model.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/raytrace/engine.hpp"
#include "synthetic_scene.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::raytrace;
using canyon::test::box;
using canyon::test::satellite;

namespace {

// A ridge running north-south: flat at 0 m, rising at 1:2 from x = 40 to its crest (30 m) at
// x = 100, down to 0 at x = 160. Sampled every 20 m (the kinks on sample lines), so the TIN is
// the ridge itself, exactly; resampled every 1 m (nodes on the crest).
std::shared_ptr<const city::Terrain> ridge() {
  const auto z = [](double x) {
    if (x <= 40 || x >= 160) return 0.0;
    return x <= 100 ? 0.5 * (x - 40) : 0.5 * (160 - x);
  };
  std::vector<city::GroundPoint> pts;
  for (double x = -400; x <= 400; x += 20)
    for (double y = -400; y <= 400; y += 20) pts.push_back({x, y, z(x)});
  return std::make_shared<const city::Terrain>(
      city::Terrain::from_points(pts, -379, -379, 379, 379, 1.0));
}

class TerrainEngines : public ::testing::TestWithParam<const char*> {
 protected:
  void build(std::vector<city::Building> buildings, std::shared_ptr<const city::Terrain> t,
             const TerrainOcclusion& occlusion) {
    model_ = std::make_unique<city::CityModel>();
    model_->crs = geo::Crs::from_epsg(32654);
    model_->buildings = std::move(buildings);
    model_->terrain = std::move(t);
    SceneOptions o;
    o.terrain = occlusion;
    scene_ = std::make_unique<Scene>(*model_, o);
    engine_ = fast() ? make_fast_engine(*scene_) : make_reference_engine(*scene_);
  }
  bool fast() const { return std::string(GetParam()) == "fast"; }
  std::unique_ptr<city::CityModel> model_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<Engine> engine_;
};

TerrainOcclusion around(double x, double y, double agl, double mask_deg, double block_m = 1) {
  TerrainOcclusion o;
  o.receivers = std::array<double, 4>{x - 5, y - 5, x + 5, y + 5};
  o.receiver_agl_m = agl;
  o.mask_deg = mask_deg;
  o.block_m = block_m;
  return o;
}

}  // namespace

// Receiver at x = 0, 1.5 m above the flat ground; satellite due east. The crest hides it below
// e* = atan(28.5 / 100) = 15.945 deg. The reference engine traces the ridge's own triangles:
// within 0.05 deg of e* (9 cm at the crest). The fast engine's blocks are the ground's lowest
// point in each 1 m block less 5 cm, i.e. up to 0.5 x 1 x sqrt 2 + 0.05 = 0.76 m low: its
// threshold lies up to atan(0.76 / 100) = 0.44 deg below e*, never above (asserted at
// e* - 0.5 deg and e* + 0.05 deg). The grid (shadow raster) path gives what the point path gives.
TEST_P(TerrainEngines, RidgeHidesLowSatellitesWhereTrigonometrySays) {
  build({}, ridge(), around(0, 0, 1.5, 5));
  EXPECT_FALSE(scene_->terrain().blocks().empty());
  const Vec3 r(0, 0, 1.5);
  const double e_star = std::atan(28.5 / 100) * geo::kRadToDeg;
  const double below = fast() ? e_star - 0.5 : e_star - 0.05;
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, below)).cls, SignalClass::BLOCKED);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, e_star + 0.05)).cls, SignalClass::LOS);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, 8)).cls, SignalClass::BLOCKED);
  EXPECT_EQ(engine_->trace(r, satellite(r, 270, 8)).cls, SignalClass::LOS);  // away from it
  // Along the ridge (due north) nothing rises.
  EXPECT_EQ(engine_->trace(r, satellite(r, 0, 6)).cls, SignalClass::LOS);

  GridLayer g;
  g.x0 = -4, g.y0 = -4, g.spacing = 1, g.nx = 9, g.ny = 9, g.z = 1.5;
  const std::vector<Vec3> sats{satellite(r, 90, 8), satellite(r, 90, 30), satellite(r, 270, 8)};
  const GridResult res = engine_->trace_grid(g, sats);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      for (std::size_t s = 0; s < sats.size(); ++s) {
        const Vec3 cell = g.cell(i, j);
        EXPECT_EQ(res.cls[res.at(s, c)], engine_->trace(cell, cell + (sats[s] - r)).cls)
            << i << " " << j << " " << s;
      }
    }
  }
  EXPECT_EQ(res.cls[res.at(0, 40)], SignalClass::BLOCKED);
  EXPECT_EQ(res.cls[res.at(1, 40)], SignalClass::LOS);
}

// The same ridge with a tall wall 10 m west of the receiver (x = -10, facing east). A satellite
// due east at elevation e reflects off it at height 1.5 + 10 tan e, and the reflected leg
// crosses the crest (110 m farther east) at 1.5 + 120 tan e: above 30 m iff e > 13.35 deg. So at
// 12 deg both paths are hidden (BLOCKED), at 14.5 deg the direct path is (e < 15.9) but the
// reflection clears the crest by 2.5 m (NLOS), at 20 deg both clear (MULTIPATH). Without
// terrain occluders the 12 deg case would be MULTIPATH.
TEST_P(TerrainEngines, RidgeCutsReflectedPaths) {
  build({box("wall", -20, -100, -10, 100, 60)}, ridge(), around(0, 0, 1.5, 5));
  const Vec3 r(0, 0, 1.5);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, 12)).cls, SignalClass::BLOCKED);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, 14.5)).cls, SignalClass::NLOS);
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, 20)).cls, SignalClass::MULTIPATH);
  build({box("wall", -20, -100, -10, 100, 60)}, ridge(), TerrainOcclusion{});
  EXPECT_EQ(engine_->trace(r, satellite(r, 90, 12)).cls, SignalClass::MULTIPATH);
}

// The filter keeps only terrain that can matter: with a 20 deg mask the 15.9 deg ridge can hide
// nothing from this receiver, so no block is traced; with 5 deg some are.
TEST_P(TerrainEngines, OnlyTerrainAboveTheReceiversConeIsTraced) {
  build({}, ridge(), around(0, 0, 1.5, 20));
  EXPECT_TRUE(scene_->terrain().blocks().empty());
  build({}, ridge(), around(0, 0, 1.5, 5));
  EXPECT_FALSE(scene_->terrain().blocks().empty());
  for (const auto& b : scene_->terrain().blocks()) {
    EXPECT_GT(b.x0, 40 - 1e-9);  // only the ridge's flank and beyond
    EXPECT_GT(b.top, 1.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, TerrainEngines, ::testing::Values("fast", "reference"),
                         [](const auto& param_info) { return std::string(param_info.param); });

// --- Loaded as a city model -------------------------------------------------------------------

namespace {

constexpr double kX0 = 382000, kY0 = 3946000;  // a local origin in UTM 54N

// A GeoJSON Polygon Z feature in EPSG:32654 (local coordinates + origin).
std::string feature(const std::string& props, const std::vector<std::array<double, 3>>& ring) {
  std::ostringstream s;
  s.precision(12);
  s << R"({"type":"Feature","properties":{)" << props
    << R"(},"geometry":{"type":"Polygon","coordinates":[[)";
  for (std::size_t k = 0; k <= ring.size(); ++k) {
    const auto& p = ring[k % ring.size()];
    s << (k ? "," : "") << "[" << kX0 + p[0] << "," << kY0 + p[1] << "," << p[2] << "]";
  }
  s << "]]}}";
  return s.str();
}

std::string collection(const std::vector<std::string>& features) {
  std::string s =
      R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32654"}},"features":[)";
  for (std::size_t k = 0; k < features.size(); ++k) s += (k ? "," : "") + features[k];
  return s + "]}";
}

// Small sheds whose bases put the ground on the plane z = g(x, y) over [-200, 200]^2.
template <class G>
std::vector<std::string> sheds(G g) {
  std::vector<std::string> out;
  int n = 0;
  for (double x : {-200.0, -100.0, 100.0, 200.0}) {
    for (double y : {-200.0, 200.0}) {
      out.push_back(feature(R"("id":"shed)" + std::to_string(n++) + R"(","measuredHeight":3)",
                            {{x, y, g(x, y)},
                             {x + 2, y, g(x + 2, y)},
                             {x + 2, y + 2, g(x + 2, y + 2)},
                             {x, y + 2, g(x, y + 2)}}));
    }
  }
  return out;
}

city::LoadOptions local() {
  city::LoadOptions o;
  o.target_crs = "EPSG:32654";
  return o;
}

int index_of(const city::CityModel& m, const std::string& id) {
  for (std::size_t k = 0; k < m.buildings.size(); ++k)
    if (m.buildings[k].id == id) return static_cast<int>(k);
  return -1;
}

}  // namespace

// Ground z = 0.1 x (10 %, rising east). A 20 x 20 m building at x in [0, 20] with its ring on
// the slope (Z 0 .. 2 m) and measuredHeight 10 stands on its lowest ground: base 0, top 10.
// A receiver downhill at x = -10 (ground -1), 1.5 m up (z = 0.5), looks east: the roof edge
// hides satellites below atan(9.5 / 10) = 43.53 deg. At 8 deg the ray meets the west wall at
// 1.9 m, below the ground at the building's uphill side (2 m): it is the building that blocks,
// with no gap under it, and the terrain (rising at 5.7 deg < 8 deg) does not.
TEST(TerrainCity, BuildingOnASlopeStandsOnItsLowestGround) {
  test::ScratchDir dir;
  const auto g = [](double x, double) { return 0.1 * x; };
  std::vector<std::string> fs = sheds(g);
  fs.push_back(feature(R"("id":"hall","measuredHeight":10)",
                       {{0, -10, 0}, {20, -10, 2}, {20, 10, 2}, {0, 10, 0}}));
  const city::CityModel m = city::load_city({dir.write("slope.geojson", collection(fs))}, local());
  EXPECT_EQ(m.terrain->source(), city::GroundSource::BuildingBases);
  EXPECT_NEAR(m.terrain->at(kX0 + 55, kY0 + 13), 5.5, 1e-3);  // the plane, between the bases
  const int k = index_of(m, "hall");
  ASSERT_GE(k, 0);
  const city::Building& hall = m.buildings[static_cast<std::size_t>(k)];
  EXPECT_FALSE(hall.raised);
  EXPECT_NEAR(hall.base_m, 0, 1e-3);
  EXPECT_NEAR(hall.ground_m, 0, 1e-3);
  EXPECT_NEAR(hall.top_m, 10, 1e-3);
  EXPECT_EQ(m.report.standing, m.buildings.size());

  SceneOptions so;
  so.terrain = around(kX0 - 10, kY0, 1.5, 5);
  const Scene scene(m, so);
  const Vec3 r(kX0 - 10, kY0, m.terrain->at(kX0 - 10, kY0) + 1.5);
  EXPECT_NEAR(r.z(), 0.5, 1e-3);
  const double e_star = std::atan(9.5 / 10) * geo::kRadToDeg;
  for (const auto& engine : {make_fast_engine(scene), make_reference_engine(scene)}) {
    const TraceResult low = engine->trace(r, satellite(r, 90, 8));
    EXPECT_EQ(low.cls, SignalClass::BLOCKED) << engine->name();
    EXPECT_EQ(low.blocked_by, k) << engine->name();
    EXPECT_EQ(engine->trace(r, satellite(r, 90, e_star - 0.05)).cls, SignalClass::BLOCKED);
    EXPECT_EQ(engine->trace(r, satellite(r, 90, e_star + 0.05)).cls, SignalClass::LOS);
  }
  // Scene::walls_of (the shadow raster's per-prism walls) against a scan of both wall lists,
  // on a scene with buildings and terrain blocks.
  ASSERT_GT(scene.prisms().size(), static_cast<std::size_t>(scene.building_prisms()));
  ASSERT_GT(scene.building_prisms(), 0);
  for (int p = 0; p < static_cast<int>(scene.prisms().size()); ++p) {
    const auto& list = p < scene.building_prisms() ? scene.walls() : scene.terrain_walls();
    std::vector<const Wall*> scan;
    for (const Wall& w : list)
      if (w.prism == p) scan.push_back(&w);
    const std::span<const Wall> run = scene.walls_of(p);
    ASSERT_EQ(run.size(), scan.size()) << "prism " << p;
    for (std::size_t i = 0; i < run.size(); ++i) EXPECT_EQ(&run[i], scan[i]) << "prism " << p;
  }
}

// A deck (PLATEAU-style bridge class, base 8 m, 2 m thick) spans a 20 m street between two
// 20 m buildings, over flat ground at 0. It is raised: signals pass under it. Receiver under
// it (0, 0, 1.5): the sky above is hidden (80 deg, north), a satellite low along the street
// (north, 20 deg) is seen under the deck (the ray leaves the deck's footprint at y = 5 at
// 3.3 m). Receiver 20 m north of the deck: looking south at 25 deg the ray meets the deck's
// edge at 8.5 m (blocked), at 30 deg it passes over it (10.2 m), at 10 deg under it (4.1 m at
// the north edge, 5.9 m at the south edge).
TEST(TerrainCity, DeckOverAStreet) {
  test::ScratchDir dir;
  std::vector<std::string> fs = sheds([](double, double) { return 0.0; });
  fs.push_back(feature(R"("id":"west","measuredHeight":20)",
                       {{-30, -40, 0}, {-10, -40, 0}, {-10, 40, 0}, {-30, 40, 0}}));
  fs.push_back(feature(R"("id":"east","measuredHeight":20)",
                       {{10, -40, 0}, {30, -40, 0}, {30, 40, 0}, {10, 40, 0}}));
  fs.push_back(feature(R"("id":"deck","type":"brid:Bridge","measuredHeight":2)",
                       {{-10, -5, 8}, {10, -5, 8}, {10, 5, 8}, {-10, 5, 8}}));
  const city::CityModel m = city::load_city({dir.write("deck.geojson", collection(fs))}, local());
  const int k = index_of(m, "deck");
  ASSERT_GE(k, 0);
  const city::Building& deck = m.buildings[static_cast<std::size_t>(k)];
  EXPECT_TRUE(deck.raised);
  EXPECT_EQ(deck.structure, "bridge");
  EXPECT_NEAR(deck.base_m, 8, 1e-9);
  EXPECT_EQ(m.report.raised, 1u);
  EXPECT_NEAR(m.terrain->at(kX0, kY0), 0, 1e-6);  // the deck's 8 m is not a ground point

  SceneOptions so;
  so.terrain = around(kX0, kY0, 1.5, 5);
  const Scene scene(m, so);
  const Vec3 under(kX0, kY0, 1.5), north(kX0, kY0 + 20, 1.5);
  for (const auto& engine : {make_fast_engine(scene), make_reference_engine(scene)}) {
    EXPECT_FALSE(engine->trace(under, satellite(under, 0, 80)).receiver_inside);
    EXPECT_EQ(engine->trace(under, satellite(under, 0, 80)).cls, SignalClass::BLOCKED);
    EXPECT_EQ(engine->trace(under, satellite(under, 0, 80)).blocked_by, k);
    EXPECT_EQ(engine->trace(under, satellite(under, 0, 20)).cls, SignalClass::LOS)
        << engine->name();
    EXPECT_EQ(engine->trace(north, satellite(north, 180, 25)).cls, SignalClass::BLOCKED);
    EXPECT_EQ(engine->trace(north, satellite(north, 180, 30)).cls, SignalClass::LOS);
    EXPECT_EQ(engine->trace(north, satellite(north, 180, 10)).cls, SignalClass::LOS);
    EXPECT_TRUE(engine->trace(Vec3(kX0, kY0, 9), satellite(under, 0, 80)).receiver_inside);
  }
}
