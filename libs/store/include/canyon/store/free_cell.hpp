#pragma once
// Where a point that falls in an obstacle cell of a layer (a surveyed point a metre inside a
// footprint) is read instead: the centre of the nearest cell of the store grid that the layer's
// mask does not mark as an obstacle (bit 1), within a distance. Used by `canyon sample` and
// `canyon validate --store`.

#include <optional>

#include "canyon/store/raster_io.hpp"
#include "canyon/store/store_types.hpp"

namespace canyon::store {

struct FreeCell {
  double x = 0, y = 0;  // cell centre, the store's CRS
  double distance_m = 0;
};

// True when (x, y) is in an obstacle cell of `mask` (or outside it).
bool in_obstacle(const RasterSampler& mask, double x, double y);

// The nearest free cell centre within `max_m` of (x, y), or nullopt. A point that is not in an
// obstacle is its own answer at distance 0.
std::optional<FreeCell> nearest_free_cell(const RasterSampler& mask, const GridDefinition& grid,
                                          double x, double y, double max_m);

}  // namespace canyon::store
