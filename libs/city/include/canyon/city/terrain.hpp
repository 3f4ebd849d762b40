#pragma once
// The ground under the city: a DEM (any GDAL raster, reprojected into the model's CRS and
// converted into the model's vertical reference through a geoid grid), else a surface through
// the buildings' base vertices (a Delaunay TIN, when the sources carry base elevations), else
// flat. Held as a regular grid of ground elevations in the model CRS, sampled bilinearly.
// Immutable after construction: thread-safe.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/city/building.hpp"
#include "canyon/geo/crs.hpp"

namespace canyon::city {

enum class VerticalReference { Orthometric, Ellipsoidal };
VerticalReference vertical_reference_from_string(
    const std::string& name);  // orthometric|ellipsoidal
const char* to_string(VerticalReference r);

struct TerrainOptions {
  std::string dem;  // a GDAL raster of ground elevations; empty: none
  VerticalReference dem_vertical = VerticalReference::Orthometric;
  // The heights of the building sources (city models give heights above sea level).
  VerticalReference model_vertical = VerticalReference::Orthometric;
  std::string geoid = "egm96_15.gtx";  // for converting between the two (PROJ name or path)
  double step_m = 0;                   // resampling step; 0: the DEM's own, at least 0.5 m
  // Flat ground at this elevation (the model's vertical reference) instead of a DEM or the TIN:
  // what KML roofs above mean sea level stand on. Unset: the DEM, else the TIN, else 0.
  std::optional<double> ground_m;
};

enum class GroundSource { Dem, BuildingBases, Flat };
const char* to_string(GroundSource s);  // dem | building-bases | flat

struct GroundPoint {
  double x = 0, y = 0, z = 0;
};

class Terrain {
 public:
  // Flat ground at elevation `z` (no DEM, no base elevations).
  static Terrain flat(double z, std::string description = "");
  // The DEM of `options` over [x0, x1] x [y0, y1] of `crs`. Throws InputError naming the DEM
  // for a file GDAL cannot read, an area it does not cover (with the uncovered extent), nodata
  // holes too large to fill, or a geoid grid PROJ cannot use (naming where it looked). Holes
  // it fills (GDAL's inverse-distance fill) are counted in `filled_cells`.
  static Terrain from_dem(const TerrainOptions& options, const geo::Crs& crs, double x0, double y0,
                          double x1, double y1);
  // A TIN through `points` (CGAL Delaunay; linear inside the hull, the nearest point outside),
  // resampled on a grid of `step_m` over [x0, x1] x [y0, y1].
  static Terrain from_points(const std::vector<GroundPoint>& points, double x0, double y0,
                             double x1, double y1, double step_m);

  GroundSource source() const { return source_; }
  const std::string& description() const { return description_; }
  long filled_cells() const { return filled_; }
  // Ground elevation at (x, y): bilinear between grid nodes, the nearest node beyond the grid.
  double at(double x, double y) const;
  // Lowest and highest ground under a footprint (its vertices and the grid nodes inside it).
  std::pair<double, double> range_over(const Footprint& f) const;
  double min() const { return min_; }
  double max() const { return max_; }
  double step() const { return step_; }
  // The grid (empty for flat ground): node (i, j) at (grid_x0 + i step, grid_y0 + j step).
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double grid_x0() const { return x0_; }
  double grid_y0() const { return y0_; }
  double node(int i, int j) const {
    return z_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
              static_cast<std::size_t>(i)];
  }

 private:
  Terrain() = default;
  void finish_stats();
  GroundSource source_ = GroundSource::Flat;
  std::string description_;
  double x0_ = 0, y0_ = 0, step_ = 1;  // node (i, j) at (x0 + i step, y0 + j step)
  int nx_ = 0, ny_ = 0;
  std::vector<float> z_;  // row j from the south
  double flat_ = 0, min_ = 0, max_ = 0;
  long filled_ = 0;
  friend Terrain terrain_from_grid(GroundSource, std::string, double, double, double, int, int,
                                   std::vector<float>, long);
};

// (Internal to libs/city: the DEM and TIN builders fill a grid.)
Terrain terrain_from_grid(GroundSource source, std::string description, double x0, double y0,
                          double step, int nx, int ny, std::vector<float> z, long filled);

}  // namespace canyon::city
