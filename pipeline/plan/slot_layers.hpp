#pragma once
// The planner's view of a published slot: one planning grid per height layer, read from the
// slot's VRT mosaics (mask -> obstacles, cp -> step cost, an error statistic, error_p95_m by
// default -> experienced error). Readers see published slots only, so a map run rewriting the store
// never shows them a mix.

#include <optional>
#include <string>
#include <vector>

#include "canyon/plan/grid.hpp"

namespace canyon::planner {

struct SlotLayer {
  double height_m = 0;  // above the ground, or a fixed altitude (elevation_m set)
  // A fixed-altitude layer's elevation in the vertical reference of SlotLayers::ground_m
  // (heights_reference geoid or ellipsoid); unset: the layer follows the ground.
  std::optional<double> elevation_m;
  plan::Grid grid;  // blocked = obstacle (+ clearance); cost = CP (no-fix cells: penalty)
  std::vector<float> error_m;  // the chosen error statistic, NaN where none (obstacle, no fix)
  std::vector<float> cp;       // CP as mapped, NaN where none
  // With LayerOptions::alert_limit_m: the map's availability band (NaN where none), and the
  // cells it closed (availability below the minimum; obstacles not counted).
  std::vector<float> availability;
  long unavailable_cells = 0;
  // Then grid.blocked also closes those cells (flying at this height); `obstacles` keeps the
  // buildings alone, for what only passes through the layer: take-off, landing, snapping.
  std::vector<std::uint8_t> obstacles;
  bool building_free(plan::Cell c) const {
    return obstacles.empty() ? grid.free(c) : grid.inside(c) && !obstacles[grid.index(c)];
  }
};

struct SlotLayers {
  std::string slot_id, start_utc, end_utc;
  std::string crs_wkt;
  double left = 0, top = 0, pixel = 1;  // grid cell (x, y): x from west, y = raster row from north
  std::vector<SlotLayer> layers;
  // Ground elevation per cell (the map's ground_m band; empty for stores from before it:
  // flat ground, climbs of the layer's height).
  std::vector<float> ground_m;
  // The alert limit the store's availability band was counted against ([integrity] of the
  // map job), when it has one.
  std::optional<double> alert_limit_m;
  double min_availability = 1.0;  // LayerOptions' (cells below it were closed)
  // The vertical reference of ground_m and of fixed altitudes ("orthometric" or "ellipsoidal",
  // the map run's city model's) and the geoid grid between them; empty for stores from before
  // it was recorded.
  std::string ground_vertical, geoid;
  // The ground is known: a DEM, the sources' own ground elevations, or a given constant; false
  // for a flat ground nobody gave (and for stores that do not record it): altitudes above sea
  // level would be guesses there.
  bool ground_known = false;
};

struct LayerOptions {
  double clearance_m = 0;  // obstacles grown by this distance
  // The error band read as the routes' experienced error (store::error_variable()).
  std::string error_variable = "error_p95_m";
  double nofix_cp = -1;  // CP given to no-fix cells; < 0 = the layer's largest CP + 1
  // > 0: cells whose availability (the share of epochs with the protection level within this
  // alert limit, the map's `availability` band) is below min_availability are not flown. The
  // store must have been mapped with [integrity] alert_limit_m equal to it.
  double alert_limit_m = 0;
  double min_availability = 1.0;
  // Read the availability band where the store has one, closing nothing (the report's maps).
  bool read_availability = false;
  // Memory bound: a slot whose layers would need more than this (bytes, estimated before
  // reading) is refused with the estimate; 0 = half the machine's physical memory.
  double max_bytes = 0;
  // What planning will add per layer, for the estimate: ALT landmarks per layer (all kas) and
  // concurrent searches (one searcher each).
  int landmarks_per_layer = 0;
  int searchers = 1;
  // What the batch already holds or will hold besides this slot's layers (other slots, depot
  // trees, the results of the requests in hand), counted against max_bytes too.
  double other_bytes = 0;
};

// The ground elevation under cell `c` (the map's ground_m band); nothing for stores from before
// it or outside the grid.
std::optional<double> ground_at(const SlotLayers& layers, plan::Cell c);

// The memory bound options mean: max_bytes, or half the machine's physical memory.
double memory_limit(const LayerOptions& options);

// Bytes a slot's layers take in memory, with the landmarks and searchers of `options`.
double slot_layers_bytes(long cells_x, long cells_y, std::size_t heights,
                         const LayerOptions& options);

// The published slot `utc` names (an instant inside it or its id: store::SlotChoice). Throws
// std::invalid_argument for text that names no slot, std::runtime_error naming the store when
// no published slot matches, or when the slot would exceed options.max_bytes.
SlotLayers load_slot_layers(const std::string& store_dir, const std::string& utc,
                            const LayerOptions& options);

}  // namespace canyon::planner
