// The map stage end to end on a small patch of the shared Manhattan model: tiled runs equal an
// untiled run cell for cell (halo included); re-runs compute nothing; changed inputs recompute
// exactly the units that depend on them; rasters carry CRS, nodata and band names.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "canyon/city/city_model.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/tile_store.hpp"
#include "job_file.hpp"
#include "map_layout.hpp"
#include "map_runner.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

const char* kVariables[] = {"error_max_m", "error_mean_m", "cp",          "n_sats_used", "hdop",
                            "ground_m",    "error_p50_m",  "error_p95_m", "nofix_frac",  "mask"};

// ~85 m x 78 m of the Upper East Side at 2 m, two heights, one 30-min slot of 2 epochs.
std::string small_job(const test::ScratchDir& dir, const std::string& name, int tile,
                      const std::string& extra_grid = "", const std::string& buildings = "",
                      const std::string& nav = "") {
  const std::string data = CANYON_SHARED_DATASETS;
  std::string text = R"([job]
name = "small"
[area]
bbox = [-73.9556, 40.7795, -73.9546, 40.7802]
[grid]
resolution_m = 2
tile_size_cells = )" +
                     std::to_string(tile) + "\nheights_m = [2, 30]\n" + extra_grid + R"(
[time]
start = "2026-04-27T14:00:00Z"
end = "2026-04-27T14:30:00Z"
slot_minutes = 30
epochs_per_slot = 2
[buildings]
files = [")" + (buildings.empty() ? data + "/city/manhattan_ues_osm.geojson" : buildings) +
                     R"("]
[navigation]
files = [")" + (nav.empty() ? data + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz" : nav) +
                     R"("]
[output]
store = ")" + dir.file(name + "-store") +
                     "\"\n";
  return dir.write(name + ".toml", text);
}

map::MapOutcome run(const std::string& job_path, bool force = false) {
  map::MapOptions o;
  o.force = force;
  return map::run_map(job::read_job(job_path), o, null_reporter());
}

// The published mosaic of a variable at a height, as one array.
std::vector<float> mosaic(const std::string& store_dir, int height, const std::string& variable,
                          store::RasterGrid& g) {
  const store::TileStore store = store::TileStore::open(store_dir);
  const auto slots = store.published_slots();
  EXPECT_EQ(slots.size(), 1u);
  const store::PublishedLayer& layer = slots.at(0).layer_at_index(height);
  if (layer.has(variable)) return store::read_float_band(layer.path(variable), 1, g);
  ADD_FAILURE() << "no mosaic " << variable << " at height " << height;
  return {};
}

}  // namespace

TEST(MapStage, TiledEqualsUntiledAndRerunIsNoOp) {
  test::ScratchDir dir;
  const std::string tiled = small_job(dir, "tiled", 16);   // 3 x 3 tiles, edges cropped
  const std::string whole = small_job(dir, "whole", 256);  // one tile
  const auto a = run(tiled);
  const auto b = run(whole);
  EXPECT_EQ(a.computed, 18);  // 9 tiles x 2 heights x 1 slot
  EXPECT_EQ(b.computed, 2);
  EXPECT_EQ(a.failed + b.failed, 0);
  EXPECT_EQ(a.slots_published, 1);
  long compared = 0, with_error = 0, obstacles = 0;
  for (int h = 0; h < 2; ++h) {
    for (const char* v : kVariables) {
      store::RasterGrid ga, gb;
      const auto va = mosaic(a.store, h, v, ga);
      const auto vb = mosaic(b.store, h, v, gb);
      ASSERT_EQ(ga.cols, gb.cols);
      ASSERT_EQ(ga.rows, gb.rows);
      EXPECT_DOUBLE_EQ(ga.left, gb.left);
      EXPECT_DOUBLE_EQ(ga.top, gb.top);
      ASSERT_EQ(va.size(), vb.size());
      for (std::size_t i = 0; i < va.size(); ++i) {
        ASSERT_EQ(va[i], vb[i]) << v << " height " << h << " cell " << i;
        ++compared;
        if (std::string(v) == "error_max_m") with_error += va[i] > 0;
        if (std::string(v) == "mask") obstacles += (static_cast<int>(va[i]) & 1);
      }
    }
  }
  std::printf(
      "tiled (16-cell tiles) vs untiled: %ld raster values equal; %ld cells with an error, "
      "%ld obstacle cells\n",
      compared, with_error, obstacles);
  EXPECT_GT(with_error, 1000);
  EXPECT_GT(obstacles, 100);  // the patch has buildings in it

  // Without the halo the tiles lose the buildings just outside them and the maps differ: the
  // equality above is the halo's doing, not an accident of this patch.
  const auto no_halo = run(small_job(dir, "nohalo", 16, "halo_m = 0\n"));
  const auto no_halo_whole = run(small_job(dir, "nohalo-whole", 256, "halo_m = 0\n"));
  long differ = 0;
  for (int h = 0; h < 2; ++h) {
    store::RasterGrid g0, g1;
    const auto v0 = mosaic(no_halo.store, h, "error_max_m", g0);
    const auto v1 = mosaic(no_halo_whole.store, h, "error_max_m", g1);
    for (std::size_t i = 0; i < v0.size() && i < v1.size(); ++i) differ += v0[i] != v1[i];
  }
  std::printf("with halo_m = 0: %ld cells of the tiled run differ from the untiled one\n", differ);
  EXPECT_GT(differ, 100);

  const auto again = run(tiled);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.reused, 18);
  EXPECT_EQ(again.slots_published, 0);  // same version: nothing to publish
  const auto forced = run(whole, true);
  EXPECT_EQ(forced.computed, 2);
}

TEST(MapStage, RastersOpenWithCrsNodataAndBandNames) {
  test::ScratchDir dir;
  const auto r = run(small_job(dir, "s", 32));
  const store::TileStore store = store::TileStore::open(r.store);
  const store::TileStore& idx = store;
  EXPECT_EQ(store.verify().integrity, "ok");
  GDALAllRegister();
  long files = 0;
  std::set<std::string> seen;
  for (const auto& st : idx.slot_states()) {
    ASSERT_TRUE(st.published_at);
    for (const auto& u : idx.expected_unit_rows(st.slot.id)) {
      for (const auto& row : u.rasters) {
        if (!seen.insert(row.path).second) continue;
        GDALDataset* ds =
            static_cast<GDALDataset*>(GDALOpen((r.store + "/" + row.path).c_str(), GA_ReadOnly));
        ASSERT_NE(ds, nullptr) << row.path;
        ASSERT_NE(ds->GetSpatialRef(), nullptr);
        EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32618");
        EXPECT_STREQ(ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE"), "COG");
        if (row.variable == "mask") {
          EXPECT_EQ(ds->GetRasterBand(1)->GetRasterDataType(), GDT_Byte);
          EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "mask");
        } else {
          ASSERT_EQ(ds->GetRasterCount(), 9);
          for (int b = 1; b <= 9; ++b) {
            int has = 0;
            EXPECT_EQ(ds->GetRasterBand(b)->GetNoDataValue(&has), -9999.0);
            EXPECT_TRUE(has);
            EXPECT_STREQ(ds->GetRasterBand(b)->GetDescription(), kVariables[b - 1]);
          }
          EXPECT_STREQ(ds->GetRasterBand(1)->GetUnitType(), "m");
        }
        GDALClose(ds);
        ++files;
      }
    }
    const auto published = idx.published(st.slot.id);
    ASSERT_TRUE(published);
    std::size_t mosaics = 0;
    for (const auto& layer : published->layers()) mosaics += layer.variables().size();
    EXPECT_EQ(mosaics, 20u);  // 10 variables x 2 heights
  }
  EXPECT_EQ(files, 2 * 2 * 4);  // (Float32 + mask) x 2 heights x 2 x 2 tiles
}

TEST(MapStage, ChangedInputsRecomputeExactlyWhatDependsOnThem) {
  test::ScratchDir dir;
  const std::string data = CANYON_SHARED_DATASETS;
  // Buildings: a copy of the model with one building inside the patch made 7 m taller. With a
  // 4 m halo only the tiles within 4 m of it depend on it.
  std::ifstream in(data + "/city/manhattan_ues_osm.geojson");
  nlohmann::json gj = nlohmann::json::parse(in);
  const std::string copy = dir.file("buildings.geojson");
  { std::ofstream(copy) << gj.dump(); }
  const std::string halo = "halo_m = 4\n";
  const std::string job_path = small_job(dir, "inc", 16, halo, copy);
  const auto first = run(job_path);
  ASSERT_EQ(first.computed, 18);

  // The building that the fewest tiles (but at least one) depend on, by the store's tile grid.
  const job::Job job = job::read_job(job_path);
  const map::MapLayout layout(job);
  city::LoadOptions load;
  load.target_crs = layout.area().crs;
  const auto model = city::load_city({copy}, load);
  const auto tiles = layout.tile_defs();
  std::string changed_id;
  long expected_tiles = 100;
  for (const auto& b : model.buildings) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : b.footprint.outer) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x),
      y1 = std::max(y1, p.y);
    }
    long n = 0;
    for (const auto& t : tiles) {  // tiles whose halo reaches the building's bounding box
      if (x1 >= t.x_min - 4 && x0 <= t.x_max + 4 && y1 >= t.y_min - 4 && y0 <= t.y_max + 4) ++n;
    }
    if (n > 0 && n < expected_tiles) {
      expected_tiles = n;
      changed_id = b.id;
    }
  }
  ASSERT_FALSE(changed_id.empty());
  ASSERT_LT(expected_tiles, 9);  // the test must leave some tiles untouched
  for (auto& f : gj["features"]) {
    if (f["properties"].value("@id", "") == changed_id) {
      const double h = std::stod(f["properties"]["height"].get<std::string>());
      f["properties"]["height"] = std::to_string(h + 7);
    }
  }
  { std::ofstream(copy) << gj.dump(); }
  const auto second = run(job_path);
  EXPECT_EQ(second.computed, expected_tiles * 2) << "building " << changed_id;
  EXPECT_EQ(second.reused, 18 - expected_tiles * 2);
  EXPECT_EQ(second.slots_published, 1);

  // Navigation: the same content in other bytes (decompressed) recomputes nothing; another
  // navigation file (GPS only) changes every slot's satellites and recomputes everything.
  const std::string plain = dir.file("nav.rnx");
  ASSERT_EQ(std::system(("gzip -dc '" + data + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz' > '" +
                         plain + "'")
                            .c_str()),
            0);
  const auto same = run(small_job(dir, "inc", 16, halo, copy, plain));
  EXPECT_EQ(same.computed, 0);
  const auto gps = run(small_job(dir, "inc", 16, halo, copy, data + "/gnss/brdc1170.26n"));
  EXPECT_EQ(gps.computed, 18);
}
