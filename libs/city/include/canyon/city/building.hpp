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

// Whether (x, y) is inside the ring (even-odd crossing rule; a point on an edge may go either
// way) and inside the footprint (its outer ring, none of its holes).
bool ring_contains(const Ring& ring, double x, double y);
bool footprint_contains(const Footprint& footprint, double x, double y);

struct Building {
  std::string id;     // feature id from the source (attribute or FID), unique per model
  std::string layer;  // source layer name
  std::string file;   // source file
  long feature = -1;  // OGR feature id in its layer
  Footprint footprint;
  double base_m = 0;    // elevation of the bottom face
  double top_m = 0;     // elevation of the flat roof
  double ground_m = 0;  // lowest ground under the footprint (the terrain's)
  bool raised = false;  // a deck, bridge or overhang: its base is above the ground, signals
                        // and drones pass under it; otherwise it stands on the ground
  std::string structure = "building";  // building | bridge (from the source's class)
  int solid = -1;  // a column of CityModel::solids[solid] (a decomposed LoD2 solid), or -1
  // ... from a surface that bounds no closed volume there (an unclosed deck, a free-standing
  // vertical face): its extent is the decomposition's closing rule, not the source's volume.
  bool open_surface = false;
};

}  // namespace canyon::city
