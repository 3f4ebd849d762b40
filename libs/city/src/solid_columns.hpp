#pragma once
// A closed 3D surface (an LoD2 solid: a bridge's deck, soffit, sides and piers; an LoD2
// building) as 2.5D prisms, by a vertical column decomposition: for each column of a grid of
// `step` (sampled at its centre) the z-intervals inside the solid (the crossings of a vertical
// line with the faces, paired), rounded to `dz`; neighbouring columns with the same intervals
// merged into polygons (GDAL's polygonize). Error bound: a prism's outline is within step/sqrt(2)
// of the solid's (the sampled column centres), its base and top within dz/2 plus the faces'
// own slope across a column. Vertical faces that bound no volume (barriers, parapets) become
// columns one step wide where no neighbouring column already covers them.

#include <ogr_geometry.h>

#include <string>
#include <vector>

#include "canyon/city/building.hpp"

namespace canyon::city::detail {

struct SolidColumn {
  Footprint footprint;  // outer counter-clockwise, holes clockwise
  double z_lo = 0, z_hi = 0;
  // Not from a closed volume: an unclosed surface closed by the rule below, or a free vertical
  // face (add_free_vertical_faces in solid_columns.cpp) given the width of a column.
  bool open_surface = false;
};

struct Decomposition {
  std::vector<SolidColumn> columns;
  // Columns whose crossings do not pair up (an unclosed surface): paired from the top down,
  // the lowest crossing left alone taken as the top of a 1 m slab.
  long odd_columns = 0;
};

Decomposition decompose_solid(const std::vector<const OGRPolygon*>& faces, double step, double dz);

}  // namespace canyon::city::detail
