#pragma once
// Reading a `canyon validate --obs` folder back (summary.json, satellites.csv, epochs.csv): what
// the report plots and what `canyon errormodel fit` fits.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace canyon::validate {

// One row of satellites.csv.
struct ObsSatelliteRow {
  double t_s = 0;  // seconds since the first epoch of the file
  std::string sat, signal, cls;
  double az_deg = 0, el_deg = 0, pred_error_m = 0, pred_cn0_dbhz = 0;
  bool tracked = false;
  double cn0_dbhz = 0, residual_m = 0;  // NaN where not measured
};

// One row of epochs.csv.
struct ObsEpochRow {
  double t_s = 0;
  double meas_h_m = 0, meas_v_m = 0, pred_h_m = 0, pred_v_m = 0;  // NaN: no fix
  // With --error-model: the integrity fix's horizontal error and its HPL (NaN: none).
  double int_h_m = NAN, hpl_m = NAN;
};

struct ObsValidationSection {
  std::string dir;
  nlohmann::ordered_json summary;
  std::string first_epoch;  // time_gpst of the first row
  double mask_deg = 0;
  std::vector<ObsSatelliteRow> satellites;
  std::vector<ObsEpochRow> epochs;
};

// True when DIR/summary.json is a `validate --obs` summary (it has "observations").
bool is_obs_validation_dir(const std::string& dir);

// Reads DIR/summary.json, satellites.csv and epochs.csv; throws InputError naming the file and
// line (a missing column, a field that is not a number, a time that is not ISO 8601).
ObsValidationSection read_obs_validation(const std::string& dir);

}  // namespace canyon::validate
