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
  // A blocked or NLOS signal whose path over the roof edges the model tracks
  // (receiver.diffraction): its predicted class is `diffracted`.
  bool diffracted = false;
  // The model predicts the receiver tracks the signal: a path at a C/N0 at or above the
  // profile's tracking threshold.
  bool pred_tracked = false;
  double pred_extra_path_m = NAN, pred_error_m = NAN, pred_cn0_dbhz = NAN;
  bool tracked = false;
  double cn0_dbhz = NAN, residual_m = NAN;
};

struct EpochRow {
  double time_s = 0;
  double meas_h_m = NAN, meas_v_m = NAN, pred_h_m = NAN, pred_v_m = NAN;
};

// The predicted classes of satellites.csv and summary.json: the ray tracer's four, and
// `diffracted` for a blocked or NLOS signal whose tracked path is the diffracted one (only with
// --diffraction).
// Every class but `blocked` is a predicted path.
enum class PredictedClass { LOS, MULTIPATH, NLOS, DIFFRACTED, BLOCKED };
inline constexpr PredictedClass kPredictedClasses[] = {
    PredictedClass::LOS, PredictedClass::MULTIPATH, PredictedClass::NLOS,
    PredictedClass::DIFFRACTED, PredictedClass::BLOCKED};

PredictedClass predicted_class(const SatelliteRow& row);

// As satellites.csv and summary.json name it: los | multipath | nlos | diffracted | blocked.
const char* class_name(PredictedClass c);

// Mann-Whitney AUC: the probability that a value of `high` exceeds one of `low` (ties half);
// NaN when either is empty.
double auc(const std::vector<double>& high, const std::vector<double>& low);

// summary.json's comparison: "all" and one block per system letter present.
nlohmann::ordered_json obs_summary(const std::vector<SatelliteRow>& satellites,
                                   const std::vector<EpochRow>& epochs, double window_s);

}  // namespace canyon::validate
