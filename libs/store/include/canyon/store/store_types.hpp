#pragma once
// What the tile store holds, as plain values: its grid, tiles, slots, height layers, units,
// rasters, runs and files. The store's index (libs/store/src/store_index.hpp, private to the
// library) keeps them in SQLite; TileStore hands them out.
//
// Publish rule: a slot is published when every unit the latest run expects for it has a unit
// row with the expected fingerprint (the digest of everything the unit depends on). Its version
// is the digest of those fingerprints, so re-publishing identical content is a no-op.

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

}  // namespace canyon::store
