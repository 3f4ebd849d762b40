#pragma once
// `canyon report`: a static HTML report of a store's published slot and, optionally, of a plan
// run on it. One folder (index.html + maps/*.png + plots/*.svg) that opens from disk with no
// server, no network and no JavaScript.

#include <optional>
#include <string>
#include <vector>

#include "canyon/core/reporter.hpp"
#include "canyon/store/slot_choice.hpp"

namespace canyon::report {

struct ReportOptions {
  std::string store_dir;
  std::string plan_dir;        // canyon plan --out (metrics.csv, routes.geojson); empty = none
  std::string validation_dir;  // canyon validate --out (sites.csv, summary.json); empty = none
  std::string job_path;        // empty = the job of the store's latest run, if it is still there
  // The slot (its id or an instant in it); none: the routes' slot, else the first published.
  std::optional<store::SlotChoice> slot;
  std::string out_dir;
  int max_px = 640;  // longer side of the map images
};

struct ReportOutcome {
  std::string index_html;
  std::string slot_id;
  int maps = 0, plots = 0, requests = 0;
  std::vector<std::string> notes;  // parts left out and why (e.g. no job file)
};

// Gathers the data (report_data.hpp), then renders it (report_html.hpp); progress lines go to
// `reporter`. Throws std::runtime_error (or InputError) naming the file at fault.
ReportOutcome write_report(const ReportOptions& options, Reporter& reporter);

}  // namespace canyon::report
