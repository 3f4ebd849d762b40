#include "index_tables.hpp"

namespace canyon::store {
namespace {

using sql::as_text;
using sql::Column;
using sql::int_column;
using sql::real_column;
using sql::Table;
using sql::text_column;
using sql::Value;

template <class Row>
using Columns = std::vector<Column<Row>>;

template <class Row>
Columns<Row> operator+(Columns<Row> a, const Columns<Row>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The columns of a struct, as columns of a record holding it in `member`.
template <class Row, class Inner>
Columns<Row> embed(Inner Row::*member, const Columns<Inner>& inner) {
  Columns<Row> out;
  for (const auto& c : inner) {
    out.push_back({c.name, c.type, [member, get = c.get](const Row& r) { return get(r.*member); },
                   [member, set = c.set](Row& r, const Value& v) { set(r.*member, v); }});
  }
  return out;
}

constexpr const char* kText = "TEXT NOT NULL";
constexpr const char* kInt = "INTEGER NOT NULL";
constexpr const char* kReal = "REAL NOT NULL";

// A unit's key: the first columns of every unit-keyed table.
const Columns<UnitKey>& key_columns() {
  static const Columns<UnitKey> c = {text_column("slot_id", kText, &UnitKey::slot),
                                     int_column("height_idx", kInt, &UnitKey::height),
                                     int_column("tx", kInt, &UnitKey::tx),
                                     int_column("ty", kInt, &UnitKey::ty)};
  return c;
}

}  // namespace

const Table<MetaRecord>& meta_table() {
  static const Table<MetaRecord> t{"store_meta",
                                   {text_column("key", "TEXT PRIMARY KEY", &MetaRecord::key),
                                    text_column("value", kText, &MetaRecord::value)},
                                   ""};
  return t;
}

const Table<RunRecord>& runs_table() {
  using R = RunRecord;
  static const Columns<RunInfo> job = {
      text_column("job_name", kText, &RunInfo::job_name),
      text_column("job_path", kText, &RunInfo::job_path),
      text_column("job_hash", kText, &RunInfo::job_hash),
      text_column("inputs_json", kText, &RunInfo::inputs_json),
      text_column("shard", "TEXT NOT NULL DEFAULT ''", &RunInfo::shard),
      text_column("host", "TEXT NOT NULL DEFAULT ''", &RunInfo::host)};
  static const Columns<R> times = {
      text_column("started_at", kText, &R::started_at),
      // NULL while running (or after a crash); read as "".
      {"finished_at", "TEXT",
       [](const R& r) { return r.finished_at.empty() ? Value() : Value(r.finished_at); },
       [](R& r, const Value& v) { r.finished_at = as_text(v); }},
      text_column("status", kText, &R::status)};
  static const Columns<R> counts = {
      int_column("units_computed", "INTEGER NOT NULL DEFAULT 0", &R::units_computed),
      int_column("units_reused", "INTEGER NOT NULL DEFAULT 0", &R::units_reused),
      int_column("units_failed", "INTEGER NOT NULL DEFAULT 0", &R::units_failed),
      text_column("message", "TEXT NOT NULL DEFAULT ''", &R::message)};
  static const Table<R> t{
      "runs",
      Columns<R>{int_column("id", "INTEGER PRIMARY KEY AUTOINCREMENT", &R::id)} +
          embed(&R::info, job) + times +
          embed(&R::info, Columns<RunInfo>{int_column("units_total", "INTEGER NOT NULL DEFAULT 0",
                                                      &RunInfo::units_total)}) +
          counts,
      ""};
  return t;
}

const Table<SlotRecord>& slots_table() {
  using R = SlotRecord;
  static const Columns<SlotDef> slot = {text_column("id", "TEXT PRIMARY KEY", &SlotDef::id),
                                        text_column("start_utc", kText, &SlotDef::start_utc),
                                        text_column("end_utc", kText, &SlotDef::end_utc),
                                        int_column("epochs", kInt, &SlotDef::epochs)};
  static const Table<R> t{
      "slots",
      embed(&R::slot, slot) +
          Columns<R>{sql::opt_text_column("published_at", "TEXT", &R::published_at),
                     sql::opt_real_column("published_run", "INTEGER", &R::published_run),
                     sql::opt_text_column("published_version", "TEXT", &R::published_version)},
      ""};
  return t;
}

const Table<HeightDef>& heights_table() {
  static const Table<HeightDef> t{
      "heights",
      {int_column("idx", "INTEGER PRIMARY KEY", &HeightDef::idx),
       real_column("height_m", kReal, &HeightDef::height_m),
       text_column("label", "TEXT NOT NULL UNIQUE", &HeightDef::label),
       sql::opt_text_column("reference", "TEXT", &HeightDef::reference),
       sql::opt_real_column("elevation_m", "REAL", &HeightDef::elevation_m)},
      ""};
  return t;
}

const Table<TileRecord>& tiles_table() {
  using R = TileRecord;
  static const Columns<TileDef> tile = {
      int_column("tx", kInt, &TileDef::tx),         int_column("ty", kInt, &TileDef::ty),
      real_column("x_min", kReal, &TileDef::x_min), real_column("y_min", kReal, &TileDef::y_min),
      real_column("x_max", kReal, &TileDef::x_max), real_column("y_max", kReal, &TileDef::y_max),
      int_column("nx", kInt, &TileDef::nx),         int_column("ny", kInt, &TileDef::ny)};
  static const Table<R> t{
      "tiles",
      Columns<R>{int_column("fid", "INTEGER PRIMARY KEY AUTOINCREMENT", &R::fid),
                 {"geom", "POLYGON", [](const R& r) { return Value(sql::Blob{r.geom}); },
                  [](R& r, const Value& v) { r.geom = as_text(v); }}} +
          embed(&R::tile, tile),
      "UNIQUE (tx, ty)"};
  return t;
}

const Table<ExpectedRecord>& expected_table() {
  using R = ExpectedRecord;
  static const Table<R> t{
      "expected_units",
      embed(&R::key, key_columns()) + Columns<R>{text_column("fingerprint", kText, &R::fingerprint),
                                                 int_column("run_id", kInt, &R::run_id)},
      "PRIMARY KEY (slot_id, height_idx, tx, ty)"};
  return t;
}

const Table<UnitRow>& units_table() {
  using R = UnitRow;
  static const Table<R> t{"units",
                          embed(&R::key, key_columns()) +
                              Columns<R>{text_column("fingerprint", kText, &R::fingerprint),
                                         int_column("run_id", kInt, &R::run_id),
                                         text_column("created_at", kText, &R::created_at),
                                         real_column("compute_s", kReal, &R::compute_s),
                                         int_column("cells", kInt, &R::cells),
                                         int_column("obstacle_cells", kInt, &R::obstacle_cells),
                                         int_column("nofix_cells", kInt, &R::nofix_cells)},
                          "PRIMARY KEY (slot_id, height_idx, tx, ty)"};
  return t;
}

const Table<RasterRecord>& rasters_table() {
  using R = RasterRecord;
  static const Columns<RasterRow> raster = {
      text_column("variable", kText, &RasterRow::variable),
      text_column("path", kText, &RasterRow::path),
      int_column("band", kInt, &RasterRow::band),
      text_column("sha256", kText, &RasterRow::sha256),
      sql::opt_real_column("min", "REAL", &RasterRow::min),
      sql::opt_real_column("mean", "REAL", &RasterRow::mean),
      sql::opt_real_column("max", "REAL", &RasterRow::max),
      int_column("valid_cells", kInt, &RasterRow::valid_cells)};
  static const Table<R> t{"rasters",
                          embed(&R::key, key_columns()) + embed(&R::raster, raster) +
                              Columns<R>{text_column("created_at", kText, &R::created_at)},
                          "PRIMARY KEY (slot_id, height_idx, tx, ty, variable)"};
  return t;
}

const Table<MosaicRecord>& mosaics_table() {
  using R = MosaicRecord;
  static const Columns<MosaicRow> mosaic = {int_column("height_idx", kInt, &MosaicRow::height),
                                            text_column("variable", kText, &MosaicRow::variable),
                                            text_column("path", kText, &MosaicRow::path)};
  static const Table<R> t{
      "mosaics", Columns<R>{text_column("slot_id", kText, &R::slot)} + embed(&R::mosaic, mosaic),
      "PRIMARY KEY (slot_id, height_idx, variable)"};
  return t;
}

const Table<VariableDef>& variables_table() {
  using R = VariableDef;
  static const Table<R> t{"variables",
                          {text_column("name", "TEXT PRIMARY KEY", &R::name),
                           text_column("unit", "TEXT NOT NULL DEFAULT ''", &R::unit),
                           text_column("description", "TEXT NOT NULL DEFAULT ''", &R::description),
                           text_column("file", "TEXT NOT NULL DEFAULT 'values'", &R::file),
                           int_column("band", "INTEGER NOT NULL DEFAULT 1", &R::band)},
                          ""};
  return t;
}

const Table<FileRecord>& files_table() {
  using R = FileRecord;
  static const Table<R> t{
      "files",
      {text_column("path", "TEXT PRIMARY KEY", &R::path), text_column("kind", kText, &R::kind),
       text_column("slot_id", "TEXT NOT NULL DEFAULT ''", &R::slot),
       sql::opt_text_column("sha256", "TEXT", &R::sha256),
       int_column("run_id", "INTEGER NOT NULL DEFAULT 0", &R::run_id),
       text_column("created_at", kText, &R::created_at)},
      ""};
  return t;
}

const Table<PublishedFile>& published_files_table() {
  using R = PublishedFile;
  static const Table<R> t{
      "published_files",
      {text_column("slot_id", kText, &R::slot), text_column("path", kText, &R::path),
       text_column("sha256", kText, &R::sha256)},
      "PRIMARY KEY (slot_id, path)"};
  return t;
}

const Table<SlotOrbit>& slot_orbits_table() {
  using R = SlotOrbit;
  static const Table<R> t{
      "slot_orbits",
      {text_column("slot_id", kText, &R::slot), text_column("sat", kText, &R::sat),
       text_column("source", kText, &R::source), int_column("epochs", kInt, &R::epochs),
       real_column("age_min_h", kReal, &R::age_min_h),
       real_column("age_max_h", kReal, &R::age_max_h)},
      "PRIMARY KEY (slot_id, sat)"};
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
  f(files_table());
  f(published_files_table());
  f(slot_orbits_table());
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
