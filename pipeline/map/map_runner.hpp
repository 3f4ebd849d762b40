#pragma once
// The map stage: `canyon map JOB`. Splits the job into units, skips the ones the store already
// holds with the same inputs, computes the rest on all cores, writes each unit's rasters and then
// its index row, and publishes every slot whose units are all done (VRT mosaics).

#include <atomic>
#include <optional>
#include <string>

#include "job_file.hpp"

namespace canyon::map {

struct Shard {
  int index = 0, count = 1;  // 0-based index of `count`
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

struct MapOptions {
  std::string store_override;  // --store
  bool force = false;          // recompute even units that are up to date
  std::optional<Shard> shard;  // compute only this share; rows go to a fragment index
  bool progress = true;
  bool verify = true;                            // re-check raster checksums of reused units
  const std::atomic<bool>* interrupt = nullptr;  // stop between units when set
};

struct MapOutcome {
  long units_total = 0, computed = 0, reused = 0, failed = 0;
  long slots_published = 0;
  bool interrupted = false;
  double seconds = 0, cells_computed = 0, pairs = 0;
  std::string store, index;
};

// Throws InputError for bad inputs found while loading (before any unit is computed).
MapOutcome run_map(const job::Job& job, const MapOptions& options);

// Publishes every complete slot of the store's index (writes VRT mosaics); used after merging
// shard fragments and at the end of an unsharded run. Returns slots published.
long publish_complete_slots(const std::string& store_dir, long run_id);

std::string index_path(const std::string& store_dir);

// Published mosaics live in a directory per slot version, "v" + the first 12 hex digits of it;
// stable_mosaic_path() maps such a path to the slot's in-place copy for people and QGIS.
std::string mosaic_version_dir(const std::string& version);
bool is_mosaic_version_dir(const std::string& name);
std::string stable_mosaic_path(const std::string& path);
std::string fragment_path(const std::string& store_dir, const Shard& shard);

}  // namespace canyon::map
