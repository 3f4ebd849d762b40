#pragma once
// Integrity of a recorded epoch (`canyon validate --obs --error-model`): the weighted
// least-squares fix from the recorded pseudoranges with the error model's weights (1/sigma^2 of
// each signal's bin: its predicted class, elevation and predicted C/N0) and that fix's
// horizontal protection level (receiver/protection_level.hpp), so the measured error can be
// held against the HPL epoch by epoch (a Stanford diagram).
//
// A tracked signal the model predicts no path for (blocked, or diffracted) is bounded as NLOS:
// the receiver uses it, and a path the model does not see is what an NLOS bound is for.

#include <map>
#include <string>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/error_model.hpp"
#include "canyon/receiver/protection_level.hpp"
#include "canyon/receiver/receiver_model.hpp"
#include "obs_residuals.hpp"

namespace canyon::validate {

// What the prediction says of a satellite at the epoch.
struct PredictedSignal {
  receiver::ErrorClass cls = receiver::ErrorClass::Nlos;
  double cn0_dbhz = 0;  // predicted C/N0 (NaN: none)
};

struct EpochIntegrity {
  bool fix = false;
  int signals = 0;
  double h_error_m = 0;  // the fix's horizontal error against the truth
  receiver::ProtectionLevel pl;
};

EpochIntegrity epoch_integrity(const EpochResiduals& r,
                               const std::map<std::string, PredictedSignal>& predicted,
                               const geo::Ecef& truth, const receiver::ErrorModel& model,
                               const receiver::IntegrityBudget& budget,
                               const receiver::ReceiverModel& receiver);

}  // namespace canyon::validate
