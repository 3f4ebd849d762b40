#pragma once
// The outputs of `canyon validate`, whichever way the predictions were made (the probe over a
// window, or a map store's bands): DIR/sites.csv (one row per site: the predictions, then the
// carried columns, then the status) and DIR/summary.json (per measured column the agreement
// with its prediction, overall and per class, and the run's inputs), each written beside and
// renamed into place.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sites_csv.hpp"

namespace canyon::validate {

// What is predicted at one site. NaN: not predicted (no fix ever, outside the model, or a
// quantity the source does not hold, e.g. a store has no per-epoch satellite counts).
struct SiteSummary {
  std::string status = "ok";  // ok | nofix (no fix at any epoch) | outside | inside-building
  std::string detail;         // why, when not ok
  double snapped_m = 0;
  double p50_m = NAN, p95_m = NAN, mean_m = NAN, nofix_frac = NAN;
  double n_used_mean = NAN, n_nlos_used_mean = NAN, cn0_mean_dbhz = NAN;
  double elevation_mean_deg = NAN;  // of the satellites used, over the epochs with a fix
  // The site's sky-view factor in the city model (NaN where the source has no model: a store).
  double sky_view_factor = NAN;  // with several points (position uncertainty): their mean
  long points = 0;               // receiver points the statistics are over (0: not predicted)
  // With sessions (validation.hpp's session_s): each session's p50 and p95, whose means are
  // p50_m and p95_m; empty otherwise.
  std::vector<double> session_p50_m, session_p95_m;
};

// `run` holds the summary's sites/window/inputs/receiver objects (written first, in that
// order); the comparison is added as "measured", and as "baselines" the same comparison of
// other predictors, each on every site with a value and on the sites the prediction has: the
// plain geometric proxy 1 - SVF where the sites have a sky-view factor ("sky_view"), and the
// sites file's own other numeric columns ("measured_columns": what the measurement itself saw);
// and as "observables" the predicted satellites used, C/N0 and elevation against the sites
// file's used_sat_mean, cn0_mean_dbhz and elev_mean_deg where it has them (does the model see
// the sky the receiver saw?).
// Throws std::runtime_error naming a file it cannot write. Returns how many sites were predicted
// (status ok or nofix).
std::size_t write_validation_outputs(const std::string& out_dir, const Sites& sites,
                                     const std::vector<SiteSummary>& rows,
                                     nlohmann::ordered_json run);

}  // namespace canyon::validate
