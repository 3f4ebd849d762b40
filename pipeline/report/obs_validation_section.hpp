#pragma once
// The report's section for a `canyon validate --obs` directory (satellites.csv, epochs.csv,
// summary.json): each satellite's track on the sky coloured by the predicted class and, beside
// it, by the C/N0 the receiver measured; the measured residual against the predicted
// pseudorange error; predicted against measured C/N0; measured against predicted fix error over
// time; and summary.json's tables (visibility, classes, agreement, by system).

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace canyon::report {

// One row of satellites.csv, as the plots need it.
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

// Writes plots/obs_*.svg under `out_dir` and the section's HTML into `body`; returns how many
// plots it wrote.
int write_obs_validation_section(std::ostringstream& body, const ObsValidationSection& v,
                                 const std::string& out_dir);

}  // namespace canyon::report
