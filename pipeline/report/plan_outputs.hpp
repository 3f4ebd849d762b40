#pragma once
// Reading back what `canyon plan` wrote (metrics.csv, routes.geojson), typed, for the report.

#include <map>
#include <string>
#include <vector>

namespace canyon::report {

// One row of metrics.csv (a request x planner x height); NaN where the cell is empty.
struct MetricsRow {
  std::string id, planner, status, reason;
  double height_m = 0, distance_m = 0, horizontal_m = 0, mean_error_m = 0, max_error_m = 0;
  double mean_cp = 0, p_h = 0;
  bool chosen = false;
  long expanded = 0;
};

struct PlannedRoute {
  std::string id, planner, slot;
  double height_m = 0;
  std::vector<double> lon, lat, h;  // the 3D LineString: climb, cruise, descent
};

// Throws InputError naming the file and line (a missing column, a bad number, a row with
// another field count than the header).
std::vector<MetricsRow> read_metrics_csv(const std::string& path);

// A small CSV of the plan (comparison.csv, paired.csv, ka_sweep.csv) as rows of column ->
// text; empty when the file does not exist (a plan of an older canyon). Throws InputError for
// a row with another field count than the header.
using CsvRows = std::vector<std::map<std::string, std::string>>;
CsvRows read_csv_rows(const std::string& path);
std::vector<PlannedRoute> read_routes_geojson(const std::string& path);

}  // namespace canyon::report
