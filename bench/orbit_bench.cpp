// Cost of the orbit models and sky geometry, per call. The baseline is BM_KeplerGps (one GPS
// broadcast evaluation); docs/benchmarks.md reports the others as ratios to it from one run.
// Run: build/release/canyon_bench
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/signal_geometry.hpp"
#include "canyon/gnss/sky.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

const std::string kBrdm =
    std::string(CANYON_SHARED_DATASETS) + "/gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz";

const RinexNavFile& records() {
  static const RinexNavFile f = read_rinex_nav(kBrdm);
  return f;
}

// The first healthy record of a system (optionally matching a predicate).
template <typename Pred>
const Ephemeris& first(Pred pred) {
  for (const auto& r : records().records) {
    if (is_healthy(r) && pred(r)) return r;
  }
  throw std::runtime_error("no record");
}

void run_at_offset(benchmark::State& state, const Ephemeris& e, double offset_s) {
  const geo::GpsTime t = reference_epoch(e) + offset_s;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(e, t));
}

void BM_KeplerGps(benchmark::State& state) {
  run_at_offset(
      state, first([](const Ephemeris& e) { return satellite_of(e).system == System::GPS; }), 1800);
}
void BM_KeplerBeidouGeo(benchmark::State& state) {
  run_at_offset(state, first([](const Ephemeris& e) { return is_beidou_geo(satellite_of(e)); }),
                1800);
}
// GLONASS: RK4 integration over 15 min (the mean distance to the nearest record).
void BM_GlonassRk4_15min(benchmark::State& state) {
  run_at_offset(state,
                first([](const Ephemeris& e) { return satellite_of(e).system == System::GLONASS; }),
                900);
}
void BM_SignalPathGps(benchmark::State& state) {
  const Ephemeris& e =
      first([](const Ephemeris& x) { return satellite_of(x).system == System::GPS; });
  const geo::Ecef rx = geo::to_ecef(geo::Geodetic::from_degrees(40.7736, -73.9566, 30));
  const OrbitFunction orbit = [&e](geo::GpsTime t) { return evaluate(e, t); };
  const geo::GpsTime t = reference_epoch(e) + 1800;
  for (auto _ : state) benchmark::DoNotOptimize(signal_path(orbit, rx, t));
}
// Whole sky (all ~150 satellites of the mixed file: selection + evaluation + light time).
void BM_ComputeSkyAllSystems(benchmark::State& state) {
  static NavigationSet nav = [] {
    NavigationSet n;
    n.add(records().records, kBrdm);
    n.finalize();
    return n;
  }();
  SkyQuery q;
  q.time = geo::parse_iso8601("2026-04-27T14:00:00Z");
  q.observer = geo::Geodetic::from_degrees(40.7736, -73.9566, 30);
  q.mask_deg = 10;
  q.explain_unavailable = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(compute_sky(nav, q));
}

}  // namespace

BENCHMARK(BM_KeplerGps);
BENCHMARK(BM_KeplerBeidouGeo);
BENCHMARK(BM_GlonassRk4_15min);
BENCHMARK(BM_SignalPathGps);
BENCHMARK(BM_ComputeSkyAllSystems)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ComputeSkyAllSystems)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
