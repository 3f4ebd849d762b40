#include "index_tables.hpp"

namespace canyon::store {
namespace {

using sql::as_int;
using sql::as_real;
using sql::as_text;
using sql::Column;
using sql::Table;
using sql::Value;

// The four key columns of a unit-keyed table, reading `key` of the record.
template <class Row>
std::vector<Column<Row>> unit_key_columns(UnitKey Row::*key) {
  return {
      {"slot_id", "TEXT NOT NULL", [key](const Row& r) { return Value((r.*key).slot); },
       [key](Row& r, const Value& v) { (r.*key).slot = as_text(v); }},
      {"height_idx", "INTEGER NOT NULL",
       [key](const Row& r) { return Value(static_cast<long long>((r.*key).height)); },
       [key](Row& r, const Value& v) { (r.*key).height = static_cast<int>(as_int(v)); }},
      {"tx", "INTEGER NOT NULL",
       [key](const Row& r) { return Value(static_cast<long long>((r.*key).tx)); },
       [key](Row& r, const Value& v) { (r.*key).tx = static_cast<int>(as_int(v)); }},
      {"ty", "INTEGER NOT NULL",
       [key](const Row& r) { return Value(static_cast<long long>((r.*key).ty)); },
       [key](Row& r, const Value& v) { (r.*key).ty = static_cast<int>(as_int(v)); }},
  };
}

template <class Row>
std::vector<Column<Row>> operator+(std::vector<Column<Row>> a, std::vector<Column<Row>> b) {
  for (auto& c : b) a.push_back(std::move(c));
  return a;
}

// A column of a member of a member (r.*outer).*inner.
template <class Row, class Outer, class T>
Column<Row> nested(const char* name, const char* type, Outer Row::*outer, T Outer::*inner) {
  return {name, type,
          [outer, inner](const Row& r) {
            if constexpr (std::is_same_v<T, std::string>) {
              return Value((r.*outer).*inner);
            } else if constexpr (std::is_same_v<T, double>) {
              return Value((r.*outer).*inner);
            } else if constexpr (std::is_same_v<T, std::optional<double>>) {
              const auto& o = (r.*outer).*inner;
              return o ? Value(*o) : Value(std::monostate{});
            } else {
              return Value(static_cast<long long>((r.*outer).*inner));
            }
          },
          [outer, inner](Row& r, const Value& v) {
            if constexpr (std::is_same_v<T, std::string>) {
              (r.*outer).*inner = as_text(v);
            } else if constexpr (std::is_same_v<T, double>) {
              (r.*outer).*inner = as_real(v);
            } else if constexpr (std::is_same_v<T, std::optional<double>>) {
              (r.*outer).*inner = sql::as_opt_real(v);
            } else {
              (r.*outer).*inner = static_cast<T>(as_int(v));
            }
          }};
}

}  // namespace

const Table<MetaRecord>& meta_table() {
  static const Table<MetaRecord> t{"store_meta",
                                   {sql::text_column("key", "TEXT PRIMARY KEY", &MetaRecord::key),
                                    sql::text_column("value", "TEXT NOT NULL", &MetaRecord::value)},
                                   ""};
  return t;
}

const Table<RunRecord>& runs_table() {
  using R = RunRecord;
  static const Table<R> t{
      "runs",
      {sql::int_column("id", "INTEGER PRIMARY KEY AUTOINCREMENT", &R::id),
       nested("job_name", "TEXT NOT NULL", &R::info, &RunInfo::job_name),
       nested("job_path", "TEXT NOT NULL", &R::info, &RunInfo::job_path),
       nested("job_hash", "TEXT NOT NULL", &R::info, &RunInfo::job_hash),
       nested("inputs_json", "TEXT NOT NULL", &R::info, &RunInfo::inputs_json),
       nested("shard", "TEXT NOT NULL DEFAULT ''", &R::info, &RunInfo::shard),
       nested("host", "TEXT NOT NULL DEFAULT ''", &R::info, &RunInfo::host),
       sql::text_column("started_at", "TEXT NOT NULL", &R::started_at),
       // NULL while running (or after a crash); read as "".
       {"finished_at", "TEXT",
        [](const R& r) { return r.finished_at.empty() ? Value() : Value(r.finished_at); },
        [](R& r, const Value& v) { r.finished_at = as_text(v); }},
       sql::text_column("status", "TEXT NOT NULL", &R::status),
       nested("units_total", "INTEGER NOT NULL DEFAULT 0", &R::info, &RunInfo::units_total),
       sql::int_column("units_computed", "INTEGER NOT NULL DEFAULT 0", &R::units_computed),
       sql::int_column("units_reused", "INTEGER NOT NULL DEFAULT 0", &R::units_reused),
       sql::int_column("units_failed", "INTEGER NOT NULL DEFAULT 0", &R::units_failed),
       sql::text_column("message", "TEXT NOT NULL DEFAULT ''", &R::message)},
      ""};
  return t;
}

const Table<SlotRecord>& slots_table() {
  using R = SlotRecord;
  static const Table<R> t{
      "slots",
      {nested("id", "TEXT PRIMARY KEY", &R::slot, &SlotDef::id),
       nested("start_utc", "TEXT NOT NULL", &R::slot, &SlotDef::start_utc),
       nested("end_utc", "TEXT NOT NULL", &R::slot, &SlotDef::end_utc),
       nested("epochs", "INTEGER NOT NULL", &R::slot, &SlotDef::epochs),
       sql::opt_text_column("published_at", "TEXT", &R::published_at),
       sql::opt_real_column("published_run", "INTEGER", &R::published_run),
       sql::opt_text_column("published_version", "TEXT", &R::published_version)},
      ""};
  return t;
}

const Table<HeightDef>& heights_table() {
  static const Table<HeightDef> t{
      "heights",
      {sql::int_column("idx", "INTEGER PRIMARY KEY", &HeightDef::idx),
       sql::real_column("height_m", "REAL NOT NULL", &HeightDef::height_m),
       sql::text_column("label", "TEXT NOT NULL UNIQUE", &HeightDef::label)},
      ""};
  return t;
}

const Table<TileRecord>& tiles_table() {
  using R = TileRecord;
  static const Table<R> t{
      "tiles",
      {sql::int_column("fid", "INTEGER PRIMARY KEY AUTOINCREMENT", &R::fid),
       {"geom", "POLYGON", [](const R& r) { return Value(sql::Blob{r.geom}); },
        [](R& r, const Value& v) { r.geom = as_text(v); }},
       nested("tx", "INTEGER NOT NULL", &R::tile, &TileDef::tx),
       nested("ty", "INTEGER NOT NULL", &R::tile, &TileDef::ty),
       nested("x_min", "REAL NOT NULL", &R::tile, &TileDef::x_min),
       nested("y_min", "REAL NOT NULL", &R::tile, &TileDef::y_min),
       nested("x_max", "REAL NOT NULL", &R::tile, &TileDef::x_max),
       nested("y_max", "REAL NOT NULL", &R::tile, &TileDef::y_max),
       nested("nx", "INTEGER NOT NULL", &R::tile, &TileDef::nx),
       nested("ny", "INTEGER NOT NULL", &R::tile, &TileDef::ny)},
      "UNIQUE (tx, ty)"};
  return t;
}

const Table<ExpectedRecord>& expected_table() {
  using R = ExpectedRecord;
  static const Table<R> t{
      "expected_units",
      unit_key_columns(&R::key) +
          std::vector<Column<R>>{
              sql::text_column("fingerprint", "TEXT NOT NULL", &R::fingerprint),
              sql::int_column("run_id", "INTEGER NOT NULL", &R::run_id)},
      "PRIMARY KEY (slot_id, height_idx, tx, ty)"};
  return t;
}

const Table<UnitRow>& units_table() {
  using R = UnitRow;
  static const Table<R> t{
      "units",
      unit_key_columns(&R::key) +
          std::vector<Column<R>>{
              sql::text_column("fingerprint", "TEXT NOT NULL", &R::fingerprint),
              sql::int_column("run_id", "INTEGER NOT NULL", &R::run_id),
              sql::text_column("created_at", "TEXT NOT NULL", &R::created_at),
              sql::real_column("compute_s", "REAL NOT NULL", &R::compute_s),
              sql::int_column("cells", "INTEGER NOT NULL", &R::cells),
              sql::int_column("obstacle_cells", "INTEGER NOT NULL", &R::obstacle_cells),
              sql::int_column("nofix_cells", "INTEGER NOT NULL", &R::nofix_cells)},
      "PRIMARY KEY (slot_id, height_idx, tx, ty)"};
  return t;
}

const Table<RasterRecord>& rasters_table() {
  using R = RasterRecord;
  static const Table<R> t{
      "rasters",
      unit_key_columns(&R::key) +
          std::vector<Column<R>>{
              nested("variable", "TEXT NOT NULL", &R::raster, &RasterRow::variable),
              nested("path", "TEXT NOT NULL", &R::raster, &RasterRow::path),
              nested("band", "INTEGER NOT NULL", &R::raster, &RasterRow::band),
              nested("sha256", "TEXT NOT NULL", &R::raster, &RasterRow::sha256),
              nested("min", "REAL", &R::raster, &RasterRow::min),
              nested("mean", "REAL", &R::raster, &RasterRow::mean),
              nested("max", "REAL", &R::raster, &RasterRow::max),
              nested("valid_cells", "INTEGER NOT NULL", &R::raster, &RasterRow::valid_cells),
              sql::text_column("created_at", "TEXT NOT NULL", &R::created_at)},
      "PRIMARY KEY (slot_id, height_idx, tx, ty, variable)"};
  return t;
}

const Table<MosaicRecord>& mosaics_table() {
  using R = MosaicRecord;
  static const Table<R> t{
      "mosaics",
      {sql::text_column("slot_id", "TEXT NOT NULL", &R::slot),
       nested("height_idx", "INTEGER NOT NULL", &R::mosaic, &MosaicRow::height),
       nested("variable", "TEXT NOT NULL", &R::mosaic, &MosaicRow::variable),
       nested("path", "TEXT NOT NULL", &R::mosaic, &MosaicRow::path)},
      "PRIMARY KEY (slot_id, height_idx, variable)"};
  return t;
}

const Table<VariableDef>& variables_table() {
  using R = VariableDef;
  static const Table<R> t{
      "variables",
      {sql::text_column("name", "TEXT PRIMARY KEY", &R::name),
       sql::text_column("unit", "TEXT NOT NULL DEFAULT ''", &R::unit),
       sql::text_column("description", "TEXT NOT NULL DEFAULT ''", &R::description),
       sql::text_column("file", "TEXT NOT NULL DEFAULT 'values'", &R::file),
       sql::int_column("band", "INTEGER NOT NULL DEFAULT 1", &R::band)},
      ""};
  return t;
}

namespace {
template <class F>
void for_each_table(F&& f) {
  f(meta_table());
  f(runs_table());
  f(slots_table());
  f(heights_table());
  f(tiles_table());
  f(expected_table());
  f(units_table());
  f(rasters_table());
  f(mosaics_table());
  f(variables_table());
}
}  // namespace

void ensure_tables(sql::Db& db) {
  for_each_table([&](const auto& t) { t.ensure(db); });
}

std::vector<std::string> missing_columns(const sql::Db& db) {
  std::vector<std::string> out;
  for_each_table([&](const auto& t) {
    const auto have = sql::table_columns(db, t.name);
    for (const auto& c : t.columns) {
      bool present = false;
      for (const auto& h : have) present = present || h == c.name;
      if (!present) out.push_back(t.name + "." + c.name);
    }
  });
  return out;
}

}  // namespace canyon::store
