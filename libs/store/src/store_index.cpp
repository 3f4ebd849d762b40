#include "store_index.hpp"

#include <ogr_spatialref.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "canyon/core/digest.hpp"
#include "canyon/core/numbers.hpp"
#include "gpkg_geometry.hpp"
#include "index_tables.hpp"
#include "sqlite_db.hpp"
#include "store_migrations.hpp"

namespace canyon::store {
namespace {

std::string wkt1_of_epsg(int code) {
  OGRSpatialReference srs;
  if (srs.importFromEPSG(code) != OGRERR_NONE) return "undefined";
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "undefined";
  CPLFree(wkt);
  return out;
}

std::string meta(const sql::Db& db, const char* key) {
  sql::Stmt s(db, "SELECT value FROM store_meta WHERE key = ?");
  s.bind(1, key);
  return s.step() ? s.text(0) : "";
}

void set_meta(const sql::Db& db, const std::string& key, const std::string& value) {
  sql::Stmt s(db, meta_table().insert_sql().c_str());
  meta_table().bind_row(s, {key, value});
  s.run();
}

bool has_table(const sql::Db& db, const char* name) {
  sql::Stmt s(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  s.bind(1, name);
  return s.step();
}

std::string fmt(double v) {
  return format_g(v, 17);
}

}  // namespace

std::string GridDefinition::key() const {
  std::ostringstream o;
  o << "srs=" << srs_id << ";origin=" << fmt(origin_x) << "," << fmt(origin_y)
    << ";res=" << fmt(resolution_m) << ";tile=" << tile_size << ";cells=" << cells_x << "x"
    << cells_y << ";crs_sha256=" << sha256_hex(crs_wkt);
  return o.str();
}

std::string utc_now_iso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

struct StoreIndex::Impl {
  sql::Db db;
  int version = 0;
};

int StoreIndex::latest_schema_version() {
  return static_cast<int>(migrations().size());
}

StoreIndex::StoreIndex(const std::string& path) : impl_(std::make_unique<Impl>()) {
  if (auto dir = std::filesystem::path(path).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  impl_->db = sql::Db(path);
  sql::Db& db = impl_->db;
  db.exec("PRAGMA journal_mode = WAL");
  // NORMAL in WAL mode: a commit is durable once the WAL is synced at checkpoints; a power cut
  // may lose the last transactions but never corrupts. A lost unit row is simply recomputed.
  db.exec("PRAGMA synchronous = NORMAL");
  db.exec("PRAGMA foreign_keys = OFF");
  int version = 0;
  if (has_table(db, "store_meta")) {
    version = std::stoi("0" + meta(db, "schema_version"));
  } else {
    sql::Stmt s(db, "SELECT count(*) FROM sqlite_master");
    s.step();
    if (s.integer(0) != 0)
      throw std::runtime_error(path + ": not a canyon store index (it has other tables)");
  }
  const int latest = latest_schema_version();
  if (version > latest) {
    throw std::runtime_error(path + ": index schema version " + std::to_string(version) +
                             " is newer than this canyon's (" + std::to_string(latest) +
                             "); use a newer canyon");
  }
  for (int v = version; v < latest; ++v) {
    sql::Transaction tx(db);
    db.exec(migrations()[static_cast<std::size_t>(v)].sql);
    set_meta(db, "schema_version", std::to_string(v + 1));
    if (v == 0) {
      set_meta(db, "created_at", utc_now_iso8601());
      sql::Stmt srs(db,
                    "INSERT OR IGNORE INTO gpkg_spatial_ref_sys VALUES "
                    "('WGS 84 geodetic', 4326, 'EPSG', 4326, ?, 'longitude/latitude on WGS 84')");
      srs.bind(1, wkt1_of_epsg(4326)).run();
    }
    tx.commit();
  }
  {
    // Tables and columns declared since the v1 migration (index_tables.cpp).
    sql::Transaction tx(db);
    ensure_tables(db);
    tx.commit();
  }
  // A new or migrated index: its header (application_id 'GPKG', set by the first migration) is
  // still in the WAL, and GDAL's GeoPackage driver reads the header from the main file (it
  // warns "bad application_id" otherwise): checkpoint it there now.
  if (version < latest) db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  impl_->version = latest;
}

namespace {
// A reader's index must be what this canyon reads: the latest schema, every declared column.
void check_readable(const sql::Db& db, const std::string& path) {
  if (!has_table(db, "store_meta")) throw std::runtime_error(path + ": not a canyon store index");
  const int version = std::stoi("0" + meta(db, "schema_version"));
  if (version > StoreIndex::latest_schema_version()) {
    throw std::runtime_error(path + ": index schema version " + std::to_string(version) +
                             " is newer than this canyon's (" +
                             std::to_string(StoreIndex::latest_schema_version()) +
                             "); use a newer canyon");
  }
  const auto missing = missing_columns(db);
  if (version < StoreIndex::latest_schema_version() || !missing.empty()) {
    throw std::runtime_error(path + ": made by an older canyon (schema version " +
                             std::to_string(version) +
                             (missing.empty() ? "" : ", without " + missing.front()) +
                             "): upgrade it once with `canyon store upgrade` where it is "
                             "writable");
  }
}
}  // namespace

StoreIndex StoreIndex::open_read_only(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such index");
  StoreIndex out;
  out.impl_ = std::make_unique<Impl>();
  try {
    out.impl_->db = sql::Db(path, true);
    check_readable(out.impl_->db, path);
  } catch (const std::runtime_error& e) {
    // On read-only media SQLite cannot create the WAL index (-shm) a reader needs; the file is
    // then not being written, so reading it as immutable is safe. Errors about the content
    // (not an index, another version) stand.
    const std::string what = e.what();
    if (what.find("unable to open") == std::string::npos &&
        what.find("readonly") == std::string::npos)
      throw;
    out.impl_->db = sql::Db::immutable(path);
    check_readable(out.impl_->db, path);
  }
  out.impl_->version = latest_schema_version();
  return out;
}

StoreIndex StoreIndex::snapshot(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such index");
  StoreIndex out;
  out.impl_ = std::make_unique<Impl>();
  out.impl_->db = sql::Db::immutable(path);
  check_readable(out.impl_->db, path);
  out.impl_->version = latest_schema_version();
  return out;
}

StoreIndex::~StoreIndex() = default;
StoreIndex::StoreIndex(StoreIndex&&) noexcept = default;

const std::string& StoreIndex::path() const {
  return impl_->db.path();
}
int StoreIndex::schema_version() const {
  return impl_->version;
}

std::optional<std::string> StoreIndex::grid_key() const {
  std::string k = meta(impl_->db, "grid_key");
  if (k.empty()) return std::nullopt;
  return k;
}

void StoreIndex::define_grid(const GridDefinition& g, const std::vector<TileDef>& tiles) {
  sql::Db& db = impl_->db;
  const std::string key = g.key();
  if (auto existing = grid_key()) {
    if (*existing != key) {
      throw std::invalid_argument(db.path() + ": the store holds another grid (" + *existing +
                                  "), the job wants (" + key + "); use another store for this job");
    }
    return;
  }
  sql::Transaction tx(db);
  const int srs = g.srs_id > 0 ? g.srs_id : 100000;  // GeoPackage: user-defined ids from 100000
  {
    sql::Stmt s(db, "INSERT OR IGNORE INTO gpkg_spatial_ref_sys VALUES (?, ?, ?, ?, ?, ?)");
    s.bind(1, g.srs_name).bind(2, srs).bind(3, g.srs_id > 0 ? "EPSG" : "NONE");
    s.bind(4, g.srs_id > 0 ? g.srs_id : srs).bind(5, g.crs_wkt).bind(6, "canyon working CRS");
    s.run();
  }
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  {
    sql::Stmt s(db, tiles_table().insert_sql("INSERT", "fid").c_str());
    for (const TileDef& t : tiles) {
      tiles_table().bind_row(s, {0, gpkg_rectangle(srs, t.x_min, t.y_min, t.x_max, t.y_max), t},
                             "fid");
      s.run();
      x0 = std::min(x0, t.x_min), y0 = std::min(y0, t.y_min);
      x1 = std::max(x1, t.x_max), y1 = std::max(y1, t.y_max);
    }
  }
  {
    sql::Stmt s(db,
                "INSERT INTO gpkg_contents (table_name, data_type, identifier, description, "
                "min_x, min_y, max_x, max_y, srs_id) VALUES "
                "('tiles', 'features', 'tiles', 'canyon tile grid', ?, ?, ?, ?, ?)");
    s.bind(1, x0).bind(2, y0).bind(3, x1).bind(4, y1).bind(5, srs).run();
    sql::Stmt c(db,
                "INSERT INTO gpkg_geometry_columns VALUES ('tiles', 'geom', 'POLYGON', ?, 0, 0)");
    c.bind(1, srs).run();
  }
  set_meta(db, "grid_key", key);
  set_meta(db, "crs_wkt", g.crs_wkt);
  set_meta(db, "srs_id", std::to_string(srs));
  set_meta(db, "origin_x", fmt(g.origin_x));
  set_meta(db, "origin_y", fmt(g.origin_y));
  set_meta(db, "resolution_m", fmt(g.resolution_m));
  set_meta(db, "tile_size_cells", std::to_string(g.tile_size));
  set_meta(db, "cells_x", std::to_string(g.cells_x));
  set_meta(db, "cells_y", std::to_string(g.cells_y));
  tx.commit();
}

namespace {
// A slot defined again keeps its publication (published_* columns), takes the new end/epochs.
constexpr const char* kSlotUpsert =
    "INSERT INTO slots (id, start_utc, end_utc, epochs) VALUES (?, ?, ?, ?) "
    "ON CONFLICT(id) DO UPDATE SET end_utc = excluded.end_utc, epochs = excluded.epochs";
}  // namespace

void StoreIndex::define_slots(const std::vector<SlotDef>& slots) {
  sql::Transaction tx(impl_->db);
  sql::Stmt s(impl_->db, kSlotUpsert);
  for (const SlotDef& d : slots)
    s.bind(1, d.id).bind(2, d.start_utc).bind(3, d.end_utc).bind(4, d.epochs).run();
  tx.commit();
}

void StoreIndex::define_heights(const std::vector<HeightDef>& heights) {
  const std::vector<HeightDef> have = this->heights();
  if (!have.empty()) {
    const auto text = [](const std::vector<HeightDef>& hs) {
      std::string out;
      for (const auto& h : hs) out += (out.empty() ? "" : ", ") + format_g(h.height_m, 15);
      return "[" + out + "] m";
    };
    bool same = have.size() == heights.size();
    for (std::size_t i = 0; same && i < have.size(); ++i)
      same = have[i].idx == heights[i].idx && have[i].height_m == heights[i].height_m &&
             have[i].label == heights[i].label &&
             have[i].reference.value_or("ground") == heights[i].reference.value_or("ground");
    if (!same) {
      throw std::invalid_argument(impl_->db.path() + ": the store's height layers are " +
                                  text(have) + ", the job's " + text(heights) +
                                  ": use another store for this job");
    }
    return;
  }
  sql::Transaction tx(impl_->db);
  sql::insert_rows(impl_->db, heights_table(), heights);
  tx.commit();
}

void StoreIndex::define_variables(const std::vector<VariableDef>& variables) {
  sql::Transaction tx(impl_->db);
  // The job's bands replace the last one's: a job without [integrity] after one with it
  // must not leave its bands listed.
  impl_->db.exec("DELETE FROM variables");
  sql::insert_rows(impl_->db, variables_table(), variables);
  tx.commit();
}

std::vector<VariableDef> StoreIndex::variables() const {
  return sql::select_rows(impl_->db, variables_table(), "ORDER BY file DESC, band");
}

long StoreIndex::begin_run(const RunInfo& r) {
  RunRecord rec;
  rec.info = r;
  rec.started_at = utc_now_iso8601();
  rec.status = "running";
  sql::Stmt s(impl_->db, runs_table().insert_sql("INSERT", "id").c_str());
  runs_table().bind_row(s, rec, "id");
  s.run();
  return static_cast<long>(sqlite3_last_insert_rowid(impl_->db.raw()));
}

void StoreIndex::finish_run(long run, const std::string& status, long computed, long reused,
                            long failed, const std::string& message) {
  sql::Stmt s(impl_->db,
              "UPDATE runs SET finished_at = ?, status = ?, units_computed = ?, units_reused = ?, "
              "units_failed = ?, message = ? WHERE id = ?");
  s.bind(1, utc_now_iso8601()).bind(2, status).bind(3, computed).bind(4, reused);
  s.bind(5, failed).bind(6, message).bind(7, run).run();
}

void StoreIndex::set_expected(long run, const std::vector<std::pair<UnitKey, std::string>>& units) {
  sql::Transaction tx(impl_->db);
  std::set<std::string> slots;
  for (const auto& u : units) slots.insert(u.first.slot);
  sql::Stmt d(impl_->db, "DELETE FROM expected_units WHERE slot_id = ?");
  for (const auto& slot : slots) d.bind(1, slot).run();
  sql::Stmt s(impl_->db, expected_table().insert_sql().c_str());
  for (const auto& [k, fp] : units) {
    expected_table().bind_row(s, {k, fp, run});
    s.run();
  }
  tx.commit();
}

long StoreIndex::mark_unfinished_runs(const std::string& message) {
  sql::Stmt s(impl_->db,
              "UPDATE runs SET status = 'died', finished_at = ?, message = ? "
              "WHERE status = 'running'");
  s.bind(1, utc_now_iso8601()).bind(2, message).run();
  return static_cast<long>(sqlite3_changes(impl_->db.raw()));
}

namespace {
constexpr const char* kUnitKeyWhere = "WHERE slot_id = ? AND height_idx = ? AND tx = ? AND ty = ?";

void bind_key(sql::Stmt& s, const UnitKey& k) {
  s.bind(1, k.slot).bind(2, k.height).bind(3, k.tx).bind(4, k.ty);
}

std::vector<RasterRow> raster_rows(const sql::Db& db, const UnitKey& k) {
  sql::Stmt s(
      db, rasters_table().select_sql(std::string(kUnitKeyWhere) + " ORDER BY variable").c_str());
  bind_key(s, k);
  std::vector<RasterRow> out;
  while (s.step()) out.push_back(rasters_table().read_row(s).raster);
  return out;
}

UnitRow unit_from(const sql::Db& db, const sql::Stmt& s) {
  UnitRow u = units_table().read_row(s);
  u.rasters = raster_rows(db, u.key);
  return u;
}
}  // namespace

std::optional<UnitRow> StoreIndex::unit(const UnitKey& k) const {
  sql::Stmt s(impl_->db, units_table().select_sql(kUnitKeyWhere).c_str());
  bind_key(s, k);
  if (!s.step()) return std::nullopt;
  return unit_from(impl_->db, s);
}

void StoreIndex::put_unit(const UnitRow& u) {
  sql::Db& db = impl_->db;
  sql::Transaction tx(db);
  {
    sql::Stmt s(db, units_table().insert_sql().c_str());
    units_table().bind_row(s, u);
    s.run();
  }
  {
    sql::Stmt d(db, (std::string("DELETE FROM rasters ") + kUnitKeyWhere).c_str());
    bind_key(d, u.key);
    d.run();
    sql::Stmt s(db, rasters_table().insert_sql("INSERT").c_str());
    sql::Stmt f(db, files_table().insert_sql().c_str());
    for (const RasterRow& r : u.rasters) {
      rasters_table().bind_row(s, {u.key, r, u.created_at});
      s.run();
      files_table().bind_row(f, {r.path, "unit", u.key.slot, r.sha256, u.run_id, u.created_at});
      f.run();
    }
  }
  tx.commit();
}

std::vector<SlotState> StoreIndex::slot_states() const {
  const sql::Db& db = impl_->db;
  std::vector<SlotState> out;
  sql::Stmt s(db, slots_table().select_sql("ORDER BY start_utc").c_str());
  while (s.step()) {
    const SlotRecord r = slots_table().read_row(s);
    SlotState st;
    st.slot = r.slot;
    st.published_version = r.published_version;
    st.published_at = r.published_at;
    out.push_back(st);
  }
  sql::Stmt e(db,
              "SELECT e.fingerprint, u.fingerprint = e.fingerprint FROM expected_units e "
              "LEFT JOIN units u USING (slot_id, height_idx, tx, ty) WHERE e.slot_id = ? "
              "ORDER BY e.height_idx, e.ty, e.tx");
  for (SlotState& st : out) {
    e.bind(1, st.slot.id);
    Sha256 version;
    while (e.step()) {
      ++st.expected;
      if (!e.is_null(1) && e.integer(1) == 1) ++st.done;
      version.update_field(e.text(0));
    }
    e.reset();
    st.version = version.hex();
  }
  return out;
}

std::vector<UnitRow> StoreIndex::expected_unit_rows(const std::string& slot) const {
  const std::string q = units_table().select_sql(
      "WHERE u.slot_id = ? AND u.fingerprint = e.fingerprint ORDER BY u.height_idx, u.ty, u.tx",
      "units u JOIN expected_units e USING (slot_id, height_idx, tx, ty)", "u.");
  sql::Stmt s(impl_->db, q.c_str());
  s.bind(1, slot);
  std::vector<UnitRow> out;
  while (s.step()) out.push_back(unit_from(impl_->db, s));
  return out;
}

void StoreIndex::publish(const std::string& slot, const std::string& version, long run,
                         const std::vector<MosaicRow>& mosaics,
                         const std::vector<std::pair<std::string, std::string>>& unit_files) {
  sql::Db& db = impl_->db;
  sql::Transaction tx(db);
  {
    sql::Stmt d(db, "DELETE FROM published_files WHERE slot_id = ?");
    d.bind(1, slot).run();
    std::vector<PublishedFile> rows;
    for (const auto& [path, sha] : unit_files) rows.push_back({slot, path, sha});
    sql::insert_rows(db, published_files_table(), rows);
  }
  {
    sql::Stmt d(db, "DELETE FROM mosaics WHERE slot_id = ?");
    d.bind(1, slot).run();
    sql::Stmt s(db, mosaics_table().insert_sql("INSERT").c_str());
    for (const MosaicRow& m : mosaics) {
      mosaics_table().bind_row(s, {slot, m});
      s.run();
    }
  }
  sql::Stmt p(db,
              "UPDATE slots SET published_at = ?, published_run = ?, published_version = ? "
              "WHERE id = ?");
  p.bind(1, utc_now_iso8601()).bind(2, run).bind(3, version).bind(4, slot).run();
  tx.commit();
}

std::vector<MosaicRow> StoreIndex::mosaics(const std::string& slot) const {
  sql::Stmt s(
      impl_->db,
      mosaics_table().select_sql("WHERE slot_id = ? ORDER BY height_idx, variable").c_str());
  s.bind(1, slot);
  std::vector<MosaicRow> out;
  while (s.step()) out.push_back(mosaics_table().read_row(s).mosaic);
  return out;
}

std::string summarize_orbits(const std::vector<SlotOrbit>& orbits) {
  std::map<std::string, int> count;
  double age_lo = 1e300, age_hi = -1e300;
  for (const auto& o : orbits) {
    ++count[o.source];
    if (o.source != "ephemeris" && o.source != "sp3") {
      age_lo = std::min(age_lo, o.age_min_h);
      age_hi = std::max(age_hi, o.age_max_h);
    }
  }
  std::string text = std::to_string(orbits.size()) + " satellites:";
  const char* sep = " ";
  for (const char* source : {"sp3", "sp3-predicted", "ephemeris", "extrapolated", "almanac"}) {
    if (!count.count(source)) continue;
    text += sep + std::to_string(count[source]) + " " + source;
    sep = ", ";
  }
  if (age_hi >= age_lo) {
    char ages[96];
    std::snprintf(ages, sizeof ages, " (records %.1f to %.1f h old)", age_lo, age_hi);
    text += ages;
  }
  return text;
}

void StoreIndex::set_slot_orbits(const std::string& slot, const std::vector<SlotOrbit>& orbits) {
  sql::Transaction tx(impl_->db);
  sql::Stmt d(impl_->db, "DELETE FROM slot_orbits WHERE slot_id = ?");
  d.bind(1, slot).run();
  sql::insert_rows(impl_->db, slot_orbits_table(), orbits);
  tx.commit();
}

std::vector<SlotOrbit> StoreIndex::slot_orbits(const std::string& slot) const {
  sql::Stmt s(impl_->db, slot_orbits_table().select_sql("WHERE slot_id = ? ORDER BY sat").c_str());
  s.bind(1, slot);
  std::vector<SlotOrbit> out;
  while (s.step()) out.push_back(slot_orbits_table().read_row(s));
  return out;
}

std::vector<RunRecord> StoreIndex::runs() const {
  return sql::select_rows(impl_->db, runs_table(), "ORDER BY id");
}

GridDefinition StoreIndex::grid() const {
  const sql::Db& db = impl_->db;
  if (!grid_key()) throw std::runtime_error(db.path() + ": the store has no grid yet");
  GridDefinition g;
  g.crs_wkt = meta(db, "crs_wkt");
  g.srs_id = std::stoi(meta(db, "srs_id"));
  g.origin_x = std::stod(meta(db, "origin_x"));
  g.origin_y = std::stod(meta(db, "origin_y"));
  g.resolution_m = std::stod(meta(db, "resolution_m"));
  g.tile_size = std::stoi(meta(db, "tile_size_cells"));
  g.cells_x = std::stol(meta(db, "cells_x"));
  g.cells_y = std::stol(meta(db, "cells_y"));
  return g;
}

std::vector<HeightDef> StoreIndex::heights() const {
  return sql::select_rows(impl_->db, heights_table(), "ORDER BY idx");
}

void StoreIndex::record_files(const std::vector<FileRecord>& files) {
  sql::Transaction tx(impl_->db);
  sql::insert_rows(impl_->db, files_table(), files);
  tx.commit();
}

std::vector<FileRecord> StoreIndex::files() const {
  return sql::select_rows(impl_->db, files_table(), "ORDER BY path");
}

std::vector<FileRecord> StoreIndex::garbage_files() const {
  return sql::select_rows(
      impl_->db, files_table(),
      "WHERE (kind IN ('unit', 'mosaic') AND path NOT IN (SELECT path FROM rasters) "
      "  AND path NOT IN (SELECT path FROM published_files) "
      "  AND path NOT IN (SELECT path FROM mosaics)) "
      "OR (slot_id != '' AND slot_id NOT IN (SELECT id FROM slots)) ORDER BY path");
}

void StoreIndex::forget_files(const std::vector<std::string>& paths) {
  sql::Transaction tx(impl_->db);
  sql::Stmt d(impl_->db, "DELETE FROM files WHERE path = ?");
  for (const auto& p : paths) d.bind(1, p).run();
  tx.commit();
}

std::vector<std::pair<std::string, std::string>> StoreIndex::published_files(
    const std::string& slot) const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f :
       sql::select_rows(impl_->db, published_files_table(), "WHERE slot_id = ? ORDER BY path",
                        [&](sql::Stmt& s) { s.bind(1, slot); }))
    out.emplace_back(f.path, f.sha256);
  return out;
}

std::vector<std::string> StoreIndex::referenced_paths() const {
  sql::Stmt s(impl_->db,
              "SELECT DISTINCT path FROM rasters UNION SELECT DISTINCT path FROM mosaics");
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

std::pair<std::vector<std::string>, std::vector<std::string>> StoreIndex::prune_before(
    const std::string& cutoff_utc) {
  sql::Db& db = impl_->db;
  std::vector<std::string> slots, paths;
  {
    sql::Stmt s(db, "SELECT id FROM slots WHERE end_utc <= ? ORDER BY start_utc");
    s.bind(1, cutoff_utc);
    while (s.step()) slots.push_back(s.text(0));
  }
  sql::Transaction tx(db);
  for (const std::string& id : slots) {
    for (const char* q : {"SELECT DISTINCT path FROM rasters WHERE slot_id = ?",
                          "SELECT path FROM mosaics WHERE slot_id = ?"}) {
      sql::Stmt s(db, q);
      s.bind(1, id);
      while (s.step()) paths.push_back(s.text(0));
    }
    for (const char* q :
         {"DELETE FROM rasters WHERE slot_id = ?", "DELETE FROM units WHERE slot_id = ?",
          "DELETE FROM published_files WHERE slot_id = ?",
          "DELETE FROM slot_orbits WHERE slot_id = ?",
          "DELETE FROM expected_units WHERE slot_id = ?", "DELETE FROM mosaics WHERE slot_id = ?",
          "DELETE FROM slots WHERE id = ?"}) {
      sql::Stmt s(db, q);
      s.bind(1, id).run();
    }
  }
  tx.commit();
  return {paths, slots};
}

namespace {

// The rows of an attached fragment index `from` merged into the main one: GeoPackage
// definitions, grid and tiles kept where present, slots defined (their publication kept),
// heights and variables replaced, runs appended with new ids (units and expectations follow
// their run), units and their raster rows replacing the main index's.
long merge_attached(sql::Db& db, const std::string& from) {
  db.exec("INSERT OR IGNORE INTO gpkg_spatial_ref_sys SELECT * FROM " + from +
          ".gpkg_spatial_ref_sys;"
          "INSERT OR IGNORE INTO gpkg_contents SELECT * FROM " +
          from +
          ".gpkg_contents;"
          "INSERT OR IGNORE INTO gpkg_geometry_columns SELECT * FROM " +
          from + ".gpkg_geometry_columns;");
  sql::copy_rows(db, meta_table(), from, "INSERT OR IGNORE");
  sql::copy_rows(db, tiles_table(), from, "INSERT OR IGNORE", "fid");
  {
    sql::Stmt read(db, slots_table().select_sql("", from + ".slots").c_str());
    sql::Stmt write(db, kSlotUpsert);
    while (read.step()) {
      const SlotDef d = slots_table().read_row(read).slot;
      write.bind(1, d.id).bind(2, d.start_utc).bind(3, d.end_utc).bind(4, d.epochs).run();
    }
  }
  sql::copy_rows(db, heights_table(), from, "INSERT OR REPLACE");
  db.exec("DELETE FROM slot_orbits WHERE slot_id IN (SELECT DISTINCT slot_id FROM " + from +
          ".slot_orbits)");
  sql::copy_rows(db, slot_orbits_table(), from, "INSERT OR REPLACE");
  // The shard's job's bands replace the store's (as define_variables does).
  db.exec("DELETE FROM variables WHERE EXISTS (SELECT 1 FROM " + from + ".variables)");
  sql::copy_rows(db, variables_table(), from, "INSERT OR REPLACE");
  std::map<long, long> run_ids;
  {
    sql::Stmt read(db, runs_table().select_sql("ORDER BY id", from + ".runs").c_str());
    sql::Stmt write(db, runs_table().insert_sql("INSERT", "id").c_str());
    while (read.step()) {
      const RunRecord r = runs_table().read_row(read);
      runs_table().bind_row(write, r, "id");
      write.run();
      run_ids[r.id] = static_cast<long>(sqlite3_last_insert_rowid(db.raw()));
    }
  }
  // A slot's expectation is one run's: the fragment's replaces the store's for its slots.
  db.exec("DELETE FROM expected_units WHERE slot_id IN (SELECT DISTINCT slot_id FROM " + from +
          ".expected_units)");
  sql::copy_rows<ExpectedRecord>(db, expected_table(), from, "INSERT OR REPLACE", "",
                                 [&](ExpectedRecord& e) { e.run_id = run_ids[e.run_id]; });
  long merged = 0;
  sql::copy_rows<UnitRow>(db, units_table(), from, "INSERT OR REPLACE", "", [&](UnitRow& u) {
    u.run_id = run_ids[u.run_id];
    ++merged;
  });
  db.exec("DELETE FROM rasters WHERE EXISTS (SELECT 1 FROM " + from +
          ".units f WHERE f.slot_id = rasters.slot_id AND f.height_idx = rasters.height_idx AND "
          "f.tx = rasters.tx AND f.ty = rasters.ty)");
  sql::copy_rows(db, rasters_table(), from, "INSERT");
  sql::copy_rows<FileRecord>(db, files_table(), from, "INSERT OR REPLACE", "",
                             [&](FileRecord& f) { f.run_id = run_ids[f.run_id]; });
  return merged;
}

}  // namespace

long StoreIndex::merge_fragment(const std::string& fragment_path) {
  sql::Db& db = impl_->db;
  {
    // Opening it runs its migrations, so both sides have the same schema.
    StoreIndex fragment(fragment_path);
    const auto theirs = fragment.grid_key();
    if (!theirs) return 0;
    const auto ours = grid_key();
    if (ours && *ours != *theirs) {
      throw std::invalid_argument(fragment_path + ": fragment of another grid (" + *theirs +
                                  ") than the store's (" + *ours + ")");
    }
  }
  sql::Stmt attach(db, "ATTACH DATABASE ? AS frag");
  attach.bind(1, fragment_path).run();
  long merged = 0;
  try {
    sql::Transaction tx(db);
    merged = merge_attached(db, "frag");
    tx.commit();
  } catch (...) {
    db.exec("DETACH DATABASE frag");
    throw;
  }
  db.exec("DETACH DATABASE frag");
  return merged;
}

std::string StoreIndex::integrity_check() const {
  sql::Stmt s(impl_->db, "PRAGMA integrity_check");
  std::string out;
  while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
  return out;
}

}  // namespace canyon::store
