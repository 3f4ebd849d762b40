// A layer over sloping ground (banded_layer.hpp) on the shared PLATEAU Shibuya model (LoD1
// buildings + LoD2 bridges, ground through the building bases): the south-west tile of
// jobs/shibuya.toml (256 x 256 m at 2 m, ground ~15-26 m), receivers 1.5 m above the ground,
// every satellite above 10 deg at 2026-04-27T19:00Z. In one run: the tile traced as one flat
// layer (the floor: what a flat city costs), banded at 0.25 m and 0.5 m with one rectangle
// per band and with the chosen blocks, and every cell at its own height in one call per
// satellite (GridLayer::heights, what the map stage does since session 25).
// Run: build/release/canyon_banded_bench
#include <benchmark/benchmark.h>

#include <string>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/banded_layer.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"

using namespace canyon;
using namespace canyon::raytrace;

namespace {

const std::string kData = CANYON_SHARED_DATASETS;

struct World {
  city::CityModel model;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<Engine> engine;
  std::vector<Vec3> satellites;
  GridLayer grid;
  std::vector<double> z;  // per cell: ground + 1.5 m
};

const World& world() {
  static World w = [] {
    World x;
    city::LoadOptions o;
    o.target_crs = "EPSG:32654";
    x.model = city::load_city(
        {kData + "/city/shibuya_plateau_lod1.gpkg", kData + "/city/shibuya_plateau_bridges.gpkg"},
        o);
    x.grid.spacing = 2.0;
    x.grid.x0 = 382140.0 + 1.0;  // cell centres, as the map's layout puts them
    x.grid.y0 = 3946665.0 + 1.0;
    x.grid.nx = x.grid.ny = 128;
    SceneOptions so;
    so.terrain.receivers = std::array<double, 4>{382140.0, 3946665.0, 382396.0, 3946921.0};
    so.terrain.receiver_agl_m = 1.5;
    so.terrain.mask_deg = 9.9;
    x.scene = std::make_unique<Scene>(x.model, so);
    x.engine = make_fast_engine(*x.scene);
    for (int j = 0; j < x.grid.ny; ++j)
      for (int i = 0; i < x.grid.nx; ++i) {
        const Vec3 p = x.grid.cell(i, j);
        x.z.push_back(x.model.terrain->at(p.x(), p.y()) + 1.5);
      }
    const auto e = x.model.extent();
    const SceneFrame frame(x.model.crs, 0.5 * (e.min_x + e.max_x), 0.5 * (e.min_y + e.max_y),
                           x.model.ground_elevation_m);
    gnss::NavigationSet nav;
    const auto t = geo::parse_iso8601("2026-04-27T19:00:00Z");
    gnss::load_nav_file(nav, kData + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz", t);
    nav.finalize();
    gnss::SkyQuery q;
    q.time = t;
    q.observer = frame.origin_geodetic();
    q.mask_deg = 10;
    for (const auto& s : gnss::compute_sky(nav, q).satellites)
      x.satellites.push_back(frame.from_ecef(*s.apparent_position));
    return x;
  }();
  return w;
}

void count(benchmark::State& state, const World& w, const Banding& b) {
  const double pairs = static_cast<double>(w.grid.size() * w.satellites.size());
  state.counters["pairs_per_s"] =
      benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bands"] = static_cast<double>(b.band_z.size());
}

// The tile traced as one layer `g` in one call per satellite (`counted`: the bands reported).
void whole_layer(benchmark::State& state, const GridLayer& g, const Banding& counted) {
  const World& w = world();
  GridResult out;
  for (auto _ : state) {
    w.engine->trace_grid(g, w.satellites, out);
    benchmark::DoNotOptimize(out.cls.data());
  }
  count(state, w, counted);
}

void BM_FlatLayer(benchmark::State& state) {
  const World& w = world();
  GridLayer g = w.grid;
  g.z = *std::min_element(w.z.begin(), w.z.end());
  whole_layer(state, g, band_cells(std::vector<double>(w.z.size(), g.z)));
}

void BM_OwnHeights(benchmark::State& state) {
  const World& w = world();
  whole_layer(state, with_heights(w.grid, w.z), band_cells(w.z));
}

// How a banded run's bands are cut into rectangles: one per band, blocks at the first banding
// code's call cost (2,000 cells), or the map stage's own choice until session 25
// (banding_rectangles: 500 cells).
enum class Rects { WholeBand, Blocks, MapBlocks };

void banded(benchmark::State& state, double band_m, Rects how) {
  const World& w = world();
  const Banding b = band_cells(w.z, band_m);
  std::vector<std::vector<CellRect>> rects;
  if (how == Rects::MapBlocks) {
    rects = banding_rectangles(w.grid, b);
  } else {
    for (std::size_t k = 0; k < b.band_z.size(); ++k)
      rects.push_back(
          band_rectangles(w.grid, b, static_cast<int>(k), how == Rects::Blocks ? 2000.0 : 1e18));
  }
  GridResult out, scratch;
  for (auto _ : state) {
    trace_banded(*w.engine, w.grid, b, w.satellites, out, scratch, rects);
    benchmark::DoNotOptimize(out.cls.data());
  }
  count(state, w, b);
}

void BM_Bands05MapBlocks(benchmark::State& s) {
  banded(s, 0.5, Rects::MapBlocks);
}
void BM_Bands025WholeBand(benchmark::State& s) {
  banded(s, 0.25, Rects::WholeBand);
}
void BM_Bands025Blocks(benchmark::State& s) {
  banded(s, 0.25, Rects::Blocks);
}
void BM_Bands05WholeBand(benchmark::State& s) {
  banded(s, 0.5, Rects::WholeBand);
}
void BM_Bands05Blocks(benchmark::State& s) {
  banded(s, 0.5, Rects::Blocks);
}

}  // namespace

BENCHMARK(BM_FlatLayer)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(2.0);
BENCHMARK(BM_OwnHeights)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(2.0);
BENCHMARK(BM_Bands05MapBlocks)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_Bands025WholeBand)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_Bands025Blocks)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_Bands05WholeBand)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_Bands05Blocks)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK_MAIN();
