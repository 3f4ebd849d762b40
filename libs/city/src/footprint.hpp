#pragma once
// OGR geometry -> LoD1 footprints (private to libs/city).

#include <ogr_geometry.h>

#include <array>
#include <string>
#include <vector>

#include "canyon/city/building.hpp"
#include "solid_columns.hpp"

namespace canyon::city::detail {

struct Extracted {
  std::vector<Footprint> parts;
  bool has_z = false;
  double min_z = 0, max_z = 0;
  std::vector<std::string> repairs;  // what was changed, for the warning
  std::string rejection;             // non-empty when nothing usable was found
  // A footprint (Polygon, or MultiPolygon of horizontal parts), not a solid: its Z is the
  // ground along its outline (a range is the slope, not a height).
  bool planar = false;
  // A 3D footprint's outline vertices with their own Z (ground points); empty otherwise.
  std::vector<std::array<double, 3>> ground_vertices;
  // A solid that is not one prism (LoD2: a bridge, a building with roof shapes): its column
  // decomposition, instead of `parts`.
  std::vector<SolidColumn> columns;
  long odd_columns = 0;
  // ... and the solid's faces as given (outer rings, 3D): the reference engine traces these.
  std::vector<std::vector<std::array<double, 3>>> faces;
};

struct ExtractOptions {
  double solid_step_m = 1.0;  // column decomposition of non-prism solids
  double solid_dz_m = 0.25;
};

// Accepts Polygon, MultiPolygon (horizontal parts), and 3D PolyhedralSurface / TIN /
// MultiSurface / MultiPolygon-of-faces solids. A solid whose faces are all vertical or at its
// lowest or highest level is one prism (the footprint is the union of its lowest horizontal
// faces); any other solid is decomposed into columns (solid_columns.hpp). Invalid geometry is
// repaired with GEOS (MakeValid); duplicate vertices removed; rings oriented (outer
// counter-clockwise, holes clockwise).
Extracted extract_footprints(const OGRGeometry& geometry, const ExtractOptions& options = {});

bool is_polygonal(OGRwkbGeometryType type);

}  // namespace canyon::city::detail
