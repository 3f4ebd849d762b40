// What the physical receiver costs: building the ReceiverModel (envelopes per signal, and per
// reflection loss for the Fresnel model) for the paper's receiver and for smartphone-l1l5, and
// the per-cell prediction (libs/predict EpochModel::predict) of 30 satellites with a third of
// them reflected, with the fixed 6 dB reflection (baseline) and with per-wall Fresnel losses,
// C/N0 weights and the tracking threshold (the smartphone-l1l5 profile). Same rays, same
// process. Run: build/release/canyon_receiver_model_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "canyon/predict/epoch_model.hpp"
#include "canyon/receiver/receiver_model.hpp"

using namespace canyon;

namespace {

struct Rays {
  predict::EpochSatellites sats;
  std::vector<raytrace::Wall> walls;
  // 1024 cells x 30 satellites, the tracer's layout [sat * cells + cell].
  std::vector<raytrace::SignalClass> cls;
  std::vector<float> extra;
  std::vector<std::int32_t> wall;
  static constexpr std::size_t kCells = 1024;
};

const Rays& rays() {
  static Rays r = [] {
    Rays x;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> az(0, 2 * M_PI), el(0.1, 1.5), extra(0, 120),
        dir(0, 2 * M_PI);
    const int keys[] = {'G', 'R', 'E', 'C', 'J'};
    for (int i = 0; i < 30; ++i) {
      const double a = az(rng), e = el(rng);
      x.sats.los_enu.emplace_back(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e),
                                  std::sin(e));
      x.sats.systems.push_back(keys[i % 5]);
      x.sats.prns.push_back(20 + i);
      x.sats.elevation_rad.push_back(e);
      x.sats.range_m.push_back(2.2e7);
    }
    for (int w = 0; w < 64; ++w) {
      raytrace::Wall wall;
      const double t = dir(rng);
      wall.normal = {std::cos(t), std::sin(t)};
      x.walls.push_back(wall);
    }
    for (std::size_t s = 0; s < 30; ++s)
      for (std::size_t c = 0; c < Rays::kCells; ++c) {
        const int k = static_cast<int>(rng() % 6);
        const auto cls = k < 3   ? raytrace::SignalClass::LOS
                         : k < 4 ? raytrace::SignalClass::MULTIPATH
                         : k < 5 ? raytrace::SignalClass::NLOS
                                 : raytrace::SignalClass::BLOCKED;
        x.cls.push_back(cls);
        const bool refl =
            cls == raytrace::SignalClass::MULTIPATH || cls == raytrace::SignalClass::NLOS;
        x.extra.push_back(refl ? static_cast<float>(extra(rng)) : NAN);
        x.wall.push_back(refl ? static_cast<std::int32_t>(rng() % 64) : -1);
      }
    return x;
  }();
  return r;
}

receiver::ReceiverSettings profile(const char* name) {
  return receiver::find_profile(receiver::builtin_profiles(), name).settings;
}

void BM_BuildReceiverModel(benchmark::State& state, const char* name) {
  const receiver::ReceiverSettings s = profile(name);
  for (auto _ : state) {
    const receiver::ReceiverModel m(s);
    benchmark::DoNotOptimize(&m);
  }
}

void BM_PredictCells(benchmark::State& state, const char* name) {
  const Rays& r = rays();
  const receiver::ReceiverModel rx(profile(name));
  const predict::EpochModel model(rx, r.sats);
  predict::EpochModel::Scratch scratch;
  for (auto _ : state) {
    double sum = 0;
    for (std::size_t c = 0; c < Rays::kCells; ++c) {
      const predict::CellRays cell{&r.cls[c], &r.extra[c], &r.wall[c], Rays::kCells, &r.walls};
      sum += model.predict(cell, scratch).error_h_m;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(Rays::kCells));
}

}  // namespace

BENCHMARK_CAPTURE(BM_BuildReceiverModel, paper, "paper")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildReceiverModel, smartphone_l1l5, "smartphone-l1l5")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PredictCells, paper_fixed_6db, "paper")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PredictCells, smartphone_l1l5_fresnel, "smartphone-l1l5")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
