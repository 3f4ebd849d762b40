#pragma once
// The variables a map unit stores: ONE table (name, unit, description, the UnitResult member
// holding its values), from which the unit writer, the store's variables table (and so the STAC
// items and the mosaics' descriptions), the job's contact.error_stat and `plan --error-stat`
// bands are derived; tests hold the QGIS styles and schemas/store.md to it. Then the writing of
// a computed unit into the tile store.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "canyon/store/tile_store.hpp"
#include "map_layout.hpp"
#include "unit_predictor.hpp"

namespace canyon::map {

struct MapVariable {
  std::string_view name, unit, description;
  // Where its values are; bands of the values file in table order.
  std::vector<float> UnitResult::*member;
  // Written only by jobs with [integrity] (after every other band).
  bool integrity = false;
};

// Every band the values file can hold, in band order: error_max_m, error_mean_m, cp,
// n_sats_used, hdop, ground_m, error_p50_m, error_p95_m, nofix_frac, then the integrity bands
// hpl_p95_m, hpl_max_m, availability.
const std::vector<MapVariable>& map_variables();
// The bands a unit writes: all of them with integrity, else those without the integrity ones.
std::vector<MapVariable> unit_bands(bool integrity);

// The mask file's bits, bit 0 first (its one band, `mask`, is UnitResult::mask).
inline constexpr std::array<std::string_view, 3> kMaskBits = {
    "obstacle: inside a building at this height", "no fix at any epoch", "no fix at some epochs"};

// The table as the store records it: the unit's values bands, then the mask.
std::vector<store::VariableDef> unit_variables(bool integrity);

// The unit's rasters and its index row (run `run`, `seconds` of compute).
void write_unit(store::TileStore& store, const MapLayout& layout, const UnitRef& unit,
                const std::string& fingerprint, const UnitResult& result, long run, double seconds);

}  // namespace canyon::map
