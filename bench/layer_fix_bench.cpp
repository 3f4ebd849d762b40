// Error model + fix over a real ray-traced layer: the fast engine's classes and extra paths on
// one map tile's worth of the Manhattan model (256 x 256 cells at 1 m, at 2 m above ground), 32
// satellites at 2026-04-27T14:00Z, 10 deg mask; per cell: envelope lookups and the fix (error +
// HDOP/PDOP).
// Baseline in the same run: solve_fix (iterated Gauss-Newton). BM_EpochModelPhoneLayer: the map
// stage's whole per-cell prediction (predict::EpochModel, smartphone-l1l5: Fresnel reflection
// loss per wall, C/N0 weights, carrier-phase multipath) over the same cells. Run:
// build/release/canyon_layer_fix_bench
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "canyon/city/city_model.hpp"
#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/predict/epoch_model.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "canyon/receiver/linear_fixer.hpp"
#include "manhattan_layer.hpp"

using namespace canyon;

namespace {

const std::string kData = CANYON_SHARED_DATASETS;

struct Layer {
  geo::Ecef truth;  // patch centre (the cells' own positions differ by < 200 m: negligible here)
  std::vector<geo::Ecef> sats;
  std::vector<Eigen::Vector3d> los;
  std::vector<int> systems;
  std::vector<double> elevation, weight;
  std::vector<double> weight_by_elevation;  // sin^2(el): unequal, as C/N0 weights are
  std::size_t cells = 0;
  std::vector<std::uint8_t> used;  // [cell * n + sat]
  std::vector<double> extra;       // [cell * n + sat], NaN when none
  std::vector<receiver::PathClass> cls;
  receiver::MultipathEnvelope envelope{receiver::ReceiverConfig{}};
  predict::EpochSatellites epoch;  // for the EpochModel
  raytrace::GridResult traced;     // the tracer's own layout
  std::vector<raytrace::Wall> walls;
};

const Layer& layer() {
  static Layer L = [] {
    Layer x;
    // The shared Manhattan layer at 2 m, cut to the 256 m tile at its centre (the frame's
    // origin).
    const bench::ManhattanLayer manhattan(kData, 1.0, 2.0);
    const raytrace::Scene& scene = *manhattan.scene;
    const raytrace::SceneFrame& frame = *manhattan.frame;
    const auto e = manhattan.model.extent();
    raytrace::GridLayer g = manhattan.grid;
    g.nx = g.ny = 256;
    g.x0 = 0.5 * (e.min_x + e.max_x) - 128;
    g.y0 = 0.5 * (e.min_y + e.max_y) - 128;
    const auto t = geo::parse_iso8601("2026-04-27T14:00:00Z");
    const gnss::NavigationSet nav =
        gnss::load_navigation({kData + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"}, t, 0);
    gnss::SkyQuery q;
    q.time = t;
    q.observer = frame.origin_geodetic();
    q.mask_deg = 5;
    std::vector<raytrace::Vec3> scene_sats;
    const geo::EnuFrame enu(frame.origin_geodetic());
    x.truth = enu.origin_ecef();
    for (const auto& s : gnss::compute_sky(nav, q).satellites) {
      x.sats.push_back(*s.apparent_position);
      x.los.push_back(enu.rotate_to_enu((*s.apparent_position - x.truth).normalized()));
      x.systems.push_back(static_cast<char>(s.sat.system));
      x.elevation.push_back(s.look->elevation_rad);
      x.weight.push_back(1.0);
      x.weight_by_elevation.push_back(std::pow(std::sin(s.look->elevation_rad), 2));
      scene_sats.push_back(frame.from_ecef(*s.apparent_position));
      x.epoch.los_enu.push_back(x.los.back());
      x.epoch.systems.push_back(x.systems.back());
      x.epoch.prns.push_back(s.sat.prn);
      x.epoch.elevation_rad.push_back(s.look->elevation_rad);
      x.epoch.range_m.push_back((*s.apparent_position - x.truth).norm());
    }
    x.traced = raytrace::make_fast_engine(scene)->trace_grid(g, scene_sats);
    x.walls = scene.walls();
    const raytrace::GridResult& r = x.traced;
    const std::size_t n = x.sats.size();
    for (std::size_t c = 0; c < g.size(); ++c) {
      if (r.inside[c]) continue;
      for (std::size_t s = 0; s < n; ++s) {
        const auto k = r.at(s, c);
        x.cls.push_back(static_cast<receiver::PathClass>(r.cls[k]));
        x.extra.push_back(r.extra_path_m[k]);
        x.used.push_back(r.cls[k] != raytrace::SignalClass::BLOCKED &&
                         x.elevation[s] >= 10 * geo::kDegToRad);
      }
      ++x.cells;
    }
    return x;
  }();
  return L;
}

double error_of(const Layer& L, std::size_t k) {
  switch (L.cls[k]) {
    case receiver::PathClass::MULTIPATH:
      return L.envelope.error_m(L.extra[k]);
    case receiver::PathClass::NLOS:
      return L.extra[k];
    default:
      return 0.0;
  }
}

void BM_GaussNewtonLayer(benchmark::State& state) {
  const Layer& L = layer();
  const std::size_t n = L.sats.size();
  std::vector<receiver::FixMeasurement> m;
  for (auto _ : state) {
    for (std::size_t c = 0; c < L.cells; ++c) {
      m.clear();
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t k = c * n + s;
        if (L.used[k]) m.push_back({L.sats[s], L.systems[s], error_of(L, k), L.weight[s]});
      }
      benchmark::DoNotOptimize(receiver::solve_fix(L.truth, m, {}));
    }
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * L.cells));
}

// Equal weights (range 0) or unequal ones (range 1: HDOP and PDOP then need the unweighted
// geometry's sums too).
void BM_LinearFixerLayer(benchmark::State& state) {
  const Layer& L = layer();
  const std::vector<double>& weight = state.range(0) ? L.weight_by_elevation : L.weight;
  const std::size_t n = L.sats.size();
  const receiver::LinearFixer fixer(L.los, L.systems, receiver::ClockMode::Estimated);
  for (auto _ : state) {
    const long cells = static_cast<long>(L.cells);
#pragma omp parallel
    {
      std::vector<double> error(n);
#pragma omp for schedule(static)
      for (long c = 0; c < cells; ++c) {
        const std::size_t base = static_cast<std::size_t>(c) * n;
        for (std::size_t s = 0; s < n; ++s) error[s] = error_of(L, base + s);
        benchmark::DoNotOptimize(fixer.solve(&L.used[base], weight.data(), error.data()));
      }
    }
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * L.cells));
  state.counters["threads"] = omp_get_max_threads();
}

void BM_EpochModelPhoneLayer(benchmark::State& state) {
  const Layer& L = layer();
  const receiver::ReceiverModel rx(receiver::resolve_settings(
      "smartphone-l1l5", nullptr, {}, "", [](const std::string& k) { return k; }));
  const predict::EpochModel model(rx, L.epoch);
  const raytrace::GridResult& r = L.traced;
  const long cells = static_cast<long>(r.cells);
  long fixes = 0;
  for (auto _ : state) {
#pragma omp parallel reduction(+ : fixes)
    {
      predict::EpochModel::Scratch scratch;
#pragma omp for schedule(static)
      for (long c = 0; c < cells; ++c) {
        const auto cell = static_cast<std::size_t>(c);
        if (r.inside[cell]) continue;
        const predict::CellRays rays{&r.cls[cell], &r.extra_path_m[cell], &r.wall[cell], r.cells,
                                     &L.walls};
        fixes += model.predict(rays, scratch).fix;
      }
    }
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * L.cells));
  state.counters["fixes"] = static_cast<double>(fixes) / static_cast<double>(state.iterations());
}

}  // namespace

BENCHMARK(BM_EpochModelPhoneLayer)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GaussNewtonLayer)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LinearFixerLayer)
    ->ArgName("unequal_weights")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
