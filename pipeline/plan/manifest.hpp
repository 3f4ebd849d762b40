#pragma once
// Delivery manifests: CSV with a header naming at least
//   id,start_lat,start_lon,dest_lat,dest_lon,departure
// and optionally ka, max_height_m (any column order; other columns are ignored). `departure` is
// an ISO 8601 instant or a window START/END. A row that
// cannot be read becomes a request with `error` set (file, line and problem), so one bad row
// fails that request, not the batch. A bad header fails the whole file (InputError).

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace canyon::planner {

struct Request {
  std::string id;
  long line = 0;
  std::string where;  // "FILE:LINE" (CSV) or "FILE: feature N" (GeoJSON), for messages
  double start_lat = 0, start_lon = 0, dest_lat = 0, dest_lon = 0;
  std::string departure_utc;  // ISO 8601 Z; with a window, its start
  // A departure window (`departure` = "START/END", ISO 8601 interval): the planner tries every
  // published slot overlapping [START, END) and keeps the best (see departure_window.hpp).
  std::optional<std::string> departure_end_utc;
  std::string departure_window;  // "START/END" as normalised, for reports; empty without one
  std::optional<double> ka, max_height_m;
  std::string error;  // non-empty: the row is unusable
};

// RFC 4180 (canyon/core/csv.hpp): ids with commas, quotes or line breaks in double quotes;
// cells are trimmed; rows whose first cell starts with '#' are comments.
std::vector<Request> read_manifest_csv(const std::string& path);  // read_manifest for CSV

// GeoJSON FeatureCollection (RFC 7946, lon/lat): one feature per request, a LineString (first
// vertex = start, last = destination) or a MultiPoint of two points, properties `id`,
// `departure` and optionally `ka`, `max_height_m`. A bad feature becomes a request with `error`
// ("FILE: feature N (id): problem"); `line` holds the 1-based feature number.
std::vector<Request> read_manifest_geojson(const std::string& path);

// A manifest read in chunks, so a batch of any size plans in bounded memory: CSV is streamed
// row by row; GeoJSON (one JSON document) is parsed once and its features handed out in chunks.
// By extension: .geojson / .json -> GeoJSON, anything else -> CSV. The constructor throws
// InputError for a file that cannot be read at all (missing, bad header, not GeoJSON).
class ManifestReader {
 public:
  explicit ManifestReader(const std::string& path);
  ~ManifestReader();
  ManifestReader(const ManifestReader&) = delete;
  ManifestReader& operator=(const ManifestReader&) = delete;
  // Up to `max` more requests into `out` (cleared first); false when none are left.
  bool next(std::vector<Request>& out, std::size_t max);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole manifest at once (ManifestReader).
std::vector<Request> read_manifest(const std::string& path);

}  // namespace canyon::planner
