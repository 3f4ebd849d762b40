#pragma once
// OGR geometry -> LoD1 footprints (private to libs/city).

#include <ogr_geometry.h>

#include <string>
#include <vector>

#include "canyon/city/building.hpp"

namespace canyon::city::detail {

struct Extracted {
  std::vector<Footprint> parts;
  bool has_z = false;
  double min_z = 0, max_z = 0;
  std::vector<std::string> repairs;  // what was changed, for the warning
  std::string rejection;             // non-empty when nothing usable was found
};

// Accepts Polygon, MultiPolygon, and 3D PolyhedralSurface / TIN / MultiSurface solids (the
// footprint is the union of the lowest horizontal faces, or of all non-vertical faces).
// Invalid geometry is repaired with GEOS (MakeValid); duplicate vertices removed; rings
// oriented (outer counter-clockwise, holes clockwise).
Extracted extract_footprints(const OGRGeometry& geometry);

bool is_polygonal(OGRwkbGeometryType type);

}  // namespace canyon::city::detail
