#pragma once
// The index's tables, each declared once (table_schema.hpp): the row structs of store_index.hpp
// (and a few record types that add a table's key columns) with their columns.

#include <optional>
#include <string>

#include "store_index.hpp"
#include "table_schema.hpp"

namespace canyon::store {

struct MetaRecord {
  std::string key, value;
};
struct SlotRecord {
  SlotDef slot;
  std::optional<std::string> published_at;
  std::optional<double> published_run;
  std::optional<std::string> published_version;
};
struct TileRecord {
  long long fid = 0;
  std::string geom;  // GeoPackage geometry blob
  TileDef tile;
};
struct ExpectedRecord {
  UnitKey key;
  std::string fingerprint;
  long run_id = 0;
};
struct RasterRecord {
  UnitKey key;
  RasterRow raster;
  std::string created_at;
};
struct PublishedFile {
  std::string slot, path, sha256;
};
struct MosaicRecord {
  std::string slot;
  MosaicRow mosaic;
};

const sql::Table<MetaRecord>& meta_table();
const sql::Table<RunRecord>& runs_table();
const sql::Table<SlotRecord>& slots_table();
const sql::Table<HeightDef>& heights_table();
const sql::Table<TileRecord>& tiles_table();
const sql::Table<ExpectedRecord>& expected_table();
const sql::Table<UnitRow>& units_table();
const sql::Table<RasterRecord>& rasters_table();
const sql::Table<MosaicRecord>& mosaics_table();
const sql::Table<VariableDef>& variables_table();
const sql::Table<FileRecord>& files_table();
const sql::Table<PublishedFile>& published_files_table();
const sql::Table<SlotOrbit>& slot_orbits_table();

// Creates every declared table and column an index lacks (after the SQL migrations).
void ensure_tables(sql::Db& db);
// The declared columns a table lacks in `db` (a reader of an index made by an older canyon).
std::vector<std::string> missing_columns(const sql::Db& db);

}  // namespace canyon::store
