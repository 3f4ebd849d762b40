#pragma once
// The map stage: `canyon map JOB`. Splits the job into units, skips the ones the store already
// holds with the same inputs, computes the rest on all cores, writes each unit's rasters and then
// its index row (through the tile store), and publishes every slot whose units are all done.

#include <optional>
#include <string>

#include "canyon/core/reporter.hpp"
#include "canyon/store/tile_store.hpp"
#include "job_file.hpp"

namespace canyon::map {

struct MapOptions {
  std::string store_override;         // --store
  bool force = false;                 // recompute even units that are up to date
  std::optional<store::Shard> shard;  // compute only this share; rows go to a fragment index
  bool verify = true;                 // re-check raster checksums of reused units
};

struct MapOutcome {
  long units_total = 0, computed = 0, reused = 0, failed = 0;
  long slots_published = 0;
  bool interrupted = false;
  double seconds = 0, cells_computed = 0, pairs = 0;
  double trace_s = 0, predict_s = 0;  // of the computed units (unit_predictor.hpp)
  // [integrity]: protection levels computed, and taken from a neighbouring cell's same signals.
  long hpl_computed = 0, hpl_reused = 0;
  std::string store, index;
};

// Progress and messages go to `reporter`; when its progress() returns false the run stops
// after the unit in hand (completed units are kept). Throws InputError for bad inputs found
// while loading (before any unit is computed).
MapOutcome run_map(const job::Job& job, const MapOptions& options, Reporter& reporter);

}  // namespace canyon::map
