#pragma once
// The tile store's SQLite index (a GeoPackage; schema in schemas/store/*.sql, applied in order
// as migrations). WAL mode; every write is one transaction; readers see only published slots.
// Private to libs/store: everything else reads and writes the store through TileStore.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/store/store_types.hpp"

namespace canyon::store {

class StoreIndex {
 public:
  static int latest_schema_version();

  // Opens or creates the index at `path` and applies missing migrations. Throws
  // std::runtime_error naming the file (e.g. made by a newer canyon, not a canyon index).
  explicit StoreIndex(const std::string& path);
  // An existing index, read only (SQLite mode=ro; on read-only media, where SQLite cannot make
  // the WAL's shared-memory file, `immutable`: nobody writes there). Never migrated: an index
  // an older canyon made, lacking declared tables or columns, is refused with a message. Every
  // write throws.
  static StoreIndex open_read_only(const std::string& path);
  // A read-only snapshot of an existing index at the latest schema version, opened without
  // locks or WAL files (SQLite `immutable`): what shards use for the main index, which nobody
  // writes while an array job runs and which may sit on a network filesystem. Commits still
  // in a crashed writer's WAL are not seen (those units are recomputed). Every write throws.
  static StoreIndex snapshot(const std::string& path);
  ~StoreIndex();
  StoreIndex(StoreIndex&&) noexcept;

  const std::string& path() const;
  int schema_version() const;

  // Records the grid and its tiles the first time; afterwards checks the grid is the same and
  // throws std::invalid_argument describing both when it is not.
  void define_grid(const GridDefinition& grid, const std::vector<TileDef>& tiles);
  std::optional<std::string> grid_key() const;
  void define_slots(const std::vector<SlotDef>& slots);
  // Records the height layers the first time; afterwards they must be the same (a store's
  // layers are shared by all its slots): throws std::invalid_argument naming both lists.
  void define_heights(const std::vector<HeightDef>& heights);
  void define_variables(const std::vector<VariableDef>& variables);
  std::vector<VariableDef> variables() const;

  long begin_run(const RunInfo& run);
  void finish_run(long run, const std::string& status, long computed, long reused, long failed,
                  const std::string& message);

  // The units a run expects: for every slot among `units`, replaces that slot's whole
  // expectation (so a slot's version is always one run's units, never a mix of two jobs').
  void set_expected(long run, const std::vector<std::pair<UnitKey, std::string>>& units);
  // Runs still marked `running` (their process died: the caller holds the writer lock) are
  // marked `died` with `message`; returns how many.
  long mark_unfinished_runs(const std::string& message);
  std::optional<UnitRow> unit(const UnitKey& key) const;
  // One transaction: the unit, its raster rows, and their files' checksums in the ledger.
  void put_unit(const UnitRow& unit);

  // The file ledger.
  void record_files(const std::vector<FileRecord>& files);  // insert or replace
  std::vector<FileRecord> files() const;
  // Files of the ledger nothing needs any more: unit files and versioned mosaics no current
  // unit, published version or mosaic row refers to, and every file of a slot that is gone.
  std::vector<FileRecord> garbage_files() const;
  void forget_files(const std::vector<std::string>& paths);
  // The unit files (path and checksum) of the slot's published version: what readers use.
  std::vector<std::pair<std::string, std::string>> published_files(const std::string& slot) const;

  std::vector<SlotState> slot_states() const;
  // Unit rows of a slot with the expected fingerprint (what a publish would contain).
  std::vector<UnitRow> expected_unit_rows(const std::string& slot) const;
  // One transaction: the slot's mosaics, the unit files of this version, published_* set.
  void publish(const std::string& slot, const std::string& version, long run,
               const std::vector<MosaicRow>& mosaics,
               const std::vector<std::pair<std::string, std::string>>& unit_files = {});
  std::vector<MosaicRow> mosaics(const std::string& slot) const;
  // The orbits the latest run defining the slot used (replaced as a whole).
  void set_slot_orbits(const std::string& slot, const std::vector<SlotOrbit>& orbits);
  std::vector<SlotOrbit> slot_orbits(const std::string& slot) const;
  std::vector<RunRecord> runs() const;  // oldest first

  // Readers. The grid the store was made for (throws if none yet) and its height layers (which
  // slot a reader reads is TileStore::slot_at's rule).
  GridDefinition grid() const;
  std::vector<HeightDef> heights() const;

  // Every raster path the index references (relative to the store).
  std::vector<std::string> referenced_paths() const;

  // Removes slots ending before `cutoff_utc` (ISO 8601 Z) and everything of theirs; returns the
  // raster and mosaic paths they referenced (for the caller to delete) and the slot ids.
  std::pair<std::vector<std::string>, std::vector<std::string>> prune_before(
      const std::string& cutoff_utc);

  // Merges a shard's fragment index (same schema and grid) into this one; returns units merged.
  long merge_fragment(const std::string& fragment_path);

  std::string integrity_check() const;  // "ok" when sound

 private:
  struct Impl;
  StoreIndex() = default;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canyon::store
