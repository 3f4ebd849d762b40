#pragma once
// The sites of a validation (`canyon validate --sites`): CSV with `site_id,lat,lon` (WGS 84)
// required, `height_agl_m` (default 1.5) and `class` optional, `from` and `to` optional (the
// site's own window, ISO 8601 with a scale; both or neither on a row), and any other columns
// (measured errors such as err_p50_m, err_p95_m) carried through to the outputs as text
// (`from` and `to` are carried too).

#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/time.hpp"

namespace canyon::validate {

struct Site {
  std::string id, cls;
  double lat = 0, lon = 0, height_agl_m = 1.5;
  long line = 0;
  std::optional<geo::GpsTime> from, to;  // the site's own window, if the file gives one
  std::vector<std::string> carried;      // the carried columns' values, in file order
};

struct Sites {
  std::string path;
  std::vector<std::string> carried_columns;  // names, in file order
  std::vector<Site> sites;
};

// Throws InputError naming the file, line and column: a missing required column, a bad or
// out-of-range number, an empty or duplicate site id, a window with one end, a bad time or its
// end before its start, no sites.
Sites read_sites(const std::string& path);

}  // namespace canyon::validate
