#pragma once
// The tile store's SQLite index (a GeoPackage; schema in schemas/store/*.sql, applied in order
// as migrations). WAL mode; every write is one transaction; readers see only published slots.
//
// Publish rule: a slot is published when every unit the latest run expects for it has a unit
// row with the expected fingerprint (the digest of everything the unit depends on). Its version
// is the digest of those fingerprints, so re-publishing identical content is a no-op.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace canyon::store {

struct GridDefinition {
  std::string crs_wkt;  // WKT (GDAL reads WKT2 from gpkg_spatial_ref_sys.definition too)
  int srs_id = 0;       // EPSG code, or 0 when the CRS has none
  std::string srs_name;
  double origin_x = 0, origin_y = 0;  // lower-left corner of cell (0, 0)
  double resolution_m = 1;
  int tile_size = 256;
  long cells_x = 0, cells_y = 0;
  // Canonical text of the definition: two jobs can share a store only if it is equal.
  std::string key() const;
};

struct TileDef {
  int tx = 0, ty = 0;
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
  int nx = 0, ny = 0;
};
struct SlotDef {
  std::string id, start_utc, end_utc;
  int epochs = 0;
};
// Where a slot's orbit of one satellite came from: over the epochs it was above the mask, its
// source ("sp3", "sp3-predicted", "ephemeris", "extrapolated", "almanac"; the least precise if
// they differ) and the
// range of its record's age (epoch minus the record's reference epoch, hours).
struct SlotOrbit {
  std::string slot, sat, source;
  int epochs = 0;
  double age_min_h = 0, age_max_h = 0;
};
// "30 satellites: 23 ephemeris, 7 extrapolated (records 2.0 to 2.0 h old)" (ages of the
// sp3-predicted, extrapolated and almanac orbits).
std::string summarize_orbits(const std::vector<SlotOrbit>& orbits);
struct HeightDef {
  int idx = 0;
  double height_m = 0;
  std::string label;
  // What height_m is above: "ground" (the local ground: the layer follows it), "geoid" or
  // "ellipsoid" (a fixed altitude). Unset in stores from before terrain: the ground.
  std::optional<std::string> reference;
  // A fixed altitude's elevation in the vertical reference of the `ground_m` band (so a
  // planner can climb from the real ground to it); unset for layers above the ground.
  std::optional<double> elevation_m;
};

struct UnitKey {
  std::string slot;
  int height = 0, tx = 0, ty = 0;
  friend bool operator==(const UnitKey&, const UnitKey&) = default;
  friend auto operator<=>(const UnitKey&, const UnitKey&) = default;
};

struct RasterRow {
  std::string variable, path;  // path relative to the store directory
  int band = 1;
  std::string sha256;
  std::optional<double> min, mean, max;
  long valid_cells = 0;
};

struct UnitRow {
  UnitKey key;
  std::string fingerprint;
  long run_id = 0;
  std::string created_at;
  double compute_s = 0;
  long cells = 0, obstacle_cells = 0, nofix_cells = 0;
  std::vector<RasterRow> rasters;
};

struct RunInfo {
  std::string job_name, job_path, job_hash, inputs_json, shard, host;
  long units_total = 0;
};

// A row of the runs table, as recorded (finished_at empty while running or after a crash).
struct RunRecord {
  long id = 0;
  RunInfo info;
  std::string started_at, finished_at, status, message;
  long units_computed = 0, units_reused = 0, units_failed = 0;
};

struct SlotState {
  SlotDef slot;
  long expected = 0, done = 0;  // units expected / done with the expected fingerprint
  std::string version;          // digest of the expected fingerprints
  std::optional<std::string> published_version, published_at;
  bool complete() const { return expected > 0 && done == expected; }
  bool needs_publish() const { return complete() && published_version != version; }
};

// A variable of the units' rasters: its band in the unit's Float32 file ("values") or the
// byte mask file ("mask"), unit and meaning. The map stage declares them; publishing names
// mosaics after them.
struct VariableDef {
  std::string name, unit, description;
  std::string file = "values";  // values | mask
  int band = 1;
};

// A file the store wrote, or is about to write (recorded first): the ledger the clean-up and
// prune go by, so canyon never deletes a file it did not make.
struct FileRecord {
  std::string path;  // relative to the store
  std::string kind;  // unit | mosaic (a published version's VRT) | stable | style | project
  std::string slot;  // the slot it belongs to; "" for store-wide files
  std::optional<std::string> sha256;  // unit files, once written
  long run_id = 0;
  std::string created_at;
};

struct MosaicRow {
  int height = 0;
  std::string variable, path;
};

std::string utc_now_iso8601();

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

  // Readers. The grid the store was made for (throws if none yet), its height layers, and the
  // published slot containing `utc` (ISO 8601 Z; start <= utc < end), if any.
  GridDefinition grid() const;
  std::vector<HeightDef> heights() const;
  std::optional<SlotState> published_slot_at(const std::string& utc) const;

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
