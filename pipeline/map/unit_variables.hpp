#pragma once
// The variables a map unit stores (the bands of its rasters: see schemas/store.md), and the
// writing of a computed unit into the tile store.

#include <string>
#include <vector>

#include "canyon/store/tile_store.hpp"
#include "map_layout.hpp"
#include "unit_predictor.hpp"

namespace canyon::map {

// error_max_m, error_mean_m, cp, n_sats_used, hdop, ground_m, error_p50_m, error_p95_m,
// nofix_frac (bands 1-9 of the values file), mask.
const std::vector<store::VariableDef>& unit_variables();

// The unit's rasters and its index row (run `run`, `seconds` of compute).
void write_unit(store::TileStore& store, const MapLayout& layout, const UnitRef& unit,
                const std::string& fingerprint, const UnitResult& result, long run, double seconds);

}  // namespace canyon::map
