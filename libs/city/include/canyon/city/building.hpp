#pragma once
// LoD1 building model: a footprint polygon (with holes) extruded between a base and a top
// elevation, in the job's metric CRS (x = easting, y = northing, metres; z = elevation, metres).

#include <string>
#include <vector>

#include "canyon/geo/crs.hpp"

namespace canyon::city {

using Point2 = geo::XY;
// A closed ring without the repeated closing vertex. Outer rings are counter-clockwise, holes
// clockwise (normalised on load), so each edge's outward normal is its right-hand side rotated:
// for edge a->b, outward normal = (b - a) rotated by -90 degrees.
using Ring = std::vector<Point2>;

struct Footprint {
  Ring outer;
  std::vector<Ring> holes;
};

struct Building {
  std::string id;     // feature id from the source (attribute or FID), unique per model
  std::string layer;  // source layer name
  std::string file;   // source file
  long feature = -1;  // OGR feature id in its layer
  Footprint footprint;
  double base_m = 0;  // elevation of the bottom face
  double top_m = 0;   // elevation of the flat roof
};

}  // namespace canyon::city
