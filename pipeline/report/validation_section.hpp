#pragma once
// The report's validation section (`canyon report --validation DIR`, DIR written by
// `canyon validate`): for each measured column, predicted against measured per site (SVG
// scatter, log axes, coloured by class, the 1:1 line), the ROC curve of the prediction as a
// detector of the worst 30 % of sites, and the agreement table overall and per class as
// summary.json has it; beside them, where the validation has it, the same for the plain
// sky-view proxy (1 - SVF) on the same sites, the measurement's own other columns, and, for
// sessions, what one session per site
// leaves to chance.

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace canyon::report {

struct ValidationColumn {
  std::string measured, prediction;  // err_p95_m, pred_p95_m
  std::vector<std::string> site, cls;
  std::vector<double> predicted_m, measured_m;  // NaN where not predicted / not measured
  nlohmann::ordered_json all;                   // summary.json's agreement objects
  std::vector<std::pair<std::string, nlohmann::ordered_json>> by_class;
  // The sky-view proxy (1 - sky_view_factor) where summary.json has it: its agreement on every
  // site with one and on the prediction's sites, and its values (NaN where none).
  nlohmann::ordered_json proxy_all, proxy_same;
  std::vector<double> proxy;
  // The sites file's own other numeric columns as predictors (summary.json's
  // baselines.measured_columns): column name and its agreement on the prediction's sites.
  std::vector<std::pair<std::string, nlohmann::ordered_json>> own;
  // With sessions (canyon validate --session-s): summary.json's session_ceiling, what a right
  // model would score against one session per site (null otherwise).
  nlohmann::ordered_json ceiling;
};

struct ValidationSection {
  std::string dir;
  nlohmann::ordered_json run;  // summary.json's sites, window, inputs, receiver
  std::vector<ValidationColumn> columns;
  // summary.json's observables: the model's satellites used, C/N0 and elevation against the
  // receiver's, where the sites file has them (null otherwise).
  nlohmann::ordered_json observables;
};

// Reads DIR/sites.csv and DIR/summary.json; throws InputError naming the file (and line).
ValidationSection read_validation(const std::string& dir);

// Writes plots/validation_<column>_{scatter,roc}.svg under `out_dir` and the section's HTML
// into `body`; returns how many plots it wrote.
int write_validation_section(std::ostringstream& body, const ValidationSection& v,
                             const std::string& out_dir);

}  // namespace canyon::report
