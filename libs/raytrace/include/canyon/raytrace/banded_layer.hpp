#pragma once
// A layer whose receivers stand at their own elevations (a flight level above a sloping
// ground): cells are grouped into bands of elevation `band_m` wide (counted from the lowest),
// each band traced as one planar layer at the band's elevation on the bounding rectangles of
// its cells within blocks of the layer (band_rectangles), and its cells' results kept. A receiver
// is moved by at most band_m / 2 vertically (0.25 m at the default: below the accuracy of LoD1
// heights and of a ground TIN, docs/terrain.md). One band, when every cell has the same elevation:
// exactly Engine::trace_grid at that elevation.

#include <vector>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace {

struct Banding {
  std::vector<double> band_z;     // elevation of each band, ascending
  std::vector<int> band_of_cell;  // per cell (grid order), the band it is traced in
};

// Bands of `cell_z` (one elevation per cell of a layer, grid order).
Banding band_cells(const std::vector<double>& cell_z, double band_m = 0.5);

// A rectangle of cells of a layer, inclusive bounds.
struct CellRect {
  int i0, j0, i1, j1;
};

// The rectangles one band of `banding` is traced on: the band's bounding rectangle within
// blocks of the layer, at the block size with the least estimated cost (`call_cost_cells`: the
// cost of one engine call in cells traced).
std::vector<CellRect> band_rectangles(const GridLayer& grid, const Banding& banding, int band,
                                      double call_cost_cells);

// Every band's rectangles (band_rectangles at the measured call cost): what trace_banded uses.
std::vector<std::vector<CellRect>> banding_rectangles(const GridLayer& grid,
                                                      const Banding& banding);

// Traces every cell of `grid` (its z ignored) at its band's elevation, band `b` on `rects[b]`.
void trace_banded(const Engine& engine, const GridLayer& grid, const Banding& banding,
                  const std::vector<Vec3>& satellites, GridResult& out, GridResult& scratch,
                  const std::vector<std::vector<CellRect>>& rects);

// Traces every cell of `grid` (its z ignored) at its band's elevation into `out` (sized for the
// whole grid). `scratch` is reused between bands (and calls).
void trace_banded(const Engine& engine, const GridLayer& grid, const Banding& banding,
                  const std::vector<Vec3>& satellites, GridResult& out, GridResult& scratch);

}  // namespace canyon::raytrace
