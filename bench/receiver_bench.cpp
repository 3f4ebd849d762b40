// Per-cell cost of the error model + fix for ~30 satellites: envelope lookups, then either the
// iterated Gauss-Newton fix (baseline, solve_fix) or the linear fixer the map stage uses; and
// the ARAIM-style protection level of the same cells (what a map with [integrity] adds per
// cell and epoch when no neighbouring cell had the same signals), against the linear fixer of
// the same run.
// Run: build/release/canyon_receiver_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "canyon/geo/local_frame.hpp"
#include "canyon/receiver/linear_fixer.hpp"
#include "canyon/receiver/protection_level.hpp"

using namespace canyon;
using namespace canyon::receiver;

namespace {

struct Cells {
  geo::Ecef truth;
  std::vector<FixMeasurement> sats;  // 30 satellites, 4 constellations
  std::vector<Eigen::Vector3d> los;
  std::vector<int> systems;
  // 1024 cells: per cell which satellites are received and their extra path.
  std::vector<std::vector<std::uint8_t>> used;
  std::vector<std::vector<double>> extra;
  MultipathEnvelope envelope{ReceiverConfig{}};
};

const Cells& cells() {
  static Cells c = [] {
    Cells x;
    const geo::Geodetic g = geo::Geodetic::from_degrees(40.7736, -73.9566, 30);
    const geo::EnuFrame frame(g);
    x.truth = geo::to_ecef(g);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> az(0, 2 * geo::kPi), el(0.1, 1.5), extra(0, 120);
    const int keys[] = {'G', 'R', 'E', 'C'};
    for (int i = 0; i < 30; ++i) {
      const double a = az(rng), e = el(rng);
      const Eigen::Vector3d u(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
      x.sats.push_back({frame.to_ecef(2.02e7 * u), keys[i % 4], 0, 1});
      x.los.push_back(u);
      x.systems.push_back(keys[i % 4]);
    }
    for (int k = 0; k < 1024; ++k) {
      std::vector<std::uint8_t> u(30);
      std::vector<double> d(30);
      for (int i = 0; i < 30; ++i) {
        u[static_cast<std::size_t>(i)] = rng() % 4 != 0;  // ~75 % received, as in a street
        d[static_cast<std::size_t>(i)] = rng() % 3 == 0 ? extra(rng) : 0.0;
      }
      x.used.push_back(u);
      x.extra.push_back(d);
    }
    return x;
  }();
  return c;
}

void BM_GaussNewtonFix(benchmark::State& state) {
  const Cells& c = cells();
  std::size_t k = 0;
  std::vector<FixMeasurement> m;
  for (auto _ : state) {
    const auto& used = c.used[k % c.used.size()];
    const auto& extra = c.extra[k % c.extra.size()];
    m.clear();
    for (std::size_t i = 0; i < 30; ++i) {
      if (!used[i]) continue;
      FixMeasurement x = c.sats[i];
      x.error_m = c.envelope.error_m(extra[i]);
      m.push_back(x);
    }
    benchmark::DoNotOptimize(solve_fix(c.truth, m, {}));
    ++k;
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations()));
}

void BM_LinearFixer(benchmark::State& state) {
  const Cells& c = cells();
  static const LinearFixer fixer(c.los, c.systems, ClockMode::Estimated);
  const std::vector<double> weight(30, 1.0);
  std::vector<double> error(30);
  std::size_t k = static_cast<std::size_t>(state.thread_index()) * 7;
  for (auto _ : state) {
    const auto& used = c.used[k % c.used.size()];
    const auto& extra = c.extra[k % c.extra.size()];
    for (std::size_t i = 0; i < 30; ++i) error[i] = c.envelope.error_m(extra[i]);
    benchmark::DoNotOptimize(fixer.solve(used.data(), weight.data(), error.data()));
    ++k;
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations()));
}

void BM_ProtectionLevel(benchmark::State& state) {
  const Cells& c = cells();
  const IntegrityBudget budget;
  std::vector<IntegritySignal> signals;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& used = c.used[k % c.used.size()];
    const auto& extra = c.extra[k % c.extra.size()];
    signals.clear();
    for (std::size_t i = 0; i < 30; ++i) {
      if (!used[i]) continue;
      const Eigen::Vector3d& u = c.los[i];
      // A multipath-sized sigma and bias where the signal has an extra path.
      const bool reflected = extra[i] > 0;
      signals.push_back({std::atan2(u.x(), u.y()), std::asin(u.z()), c.systems[i],
                         reflected ? 6.0 : 1.5, reflected ? 2.0 : 0.3});
    }
    benchmark::DoNotOptimize(horizontal_protection_level(signals, budget));
    ++k;
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_GaussNewtonFix)->Threads(1)->UseRealTime();
BENCHMARK(BM_LinearFixer)->Threads(1)->UseRealTime();
BENCHMARK(BM_LinearFixer)->Threads(2)->UseRealTime();
BENCHMARK(BM_ProtectionLevel)->Threads(1)->UseRealTime();
BENCHMARK_MAIN();
