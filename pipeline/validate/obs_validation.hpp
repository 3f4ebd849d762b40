#pragma once
// `canyon validate --obs`: the model against a real receiver's recording, satellite by
// satellite and epoch by epoch. For every epoch of a RINEX observation file with a truth
// position (a static antenna, or a moving receiver's truth interpolated to the epoch):
//   - the probe's prediction at the truth and the epoch's time (ray classes, extra path,
//     pseudorange error, C/N0, the model's fix), and
//   - what the receiver recorded: which satellites it tracked, their C/N0, each pseudorange's
//     measured error (obs_residuals.hpp), and canyon's own least-squares fix from the recorded
//     pseudoranges (the profile's mask, systems, tracking threshold and weights).
// Outputs (each written beside and renamed into place):
//   DIR/satellites.csv  one row per epoch and satellite above the mask, tracked or not
//   DIR/epochs.csv      one row per epoch: measured and predicted fix errors
//   DIR/summary.json    visibility, C/N0, residuals, extra delay and fix errors, by system

#include <optional>
#include <string>
#include <vector>

#include "canyon/core/reporter.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/receiver/error_model.hpp"
#include "canyon/receiver/protection_level.hpp"
#include "obs_residuals.hpp"
#include "point_probe.hpp"

namespace canyon::validate {

enum class TruthVertical { Ellipsoidal, Orthometric };

struct ObsValidationOptions {
  std::string obs;
  std::string truth_csv;            // a moving receiver's truth; or
  std::optional<geo::Geodetic> at;  // a static antenna (height as `truth_vertical` says)
  TruthVertical truth_vertical = TruthVertical::Ellipsoidal;
  probe::ProbeRequest probe;  // buildings, load, navigation, receiver, snap, engine
  std::string receiver_profile;
  std::optional<geo::GpsTime> from, to;
  double step_s = 0;  // 0: every epoch; else at most one epoch per this many seconds
  ResidualOptions residuals;
  double window_s = 10;  // the per-window error comparison
  double max_truth_gap_s = 5;
  std::string out;
  // Integrity (--error-model): each epoch's fix with the model's weights and its horizontal
  // protection level (epochs.csv int_h_error_m, hpl_m; summary.json "integrity").
  std::optional<receiver::ErrorModel> error_model;
  std::string error_model_path;
  receiver::IntegrityBudget budget;
  double alert_limit_m = 50;
};

struct ObsValidationOutcome {
  long epochs_read = 0, epochs_used = 0, epochs_no_truth = 0, epochs_outside_window = 0;
  long rows = 0, tracked = 0;
  long no_orbit = 0;         // observed satellite-epochs without an orbit (skipped)
  bool interrupted = false;  // the reporter asked to stop: nothing was written
};

// Throws InputError for bad inputs, std::runtime_error for outputs it cannot write.
ObsValidationOutcome run_obs_validation(const ObsValidationOptions& options, Reporter& reporter);

}  // namespace canyon::validate
