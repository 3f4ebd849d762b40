#pragma once
// Geoid undulation N (ellipsoidal height of the geoid, h = H + N) from a geoid grid through
// PROJ: a grid PROJ finds by name (Debian's proj-data ships egm96_15.gtx) or a grid file by path.
// Serialised internally: safe to call from several threads, not fast (convert grids once).

#include <memory>
#include <mutex>
#include <string>

class OGRCoordinateTransformation;

namespace canyon::geo {

class Geoid {
 public:
  // Throws std::runtime_error naming the grid and where PROJ looked for it when PROJ cannot
  // use it.
  explicit Geoid(const std::string& grid);
  ~Geoid();

  const std::string& grid() const { return grid_; }
  // N at (lon, lat) in degrees. Throws std::runtime_error outside the grid.
  double undulation(double lon_deg, double lat_deg) const;

 private:
  std::string grid_;
  std::unique_ptr<OGRCoordinateTransformation> to_orthometric_;
  mutable std::mutex mutex_;
};

// PROJ's grid search paths, joined with ", " (for messages).
std::string proj_search_paths();

}  // namespace canyon::geo
