#pragma once
// Reading back what `canyon plan` wrote (metrics.csv, routes.geojson), for the report.

#include <map>
#include <string>
#include <vector>

namespace canyon::report {

// metrics.csv: one row per request x planner x height, cells by column name, as written.
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::map<std::string, std::string>> rows;
};

struct PlannedRoute {
  std::string id, planner, slot;
  double height_m = 0;
  std::vector<double> lon, lat, h;  // the 3D LineString: climb, cruise, descent
};

// Throws std::runtime_error naming the file and line.
MetricsTable read_metrics_csv(const std::string& path);
std::vector<PlannedRoute> read_routes_geojson(const std::string& path);

// One CSV record (RFC 4180 quoting: "a ""b"", c" is one cell).
std::vector<std::string> parse_csv_record(const std::string& line);

}  // namespace canyon::report
