#pragma once
// The integrity bands of a map unit ([integrity] in the job): at every cell and epoch with a
// fix, the ARAIM-style horizontal protection level (receiver/protection_level.hpp) of the
// satellites the fix used, each bounded by the error model's bin of its predicted class,
// elevation and predicted C/N0 (what `canyon probe --error-model` computes for one point);
// per cell over the slot: the 95th percentile and the largest HPL over the epochs that have one,
// and the availability, the share of ALL the slot's epochs whose HPL exists and is within the
// alert limit (an epoch without a fix or without a protection level is unavailable).
//
// Neighbouring cells often see the same satellites in the same classes and bins: an epoch's
// protection levels are remembered per thread by that signal set (exact: the same inputs give
// the same HPL), which is what keeps the bands affordable (docs/benchmarks.md).

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "canyon/core/top_values.hpp"
#include "canyon/predict/epoch_model.hpp"
#include "canyon/raytrace/scene.hpp"
#include "canyon/receiver/error_model.hpp"
#include "job_file.hpp"

namespace canyon::map {

// One epoch's satellites as the protection level needs them (from the area's centre, as the
// epoch's model sees them).
struct IntegritySky {
  std::vector<double> az_rad, el_rad;
  std::vector<int> systems;
};

class LayerIntegrity {
 public:
  // `rule`: how hpl_p95_m reads the epochs (the job's TimeWindow::quantile_rule).
  LayerIntegrity(const receiver::ErrorModel& model, const job::Integrity& settings,
                 std::size_t cells, std::size_t epochs, QuantileRule rule);

  // Per-thread working storage of one epoch: the signal set's key, its signals, and the
  // epoch's remembered protection levels.
  struct Scratch {
    std::string key;
    std::vector<receiver::IntegritySignal> signals;
    std::unordered_map<std::string, float> known;  // NaN: no protection level
    long computed = 0, reused = 0;
  };

  // One epoch of one cell: the rays' classes (satellite s at cls[s * stride]), each
  // satellite's outcome (used, predicted C/N0), and whether the cell had a fix. Calls for
  // distinct cells may run concurrently.
  void add(std::size_t cell, const IntegritySky& sky, const raytrace::SignalClass* cls,
           std::size_t stride, const predict::SatelliteOutcome* outcomes, bool fix,
           Scratch& scratch);

  // The cell's bands over the slot (NaN-free: kNoData where no epoch had a level).
  struct Bands {
    float hpl_p95_m, hpl_max_m, availability;
  };
  Bands bands(std::size_t cell, std::vector<float>& sorted, float nodata) const;

 private:
  const receiver::ErrorModel& model_;
  receiver::IntegrityBudget budget_;
  double alert_limit_m_;
  std::size_t epochs_;
  TopValues hpl_;
  std::vector<float> max_;
  std::vector<std::uint16_t> within_;
};

}  // namespace canyon::map
