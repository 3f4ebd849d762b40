#pragma once
// One work unit (tile x slot x height): at every cell and every epoch of the slot, ray classes
// (fast engine) -> pseudorange errors (correlator envelope) -> least-squares fix error; then per
// cell the slot's worst and mean horizontal error, the fewest satellites used, the worst HDOP,
// and contact points at the worst error radius.

#include <cstdint>
#include <vector>

#include "canyon/city/contact_points.hpp"
#include "map_inputs.hpp"
#include "tile_scene.hpp"

namespace canyon::map {

// Bits of the mask raster.
enum MaskBit : std::uint8_t {
  kObstacle = 1,  // the cell is inside a building at this height: no values
  kNoFix = 2,     // no fix at any epoch of the slot: no error, no CP
  kNoFixSome = 4  // no fix at some epochs (values are over the epochs with one)
};

constexpr float kNoData = -9999.0f;

struct UnitResult {
  int cols = 0, rows = 0;  // rasters are north-up: row 0 is the tile's northern row
  std::vector<float> error_max_m, error_mean_m, cp, n_sats_used, hdop;
  std::vector<float> ground_m;  // every cell, obstacles included
  // Percentiles of the horizontal error over the epochs with a fix; the fraction of epochs
  // without one (every cell that is not an obstacle).
  std::vector<float> error_p50_m, error_p95_m, nofix_frac;
  // [integrity] only (pipeline/map/cell_integrity.hpp); `integrity` says they were computed,
  // and how many protection levels were computed and how many taken from a neighbour's.
  std::vector<float> hpl_p95_m, hpl_max_m, availability;
  bool integrity = false;
  long hpl_computed = 0, hpl_reused = 0;
  std::vector<std::uint8_t> mask;
  long obstacle_cells = 0, nofix_cells = 0;
  double pairs = 0;  // (cell, satellite) evaluations
  // Wall-clock seconds of the epochs' ray tracing and of their per-cell prediction and fix
  // (both parallel inside): what a run's time goes to (docs/benchmarks.md, Issue 23).
  double trace_s = 0, predict_s = 0;
};

UnitResult predict_unit(const MapInputs& inputs, const MapLayout& layout, const TileScene& scene,
                        const UnitRef& unit, city::ContactMethod cp_method);

}  // namespace canyon::map
