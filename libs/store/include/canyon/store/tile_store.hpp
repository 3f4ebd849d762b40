#pragma once
// The tile store: one folder of rasters, mosaics and an index. TileStore is the only code that
// knows the folder's file names (store_paths.hpp) and changes files in it: it writes units,
// publishes slots (VRT mosaics of one version each), prunes, merges shard fragments, verifies
// checksums and clears what an interrupted run left. Stages call it; they never build a path.
//
// Access: a reader (open) works on an existing store and never writes it (its index opened read
// only; read-only media work); a writer (open_writer) creates the store if needed and holds the
// store's writer lock (flock on `.canyon-lock`, released by the kernel if the process dies) for
// its whole life, so a second writer is refused with the first one named; a shard writer keeps
// its rows in its own fragment index under its own lock and reads the main index only as an
// immutable snapshot, until `canyon store merge`.
//
// Deleting: the store deletes only files its ledger (the index's `files` table) records as
// written by canyon and no longer needed, at paths checked to be plain paths inside the store,
// and its own temporary files (".canyon-part.*") and GDAL's statistics sidecars
// ("<file>.aux.xml") of those paths; it never walks a folder to
// delete what it finds, never follows a link out, and refuses to write into a folder that is
// neither empty nor a canyon store.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/store/published_slot.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/slot_choice.hpp"
#include "canyon/store/store_types.hpp"

namespace canyon::store {

// A height layer's directory name in the store: "h%03dm" for whole metres, "h%06.2fm" else.
// Two heights of one job must not share a label (the job reader refuses them).
std::string height_label(double height_m);

struct Shard {
  int index = 0, count = 1;  // 0-based index of `count`
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

class TileStore;
class StoreIndex;  // private to libs/store (src/store_index.hpp)

// A run of the store's writer, from TileStore::begin_run(): which units it expects (that is
// what decides when a slot is complete) and how it ended.
class StoreRun {
 public:
  long id() const { return id_; }
  // For every slot among `units`, replaces that slot's whole expectation (so a slot's version
  // is always one run's units, never a mix of two jobs').
  void expect(const std::vector<std::pair<UnitKey, std::string>>& units);
  // status: "ok", "failed", "interrupted", ...
  void finish(const std::string& status, long computed, long reused, long failed,
              const std::string& message);

 private:
  friend class TileStore;
  StoreRun(StoreIndex* index, long id) : index_(index), id_(id) {}
  StoreIndex* index_;
  long id_;
};

// What a store shows people beside its data: a style file next to each stable mosaic and a
// project opening every published layer. The pipeline provides them (QGIS); the store decides
// where they go and when they are rewritten.
class StoreDecorations {
 public:
  virtual ~StoreDecorations() = default;
  // Text of the style of `variable`'s mosaics (QGIS applies <name>.qml beside <name>.vrt);
  // empty: none.
  virtual std::string mosaic_style(const std::string& variable) const = 0;
  // The project file's text for the store as it is now.
  virtual std::string project(const TileStore& store) const = 0;
};

// One unit's rasters, as computed: Float32 bands (nodata where no value) and a byte mask.
struct UnitData {
  RasterGrid grid;
  std::vector<FloatBand> bands;  // band order of the values file
  float nodata = -9999.0f;
  std::string mask_name = "mask";
  const unsigned char* mask = nullptr;
  std::vector<std::string> mask_bits;  // meaning of bit 0, 1, ...
};

class TileStore {
 public:
  // A reader of an existing store: throws std::runtime_error "DIR: not a canyon store (no
  // index.gpkg)" when there is none.
  static TileStore open(const std::string& dir);
  // The writer of a store (created if missing, unless `create` is false: then a missing store
  // is refused as by open()), or with `shard` one shard of an array job.
  static TileStore open_writer(const std::string& dir, std::optional<Shard> shard = std::nullopt,
                               bool create = true);
  // Throws std::runtime_error when `dir` is neither missing, empty, nor a canyon store: what
  // open_writer() refuses, checked by `canyon job check` before any work.
  static void check_writable_folder(const std::string& dir);
  ~TileStore();
  TileStore(TileStore&&) noexcept;
  TileStore& operator=(TileStore&&) noexcept;

  const std::string& dir() const;  // absolute, normalised
  const std::optional<Shard>& shard() const;

  // ---- Reading (this handle's index: the store's, or a shard's fragment) ----
  int schema_version() const;
  std::optional<std::string> grid_key() const;  // none before the first run
  GridDefinition grid() const;                  // throws when none was defined yet
  std::vector<HeightDef> heights() const;
  std::vector<VariableDef> variables() const;
  std::vector<SlotState> slot_states() const;  // every slot, published or not
  std::vector<SlotOrbit> slot_orbits(const std::string& slot) const;
  std::vector<RunRecord> runs() const;  // oldest first
  // Unit rows of a slot with the expected fingerprint (what its publication contains).
  std::vector<UnitRow> expected_unit_rows(const std::string& slot) const;
  // The published slots, in time order: what every reader (plan, sample, report, validate,
  // export) reads, each one version of its slot.
  std::vector<PublishedSlot> published_slots() const;
  // The published slot `choice` names (its id, or an instant inside it). Throws
  // std::runtime_error naming the store and the published slots when none matches.
  PublishedSlot slot_at(const SlotChoice& choice) const;
  // Slot `slot_id`'s published version as it is now, if it is published (a reader re-checks it
  // after reading).
  std::optional<PublishedSlot> published(const std::string& slot_id) const;

  // ---- Writing (open_writer only) ----
  void define_slots(const std::vector<SlotDef>& slots);
  // The height layers the first time; afterwards they must be the same (a store's layers are
  // shared by all its slots): throws std::invalid_argument naming both lists.
  void define_heights(const std::vector<HeightDef>& heights);
  void define_variables(const std::vector<VariableDef>& variables);
  // The orbits the run defining the slot used (replaced as a whole).
  void set_slot_orbits(const std::string& slot, const std::vector<SlotOrbit>& orbits);
  StoreRun begin_run(const RunInfo& run);

  void set_decorations(std::shared_ptr<const StoreDecorations> decorations);

  // The grid the store is for: recorded the first time, afterwards it must be the same (also
  // the main index's, for a shard). Throws std::invalid_argument describing both.
  void define_grid(const GridDefinition& grid, const std::vector<TileDef>& tiles);

  // Paths, relative to the store unless said otherwise.
  std::string absolute(const std::string& relative) const;
  std::string index_file() const;    // absolute path of this handle's index
  std::string project_file() const;  // absolute
  static std::string stable_mosaic(const std::string& versioned_mosaic);
  // `path` (absolute or relative to the working directory) as a project would refer to it
  // from the store folder: "./in/store" or "../outside", or absolute when on another root.
  std::string relative_to_store(const std::string& path) const;

  // Writes a unit's rasters (atomically, under names carrying `row.fingerprint`), then its
  // index row with their checksums and band statistics (`row` gives key, run and timings;
  // `variables` name the bands: values-file bands in order, then the mask). Returns the row.
  UnitRow write_unit(UnitRow row, const UnitData& data, const std::vector<VariableDef>& variables);
  // A unit row with `fingerprint` (this index, then a shard's main index) whose files are all
  // in place, checksums re-checked when `verify`; otherwise nullopt and, in `why`, what is
  // wrong with a row that has the fingerprint.
  std::optional<UnitRow> reusable_unit(const UnitKey& key, const std::string& fingerprint,
                                       bool verify, std::string& why) const;

  // Removes the temporary files of the ledger's files left by an interrupted run.
  std::size_t remove_stray_parts() const;
  // Runs of this index a dead process left `running`, now marked `died` (set by open_writer).
  long died_runs() const;
  // Ledger entries the clean-up refused to touch (paths that lead out of the store), so far.
  const std::vector<std::string>& cleanup_problems() const;
  // Publishes every complete slot (a VRT mosaic per height and variable, styles, the project);
  // returns slots published.
  long publish_complete_slots(long run_id);
  // Rewrites the project file (when decorations are set and the grid is defined).
  void write_project() const;

  struct Pruned {
    std::vector<std::string> slots;
    std::size_t files = 0;
  };
  std::vector<std::string> slots_ending_before(const std::string& cutoff_utc) const;
  Pruned prune_before(const std::string& cutoff_utc);

  struct Merged {
    std::vector<std::pair<std::string, long>> fragments;  // path, units merged
    long units = 0, published = 0;
  };
  // Merges every shard fragment into the index, publishes, then removes the fragments. Throws
  // std::runtime_error when there is none.
  Merged merge_fragments();

  struct Verified {
    std::string integrity;  // "ok" when sound
    long files = 0;
    std::vector<std::pair<std::string, std::string>> problems;  // absolute path, what
  };
  Verified verify() const;

 private:
  TileStore();
  void backfill_ledger();  // stores made before the ledger: record what their index references
  std::size_t collect_garbage();  // deletes the ledger's files nothing needs; returns how many
  // Deletes these ledger files (and their part files and statistics sidecars) and forgets them;
  // returns how many were deleted.
  std::size_t remove_recorded(const std::vector<FileRecord>& files);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canyon::store
