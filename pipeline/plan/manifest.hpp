#pragma once
// Delivery manifests: CSV with a header naming at least
//   id,start_lat,start_lon,dest_lat,dest_lon,departure
// and optionally ka, max_height_m (any column order; other columns are ignored). A row that
// cannot be read becomes a request with `error` set (file, line and problem), so one bad row
// fails that request, not the batch. A bad header fails the whole file (InputError).

#include <optional>
#include <string>
#include <vector>

namespace canyon::planner {

struct Request {
  std::string id;
  long line = 0;
  double start_lat = 0, start_lon = 0, dest_lat = 0, dest_lon = 0;
  std::string departure_utc;  // ISO 8601 Z
  std::optional<double> ka, max_height_m;
  std::string error;  // non-empty: the row is unusable
};

std::vector<Request> read_manifest_csv(const std::string& path);

}  // namespace canyon::planner
