// The store library: index schema and migrations, GeoPackage compatibility (GDAL/OGR reads the
// tile grid), the publish rule, pruning, fragment merging; raster files round-trip through GDAL
// with CRS, nodata, band names and units.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <filesystem>
#include <fstream>

#include "canyon/core/digest.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/raster_io.hpp"
#include "store_index.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

store::GridDefinition grid() {
  OGRSpatialReference srs;
  srs.importFromEPSG(32618);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  store::GridDefinition g;
  g.crs_wkt = wkt;
  CPLFree(wkt);
  g.srs_id = 32618;
  g.srs_name = "WGS 84 / UTM zone 18N";
  g.origin_x = 588000;
  g.origin_y = 4514000;
  g.resolution_m = 2;
  g.tile_size = 16;
  g.cells_x = 32;
  g.cells_y = 16;
  return g;
}

std::vector<store::TileDef> tiles() {
  return {{0, 0, 588000, 4514000, 588032, 4514032, 16, 16},
          {1, 0, 588032, 4514000, 588064, 4514032, 16, 16}};
}

void define(store::StoreIndex& idx) {
  idx.define_grid(grid(), tiles());
  idx.define_slots({{"S1", "2026-04-27T14:00:00Z", "2026-04-27T15:00:00Z", 4},
                    {"S2", "2026-04-27T15:00:00Z", "2026-04-27T16:00:00Z", 4}});
  idx.define_heights({{0, 2.0, "h002m", "ground", {}}});
}

store::UnitRow unit(const std::string& slot, int tx, const std::string& fp, long run) {
  store::UnitRow u;
  u.key = {slot, 0, tx, 0};
  u.fingerprint = fp;
  u.run_id = run;
  u.created_at = store::utc_now_iso8601();
  u.cells = 256;
  store::RasterRow r;
  r.variable = "error_max_m";
  r.path = "rasters/" + slot + "/t" + std::to_string(tx) + ".tif";
  r.sha256 = sha256_hex(fp);
  r.min = 1;
  r.max = 2;
  r.mean = 1.5;
  r.valid_cells = 256;
  u.rasters.push_back(r);
  return u;
}

}  // namespace

TEST(StoreIndex, CreatesGeoPackageAndMigratesOnce) {
  test::ScratchDir dir;
  const std::string path = dir.file("index.gpkg");
  {
    store::StoreIndex idx(path);
    EXPECT_EQ(idx.schema_version(), store::StoreIndex::latest_schema_version());
    define(idx);
    EXPECT_EQ(idx.integrity_check(), "ok");
  }
  {
    store::StoreIndex again(path);  // reopening applies nothing and keeps the grid
    ASSERT_TRUE(again.grid_key());
    EXPECT_EQ(*again.grid_key(), grid().key());
    auto other = grid();
    other.resolution_m = 1;
    EXPECT_THROW(again.define_grid(other, tiles()), std::invalid_argument);
  }
  // GDAL sees a GeoPackage with the tile grid as a polygon layer in the working CRS.
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  ASSERT_NE(ds, nullptr);
  EXPECT_STREQ(ds->GetDriver()->GetDescription(), "GPKG");
  OGRLayer* layer = ds->GetLayerByName("tiles");
  ASSERT_NE(layer, nullptr);
  EXPECT_EQ(layer->GetFeatureCount(), 2);
  EXPECT_EQ(layer->GetGeomType(), wkbPolygon);
  ASSERT_NE(layer->GetSpatialRef(), nullptr);
  EXPECT_STREQ(layer->GetSpatialRef()->GetAuthorityCode(nullptr), "32618");
  OGREnvelope env;
  ASSERT_EQ(layer->GetExtent(&env), OGRERR_NONE);
  EXPECT_DOUBLE_EQ(env.MinX, 588000);
  EXPECT_DOUBLE_EQ(env.MaxX, 588064);
  layer->ResetReading();
  OGRFeature* f = layer->GetNextFeature();
  ASSERT_NE(f, nullptr);
  EXPECT_NEAR(f->GetGeometryRef()->toPolygon()->get_Area(), 32.0 * 32.0, 1e-9);
  OGRFeature::DestroyFeature(f);
  GDALClose(ds);
}

TEST(StoreIndex, NotAnIndexIsRefused) {
  test::ScratchDir dir;
  const std::string path = dir.file("other.sqlite");
  {
    store::StoreIndex idx(path);  // creates a canyon index
  }
  const std::string foreign = dir.file("foreign.gpkg");
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
  GDALDataset* ds = drv->Create(foreign.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  ds->CreateLayer("roads", nullptr, wkbLineString, nullptr);
  GDALClose(ds);
  EXPECT_THROW(store::StoreIndex{foreign}, std::runtime_error);
}

TEST(StoreIndex, SlotPublishedOnlyWhenEveryExpectedUnitMatches) {
  test::ScratchDir dir;
  store::StoreIndex idx(dir.file("index.gpkg"));
  define(idx);
  const long run = idx.begin_run({"job", "job.toml", "h", "[]", "", "host", 4});
  idx.set_expected(run, {{{"S1", 0, 0, 0}, "a"},
                         {{"S1", 0, 1, 0}, "b"},
                         {{"S2", 0, 0, 0}, "c"},
                         {{"S2", 0, 1, 0}, "d"}});
  idx.put_unit(unit("S1", 0, "a", run));
  idx.put_unit(unit("S2", 0, "c", run));
  idx.put_unit(unit("S2", 1, "stale", run));  // an old unit with another fingerprint
  auto st = idx.slot_states();
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].done, 1);
  EXPECT_FALSE(st[0].complete());
  EXPECT_EQ(st[1].done, 1);  // the stale unit does not count
  idx.put_unit(unit("S1", 1, "b", run));
  st = idx.slot_states();
  EXPECT_TRUE(st[0].needs_publish());
  EXPECT_EQ(idx.expected_unit_rows("S1").size(), 2u);
  idx.publish("S1", st[0].version, run, {{0, "error_max_m", "mosaics/S1/h002m/error_max_m.vrt"}});
  st = idx.slot_states();
  EXPECT_TRUE(st[0].complete());
  EXPECT_FALSE(st[0].needs_publish());  // same version: publishing again is a no-op
  EXPECT_TRUE(st[0].published_at.has_value());
  // A new expectation for a unit makes the slot need a new publish once it is done.
  idx.set_expected(run, {{{"S1", 0, 1, 0}, "b2"}});
  st = idx.slot_states();
  EXPECT_FALSE(st[0].complete());
  ASSERT_TRUE(idx.unit({"S1", 0, 1, 0}));
  EXPECT_EQ(idx.unit({"S1", 0, 1, 0})->rasters.at(0).sha256, sha256_hex("b"));
  idx.finish_run(run, "done", 4, 0, 0, "");
  const auto runs = idx.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, run);
  EXPECT_EQ(runs[0].info.job_path, "job.toml");
  EXPECT_EQ(runs[0].info.units_total, 4);
  EXPECT_EQ(runs[0].status, "done");
  EXPECT_EQ(runs[0].units_computed, 4);
  EXPECT_FALSE(runs[0].finished_at.empty());
  EXPECT_EQ(idx.integrity_check(), "ok");
}

TEST(StoreIndex, SnapshotReadsWithoutLocksAndRefusesWrites) {
  test::ScratchDir dir;
  const std::string path = dir.file("index.gpkg");
  {
    store::StoreIndex idx(path);
    define(idx);
    const long run = idx.begin_run({"job", "job.toml", "h", "[]", "", "host", 1});
    idx.set_expected(run, {{{"S1", 0, 0, 0}, "a"}});
    idx.put_unit(unit("S1", 0, "a", run));
  }  // closed: the WAL is checkpointed into the file
  const auto snap = store::StoreIndex::snapshot(path);
  ASSERT_TRUE(snap.unit({"S1", 0, 0, 0}));
  EXPECT_EQ(snap.unit({"S1", 0, 0, 0})->fingerprint, "a");
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));  // no WAL or shm files made
  EXPECT_FALSE(std::filesystem::exists(path + "-shm"));
  auto writable = store::StoreIndex::snapshot(path);
  EXPECT_THROW(writable.begin_run({"job", "job.toml", "h", "[]", "", "host", 1}),
               std::runtime_error);
  EXPECT_THROW(store::StoreIndex::snapshot(dir.file("missing.gpkg")), std::runtime_error);
}

TEST(StoreIndex, PruneAndMerge) {
  test::ScratchDir dir;
  const std::string main_path = dir.file("index.gpkg"), frag_path = dir.file("frag.gpkg");
  {
    store::StoreIndex frag(frag_path);
    define(frag);
    const long run = frag.begin_run({"job", "job.toml", "h", "[]", "1/2", "host", 4});
    frag.set_expected(run, {{{"S1", 0, 0, 0}, "a"}, {{"S1", 0, 1, 0}, "b"}});
    frag.put_unit(unit("S1", 1, "b", run));
  }
  store::StoreIndex idx(main_path);
  define(idx);
  const long run = idx.begin_run({"job", "job.toml", "h", "[]", "0/2", "host", 4});
  idx.set_expected(run, {{{"S1", 0, 0, 0}, "a"}, {{"S1", 0, 1, 0}, "b"}});
  idx.put_unit(unit("S1", 0, "a", run));
  EXPECT_FALSE(idx.slot_states()[0].complete());
  EXPECT_EQ(idx.merge_fragment(frag_path), 1);
  EXPECT_TRUE(idx.slot_states()[0].complete());
  EXPECT_EQ(idx.integrity_check(), "ok");

  const auto [paths, slots] = idx.prune_before("2026-04-27T15:30:00Z");
  ASSERT_EQ(slots.size(), 1u);  // S1 ended 15:00; S2 ends 16:00 and stays
  EXPECT_EQ(slots[0], "S1");
  EXPECT_EQ(paths.size(), 2u);
  EXPECT_FALSE(idx.unit({"S1", 0, 0, 0}));
  ASSERT_EQ(idx.slot_states().size(), 1u);
  EXPECT_EQ(idx.slot_states()[0].slot.id, "S2");
}

TEST(RasterIo, CogRoundTripWithCrsNodataAndBandNames) {
  test::ScratchDir dir;
  store::RasterGrid g;
  OGRSpatialReference srs;
  srs.importFromEPSG(32650);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  g.crs_wkt = wkt;
  CPLFree(wkt);
  g.left = 836000;
  g.top = 2470000;
  g.pixel = 1;
  g.cols = 300;  // > one 128-pixel block: overviews are built
  g.rows = 200;
  std::vector<float> a(300 * 200), b(300 * 200);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = static_cast<float>(i % 977) * 0.25f;
    b[i] = i % 7 == 0 ? -9999.f : 3.f;
  }
  const std::string path = dir.file("x/unit.tif");
  store::write_float_cog(
      path, g,
      {{"error_max_m", "m", "worst error", a.data()}, {"cp", "", "contact points", b.data()}},
      -9999.f);
  EXPECT_FALSE(std::filesystem::exists(store::part_path(path)));
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterCount(), 2);
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "error_max_m");
  EXPECT_STREQ(ds->GetRasterBand(1)->GetUnitType(), "m");
  EXPECT_STREQ(ds->GetRasterBand(2)->GetDescription(), "cp");
  int has = 0;
  EXPECT_EQ(ds->GetRasterBand(2)->GetNoDataValue(&has), -9999.0);
  EXPECT_TRUE(has);
  EXPECT_GE(ds->GetRasterBand(1)->GetOverviewCount(), 1);
  const char* layout = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
  ASSERT_NE(layout, nullptr);
  EXPECT_STREQ(layout, "COG");
  EXPECT_STREQ(ds->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32650");
  GDALClose(ds);
  store::RasterGrid back;
  double nodata = 0;
  const auto values = store::read_float_band(path, 1, back, &nodata);
  EXPECT_EQ(values, a);  // lossless
  EXPECT_EQ(back.cols, 300);
  EXPECT_DOUBLE_EQ(back.left, 836000);
  EXPECT_DOUBLE_EQ(back.top, 2470000);

  // A VRT mosaic of two tiles side by side reads as one raster.
  store::RasterGrid g2 = g;
  g2.left += 300;
  const std::string path2 = dir.file("x/unit2.tif");
  store::write_float_cog(path2, g2,
                         {{"error_max_m", "m", "worst error", b.data()}, {"cp", "", "", a.data()}},
                         -9999.f);
  const std::string vrt = dir.file("m/error_max_m.vrt");
  store::write_vrt_mosaic(vrt, {path, path2}, 1, "error_max_m");
  store::RasterGrid mg;
  const auto mosaic = store::read_float_band(vrt, 1, mg);
  ASSERT_EQ(mg.cols, 600);
  EXPECT_EQ(mosaic[0], a[0]);
  EXPECT_EQ(mosaic[300 + 1], b[1]);
  EXPECT_EQ(mosaic[600 * 5 + 299], a[300 * 5 + 299]);
}

TEST(DurableFile, ReplacesAtomicallyAndCleansStrays) {
  test::ScratchDir dir;
  const std::string p = dir.file("a/b.txt");
  std::filesystem::create_directories(dir.file("a"));
  store::write_file_durably(p, "one");
  store::write_file_durably(p, "two");
  EXPECT_EQ(test::read_text(p), "two");
  // The temporary name is canyon's own: another program's "*.part" file is never touched.
  EXPECT_EQ(store::part_path(dir.file("a/c.tif")), dir.file("a/.canyon-part.c.tif"));
  { std::ofstream(store::part_path(dir.file("a/c.tif"))) << "half"; }
  { std::ofstream(dir.file("a/movie.mkv.part")) << "someone else's download"; }
  EXPECT_TRUE(store::remove_part_of(dir.file("a/c.tif")));
  EXPECT_FALSE(store::remove_part_of(dir.file("a/c.tif")));
  EXPECT_FALSE(std::filesystem::exists(store::part_path(dir.file("a/c.tif"))));
  EXPECT_TRUE(std::filesystem::exists(dir.file("a/movie.mkv.part")));
  EXPECT_TRUE(std::filesystem::exists(p));
}
