#pragma once
// The statistics of `canyon validate --obs` (summary.json), from its rows: each a satellite at
// an epoch (satellites.csv) or an epoch (epochs.csv).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "canyon/raytrace/scene.hpp"

namespace canyon::validate {

struct SatelliteRow {
  double time_s = 0;  // GPST seconds (for windows)
  char system = 'G';
  raytrace::SignalClass cls = raytrace::SignalClass::BLOCKED;  // predicted
  double pred_extra_path_m = NAN, pred_error_m = NAN, pred_cn0_dbhz = NAN;
  bool tracked = false;
  double cn0_dbhz = NAN, residual_m = NAN;
};

struct EpochRow {
  double time_s = 0;
  double meas_h_m = NAN, meas_v_m = NAN, pred_h_m = NAN, pred_v_m = NAN;
};

// The class as satellites.csv and summary.json name it: los | multipath | nlos | blocked.
const char* class_name(raytrace::SignalClass c);

// Mann-Whitney AUC: the probability that a value of `high` exceeds one of `low` (ties half);
// NaN when either is empty.
double auc(const std::vector<double>& high, const std::vector<double>& low);

// summary.json's comparison: "all" and one block per system letter present.
nlohmann::ordered_json obs_summary(const std::vector<SatelliteRow>& satellites,
                                   const std::vector<EpochRow>& epochs, double window_s);

}  // namespace canyon::validate
