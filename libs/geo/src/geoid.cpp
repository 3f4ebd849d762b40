#include "canyon/geo/geoid.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <ogr_spatialref.h>
#include <ogr_srs_api.h>

#include <stdexcept>

namespace canyon::geo {

std::string proj_search_paths() {
  std::string out;
  char** paths = OSRGetPROJSearchPaths();
  for (char** p = paths; p && *p; ++p) out += (out.empty() ? "" : ", ") + std::string(*p);
  CSLDestroy(paths);
  return out.empty() ? "(none)" : out;
}

Geoid::Geoid(const std::string& grid) : grid_(grid) {
  // Ellipsoidal WGS 84 heights to heights above the grid's geoid: PROJ's vgridshift, as
  // `cct +proj=vgridshift +grids=GRID` (both CRSs with vertical units, or PROJ ignores the grid).
  OGRSpatialReference ellipsoidal, orthometric;
  const std::string base = "+proj=longlat +datum=WGS84 +vunits=m +no_defs +type=crs";
  const std::string with_grid =
      "+proj=longlat +datum=WGS84 +geoidgrids=" + grid + " +vunits=m +no_defs +type=crs";
  if (ellipsoidal.importFromProj4(base.c_str()) != OGRERR_NONE ||
      orthometric.importFromProj4(with_grid.c_str()) != OGRERR_NONE)
    throw std::runtime_error("geoid grid '" + grid + "': not a valid PROJ grid name or path");
  ellipsoidal.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  orthometric.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  CPLPushErrorHandler(CPLQuietErrorHandler);
  to_orthometric_.reset(OGRCreateCoordinateTransformation(&ellipsoidal, &orthometric));
  CPLPopErrorHandler();
  const auto missing = [&] {
    return std::runtime_error("geoid grid '" + grid +
                              "' not found or not usable by PROJ (looked in " +
                              proj_search_paths() + "; give a grid file by path)");
  };
  if (!to_orthometric_) throw missing();
  // PROJ opens the grid on first use: try one point now, so a missing grid fails here.
  double x = 0, y = 0, z = 0;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const bool ok = to_orthometric_->Transform(1, &x, &y, &z) != 0;
  CPLPopErrorHandler();
  if (!ok) throw missing();
}

Geoid::~Geoid() = default;

double Geoid::undulation(double lon, double lat) const {
  std::lock_guard<std::mutex> lock(mutex_);
  double x = lon, y = lat, z = 0;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const bool ok = to_orthometric_->Transform(1, &x, &y, &z) != 0;
  CPLPopErrorHandler();
  if (!ok) {
    throw std::runtime_error("geoid grid '" + grid_ + "' has no value at lon " +
                             std::to_string(lon) + ", lat " + std::to_string(lat));
  }
  return -z;  // H = h - N with h = 0
}

}  // namespace canyon::geo
