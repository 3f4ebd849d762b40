// PLATEAU round trip (the shared Shibuya LoD1 buildings and LoD2 bridges): what the loader
// makes of a national 3D city model. The ground is the TIN through the buildings' base
// vertices, so at a base vertex it must give that vertex's own elevation, read here
// independently with OGR and transformed with OSR (not through canyon's loader).
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

// |TIN - vertex Z| at the exterior-ring vertices of every `stride`-th feature of the file.
std::vector<double> base_vertex_misfits(const city::CityModel& m, const std::string& file,
                                        int stride) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(
      GDALOpenEx(file.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr)));
  EXPECT_TRUE(ds) << file;
  if (!ds) return {};
  OGRLayer* layer = ds->GetLayer(0);
  OGRSpatialReference target;
  target.SetFromUserInput(m.crs.to_wkt().c_str());
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRSpatialReference source(*layer->GetSpatialRef());
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(
      OGRCreateCoordinateTransformation(&source, &target));
  std::vector<double> misfit;
  int k = 0;
  for (auto& f : *layer) {
    if (k++ % stride) continue;
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g || wkbFlatten(g->getGeometryType()) != wkbPolygon) continue;
    const OGRLinearRing* ring = g->toPolygon()->getExteriorRing();
    for (int v = 0; v < ring->getNumPoints(); ++v) {
      double x = ring->getX(v), y = ring->getY(v);
      if (!ct->Transform(1, &x, &y)) continue;
      misfit.push_back(std::abs(m.terrain->at(x, y) - ring->getZ(v)));
    }
  }
  return misfit;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

TEST(Plateau, Lod1BuildingsStandOnTheGroundThroughTheirBases) {
  const std::string file = test::shared("city/shibuya_plateau_lod1.gpkg");
  const city::CityModel m = city::load_city({file});
  EXPECT_EQ(m.terrain->source(), city::GroundSource::BuildingBases);
  // The Shibuya valley: the station's floor at ~12 m, Dogenzaka and Miyamasuzaka at ~34 m
  // (PLATEAU heights, Tokyo Bay datum).
  EXPECT_NEAR(m.terrain->min(), 11.9, 0.5);
  EXPECT_NEAR(m.terrain->max(), 34.1, 0.5);
  // LoD1 buildings are footprints at their base: nearly all stand. (Those raised here have a
  // base more than 2.5 m above the ground under them, e.g. a deck modelled as a building.)
  EXPECT_EQ(m.report.standing + m.report.raised, m.buildings.size());
  EXPECT_GT(m.report.standing, 0.97 * static_cast<double>(m.buildings.size()));
  for (const city::Building& b : m.buildings) {
    if (b.raised) continue;
    ASSERT_LE(b.base_m, b.ground_m + 1e-6) << b.id << ": standing but above its ground";
  }
  // The TIN is resampled on a grid (2 m nodes here) and read bilinearly: at a vertex it is
  // exact up to the TIN's change within one node cell. Most vertices are on gentle slopes
  // (< 1 cm); where neighbouring buildings' bases disagree by metres the TIN is steep there.
  const std::vector<double> d = base_vertex_misfits(m, file, 5);
  ASSERT_GT(d.size(), 500u);
  std::printf(
      "%zu buildings, %zu standing; %zu base vertices: |TIN - Z| median %.3f m, p95 %.3f m, max "
      "%.3f m\n",
      m.buildings.size(), m.report.standing, d.size(), quantile(d, 0.5), quantile(d, 0.95),
      quantile(d, 1.0));
  EXPECT_LT(quantile(d, 0.5), 0.05);
  EXPECT_LT(quantile(d, 0.95), 0.5);
}

TEST(Plateau, BridgesAreRaisedDecksOnPiers) {
  const city::CityModel m = city::load_city({test::shared("city/shibuya_plateau_lod1.gpkg"),
                                             test::shared("city/shibuya_plateau_bridges.gpkg")});
  std::size_t bridge_parts = 0, raised_bridge = 0, standing_bridge = 0;
  for (const city::Building& b : m.buildings) {
    if (b.structure != "bridge") continue;
    ++bridge_parts;
    (b.raised ? raised_bridge : standing_bridge)++;
    if (b.raised) {
      ASSERT_GT(b.base_m, b.ground_m + 2.5 - 1e-6) << b.id;
    }
  }
  // Every bridge part is a column of a decomposed LoD2 solid, not a sliver "building".
  EXPECT_EQ(bridge_parts, m.report.solid_columns);
  EXPECT_GT(bridge_parts, 1000u);
  // Decks over the streets float; the piers and abutments reach the ground.
  std::printf("%zu bridge columns: %zu raised, %zu standing\n", bridge_parts, raised_bridge,
              standing_bridge);
  EXPECT_GT(raised_bridge, standing_bridge);
  EXPECT_GT(standing_bridge, 0u);
  EXPECT_EQ(m.report.raised + m.report.standing, m.buildings.size());
}
