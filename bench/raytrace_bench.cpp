// Ray-tracing throughput on the shared Manhattan model (1 m grid, one height layer, every
// satellite above 5 deg at 2026-04-27T14:00Z): (cell, satellite) pairs per second, reflections
// included, for the fast and the reference engine on the same 100 x 100 m patch in one run,
// and for the fast engine on the whole model; the whole model at the demo's ten heights, each
// traced afresh or all sharing one memo (docs/benchmarks.md, "Epochs per slot", across
// heights). Run: build/release/canyon_raytrace_bench
#include <benchmark/benchmark.h>

#include <string>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_layer.hpp"

using namespace canyon;
using namespace canyon::raytrace;

namespace {

const std::string kData = CANYON_SHARED_DATASETS;

// The shared Manhattan layer (1 m, 30 m above the ground, the whole extent), a 100 m patch at
// its centre, and the sky above 5 deg at the frame's origin.
struct World {
  bench::ManhattanLayer manhattan{kData, 1.0, 30.0};
  const std::unique_ptr<Scene>& scene = manhattan.scene;
  std::vector<Vec3> satellites;
  GridLayer whole, patch;
  World() {
    whole = manhattan.grid;
    patch = whole;
    const auto e = manhattan.model.extent();
    patch.x0 = 0.5 * (e.min_x + e.max_x) - 50;
    patch.y0 = 0.5 * (e.min_y + e.max_y) - 50;
    patch.nx = patch.ny = 100;
    const auto t = geo::parse_iso8601("2026-04-27T14:00:00Z");
    const gnss::NavigationSet nav =
        gnss::load_navigation({kData + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"}, t, 0);
    satellites = bench::scene_sky(nav, *manhattan.frame, t, 5).positions;
  }
};

const World& world() {
  static const World w;
  return w;
}

// `reuse`: one result kept across calls, as the map pipeline does across epochs (no allocation,
// no first touch of fresh pages); else a new result per call.
void run(benchmark::State& state, bool fast, const GridLayer& grid, bool reuse = false) {
  const World& w = world();
  const auto engine = fast ? make_fast_engine(*w.scene) : make_reference_engine(*w.scene);
  GridResult kept;
  if (reuse) engine->trace_grid(grid, w.satellites, kept);  // warm-up: sizes the result
  for (auto _ : state) {
    if (reuse) {
      engine->trace_grid(grid, w.satellites, kept);
      benchmark::DoNotOptimize(kept.cls.data());
    } else {
      benchmark::DoNotOptimize(engine->trace_grid(grid, w.satellites));
    }
  }
  const double pairs = static_cast<double>(grid.size() * w.satellites.size());
  state.counters["pairs_per_s"] =
      benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["satellites"] = static_cast<double>(w.satellites.size());
}

void BM_ReferencePatch(benchmark::State& s) {
  run(s, false, world().patch);
}
void BM_FastPatch(benchmark::State& s) {
  run(s, true, world().patch);
}
void BM_FastWholeModel(benchmark::State& s) {
  run(s, true, world().whole);
}
void BM_FastWholeModelReused(benchmark::State& s) {
  run(s, true, world().whole, true);
}

// The demo's ten heights of the whole model, in ascending order, each traced afresh or all
// sharing one memo (the leg-2 work of a lower layer serves the higher ones).
void heights(benchmark::State& state, bool shared) {
  const World& w = world();
  const auto engine = make_fast_engine(*w.scene);
  GridResult kept;
  GridLayer g = w.whole;
  engine->trace_grid(g, w.satellites, kept);
  for (auto _ : state) {
    std::unique_ptr<TraceMemo> memo;
    for (double z : {2.0, 10.0, 20.0, 30.0, 45.0, 60.0, 80.0, 100.0, 125.0, 150.0}) {
      g.z = z;
      if (shared) {
        engine->trace_grid(g, w.satellites, kept, memo);
      } else {
        engine->trace_grid(g, w.satellites, kept);
      }
      benchmark::DoNotOptimize(kept.cls.data());
    }
  }
}
void BM_FastHeightsFresh(benchmark::State& s) {
  heights(s, false);
}
void BM_FastHeightsSharedMemo(benchmark::State& s) {
  heights(s, true);
}

}  // namespace

BENCHMARK(BM_FastHeightsFresh)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_FastHeightsSharedMemo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_ReferencePatch)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_FastPatch)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_FastWholeModel)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_FastWholeModelReused)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
