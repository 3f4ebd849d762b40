#include "canyon/store/tile_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

#include "canyon/core/digest.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/file_lock.hpp"
#include "store_paths.hpp"

namespace canyon::store {
namespace fs = std::filesystem;

std::string height_label(double h) {
  char buf[32];
  if (h == std::floor(h) && h < 1e6) {
    std::snprintf(buf, sizeof buf, "h%03dm", static_cast<int>(h));
  } else {
    std::snprintf(buf, sizeof buf, "h%06.2fm", h);
  }
  return buf;
}

namespace {

// Absolute, without "." or ".." and without a trailing separator ("store/." and "store/" are
// "store", so messages and paths built from dir() read the same however it was given).
std::string normalised(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p.string();
}

bool is_store(const fs::path& dir) {
  return fs::exists(dir / paths::kIndex) || fs::is_directory(dir / paths::kFragments) ||
         fs::exists(dir / paths::kLock);
}

void require_store(const std::string& dir, const fs::path& abs) {
  if (!fs::exists(abs / paths::kIndex))
    throw std::runtime_error(dir + ": not a canyon store (no index.gpkg)");
}

// A writer writes only into a new or empty folder or into a canyon store: never into `/` or a
// home folder given by mistake.
void require_empty_or_store(const std::string& dir, const fs::path& abs) {
  std::error_code ec;
  if (!fs::exists(abs, ec)) return;
  if (!fs::is_directory(abs, ec)) throw std::runtime_error(dir + ": not a folder");
  if (is_store(abs) || fs::directory_iterator(abs, ec) == fs::directory_iterator()) return;
  throw std::runtime_error(dir +
                           ": not empty and not a canyon store (no index.gpkg): refusing to "
                           "write into it; give a new or empty folder");
}

}  // namespace

struct TileStore::Impl {
  std::string dir;
  std::optional<Shard> shard;
  std::unique_ptr<FileLock> lock;
  std::unique_ptr<StoreIndex> index;
  std::unique_ptr<StoreIndex> main;  // shards: the main index's snapshot
  std::shared_ptr<const StoreDecorations> decorations;
  long died_runs = 0;
  std::vector<std::string> problems;  // ledger entries refused by the clean-up
};

TileStore::TileStore() : impl_(std::make_unique<Impl>()) {}
TileStore::~TileStore() = default;
TileStore::TileStore(TileStore&&) noexcept = default;
TileStore& TileStore::operator=(TileStore&&) noexcept = default;

void TileStore::check_writable_folder(const std::string& dir) {
  require_empty_or_store(dir, normalised(dir));
}

TileStore TileStore::open(const std::string& dir) {
  TileStore s;
  s.impl_->dir = normalised(dir);
  require_store(dir, s.impl_->dir);
  s.impl_->index =
      std::make_unique<StoreIndex>(StoreIndex::open_read_only(s.absolute(paths::kIndex)));
  return s;
}

TileStore TileStore::open_writer(const std::string& dir, std::optional<Shard> shard, bool create) {
  TileStore s;
  Impl& m = *s.impl_;
  m.dir = normalised(dir);
  m.shard = shard;
  const fs::path abs(m.dir);
  if (create) {
    require_empty_or_store(dir, abs);
  } else if (!is_store(abs)) {
    require_store(dir, abs);
  }
  fs::create_directories(abs);
  const std::string main = s.absolute(paths::kIndex);
  if (shard) {
    fs::create_directories(abs / paths::kFragments);
    m.lock =
        std::make_unique<FileLock>(s.absolute(paths::fragment_lock(shard->index, shard->count)),
                                   dir + " (shard " + shard->text() + ")");
    m.index = std::make_unique<StoreIndex>(s.absolute(paths::fragment(shard->index, shard->count)));
    // Shards only read the main index (to reuse its units), as a lock-free snapshot: the shards
    // of an array job may run on many nodes over a network filesystem.
    if (fs::exists(main)) m.main = std::make_unique<StoreIndex>(StoreIndex::snapshot(main));
  } else {
    m.lock = std::make_unique<FileLock>(s.absolute(paths::kLock), dir);
    m.index = std::make_unique<StoreIndex>(main);
  }
  // With the lock held, a run still marked running is one whose process died.
  m.died_runs = m.index->mark_unfinished_runs(
      "the process ended without finishing (killed, or the machine stopped)");
  s.backfill_ledger();
  return s;
}

const std::string& TileStore::dir() const {
  return impl_->dir;
}
const std::optional<Shard>& TileStore::shard() const {
  return impl_->shard;
}
int TileStore::schema_version() const {
  return impl_->index->schema_version();
}
std::optional<std::string> TileStore::grid_key() const {
  return impl_->index->grid_key();
}
GridDefinition TileStore::grid() const {
  return impl_->index->grid();
}
std::vector<HeightDef> TileStore::heights() const {
  return impl_->index->heights();
}
std::vector<VariableDef> TileStore::variables() const {
  return impl_->index->variables();
}
std::vector<SlotState> TileStore::slot_states() const {
  return impl_->index->slot_states();
}
std::vector<SlotOrbit> TileStore::slot_orbits(const std::string& slot) const {
  return impl_->index->slot_orbits(slot);
}
std::vector<RunRecord> TileStore::runs() const {
  return impl_->index->runs();
}
std::vector<UnitRow> TileStore::expected_unit_rows(const std::string& slot) const {
  return impl_->index->expected_unit_rows(slot);
}

std::vector<PublishedSlot> TileStore::published_slots() const {
  const StoreIndex& index = *impl_->index;
  const std::vector<HeightDef> heights = index.heights();
  std::vector<PublishedSlot> out;
  // "Published" is one test everywhere: the slot has a published version (set with its
  // mosaics in one transaction by publish()).
  for (SlotState& st : index.slot_states())
    if (st.published_version)
      out.emplace_back(impl_->dir, std::move(st), heights, index.mosaics(st.slot.id));
  return out;
}

PublishedSlot TileStore::slot_at(const SlotChoice& choice) const {
  std::vector<PublishedSlot> slots = published_slots();
  for (PublishedSlot& s : slots)
    if (choice.matches(s.def())) return std::move(s);
  std::string ids;
  for (const PublishedSlot& s : slots)
    ids += (ids.empty() ? "" : ", ") + s.id() + " (" + s.def().start_utc + " .. " +
           s.def().end_utc + ")";
  throw std::runtime_error(impl_->dir + ": no published slot " +
                           (choice.is_id() ? "with id " : "contains ") + choice.text() +
                           (ids.empty() ? " (none is published)" : "; published: " + ids));
}

std::optional<PublishedSlot> TileStore::published(const std::string& slot_id) const {
  const StoreIndex& index = *impl_->index;
  for (SlotState& st : index.slot_states())
    if (st.slot.id == slot_id && st.published_version)
      return PublishedSlot(impl_->dir, std::move(st), index.heights(), index.mosaics(slot_id));
  return std::nullopt;
}

void TileStore::define_slots(const std::vector<SlotDef>& slots) {
  impl_->index->define_slots(slots);
}
void TileStore::define_heights(const std::vector<HeightDef>& heights) {
  impl_->index->define_heights(heights);
}
void TileStore::define_variables(const std::vector<VariableDef>& variables) {
  impl_->index->define_variables(variables);
}
void TileStore::set_slot_orbits(const std::string& slot, const std::vector<SlotOrbit>& orbits) {
  impl_->index->set_slot_orbits(slot, orbits);
}
StoreRun TileStore::begin_run(const RunInfo& run) {
  return StoreRun(impl_->index.get(), impl_->index->begin_run(run));
}

void StoreRun::expect(const std::vector<std::pair<UnitKey, std::string>>& units) {
  index_->set_expected(id_, units);
}
void StoreRun::finish(const std::string& status, long computed, long reused, long failed,
                      const std::string& message) {
  index_->finish_run(id_, status, computed, reused, failed, message);
}

void TileStore::set_decorations(std::shared_ptr<const StoreDecorations> d) {
  impl_->decorations = std::move(d);
}

void TileStore::define_grid(const GridDefinition& grid, const std::vector<TileDef>& tiles) {
  impl_->index->define_grid(grid, tiles);
  if (impl_->main) {
    if (auto theirs = impl_->main->grid_key(); theirs && *theirs != grid.key()) {
      throw std::invalid_argument(impl_->main->path() + ": the store holds another grid (" +
                                  *theirs + "), the job wants (" + grid.key() +
                                  "); use another store for this job");
    }
  }
}

std::string TileStore::absolute(const std::string& relative) const {
  return (fs::path(impl_->dir) / paths::checked(relative)).string();
}

long TileStore::died_runs() const {
  return impl_->died_runs;
}

const std::vector<std::string>& TileStore::cleanup_problems() const {
  return impl_->problems;
}

std::string TileStore::index_file() const {
  return impl_->index->path();
}

std::string TileStore::project_file() const {
  return absolute(paths::kProject);
}

std::string TileStore::stable_mosaic(const std::string& versioned) {
  return paths::stable_of(versioned);
}

std::string TileStore::relative_to_store(const std::string& path) const {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  const fs::path rel = fs::relative(abs, impl_->dir, ec);
  if (ec || rel.empty()) return abs.string();
  const std::string r = rel.generic_string();
  return r.rfind("..", 0) == 0 ? r : "./" + r;
}

namespace {

RasterRow stats_row(const VariableDef& v, const std::string& path, const std::string& sha,
                    const float* values, std::size_t n_values, float nodata) {
  RasterRow r;
  r.variable = v.name;
  r.path = path;
  r.band = v.file == "mask" ? 1 : v.band;
  r.sha256 = sha;
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < n_values; ++i) {
    const float x = values[i];
    if (x == nodata) continue;
    lo = std::min(lo, static_cast<double>(x));
    hi = std::max(hi, static_cast<double>(x));
    sum += x;
    ++n;
  }
  r.valid_cells = n;
  if (n) r.min = lo, r.max = hi, r.mean = sum / static_cast<double>(n);
  return r;
}

std::string height_label(const StoreIndex& index, int height) {
  for (const auto& h : index.heights())
    if (h.idx == height) return h.label;
  throw std::runtime_error(index.path() + ": no height layer " + std::to_string(height));
}

}  // namespace

UnitRow TileStore::write_unit(UnitRow row, const UnitData& d,
                              const std::vector<VariableDef>& variables) {
  const std::string label = height_label(*impl_->index, row.key.height);
  const std::string values = paths::unit_values(row.key, label, row.fingerprint);
  const std::string mask = paths::unit_mask(row.key, label, row.fingerprint);
  // The ledger first: a crash between here and the unit's row leaves files canyon knows.
  const std::string now = utc_now_iso8601();
  impl_->index->record_files({{values, "unit", row.key.slot, std::nullopt, row.run_id, now},
                              {mask, "unit", row.key.slot, std::nullopt, row.run_id, now}});
  write_float_cog(absolute(values), d.grid, d.bands, d.nodata);
  write_mask_cog(absolute(mask), d.grid, d.mask_name, d.mask, d.mask_bits);
  const std::string values_sha = sha256_file(absolute(values));
  const std::string mask_sha = sha256_file(absolute(mask));
  row.created_at = utc_now_iso8601();
  const std::size_t cells = static_cast<std::size_t>(d.grid.cols) * d.grid.rows;
  const std::vector<float> mask_values(d.mask, d.mask + cells);
  row.rasters.clear();
  for (const VariableDef& v : variables) {
    if (v.file == "mask") {
      row.rasters.push_back(stats_row(v, mask, mask_sha, mask_values.data(), cells, d.nodata));
    } else {
      const FloatBand& b = d.bands.at(static_cast<std::size_t>(v.band - 1));
      row.rasters.push_back(stats_row(v, values, values_sha, b.values, cells, d.nodata));
    }
  }
  impl_->index->put_unit(row);
  return row;
}

namespace {
// True when every file of the unit exists with its recorded checksum (or at least exists when
// not verifying).
bool unit_files_ok(const TileStore& store, const UnitRow& u, bool verify, std::string& why) {
  std::map<std::string, std::string> files;
  for (const auto& r : u.rasters) files[r.path] = r.sha256;
  if (files.empty()) {
    why = "no raster rows";
    return false;
  }
  for (const auto& [path, sha] : files) {
    const std::string full = store.absolute(path);
    if (!fs::exists(full)) {
      why = full + " is missing";
      return false;
    }
    if (verify && sha256_file(full) != sha) {
      why = full + " does not match its checksum (corrupt or changed)";
      return false;
    }
  }
  return true;
}
}  // namespace

std::optional<UnitRow> TileStore::reusable_unit(const UnitKey& key, const std::string& fp,
                                                bool verify, std::string& why) const {
  for (const StoreIndex* idx : {impl_->index.get(), impl_->main.get()}) {
    if (!idx) continue;
    auto row = idx->unit(key);
    if (!row || row->fingerprint != fp) continue;
    if (unit_files_ok(*this, *row, verify, why)) return row;
  }
  return std::nullopt;
}

std::size_t TileStore::remove_stray_parts() const {
  std::size_t n = 0;
  for (const FileRecord& f : impl_->index->files()) n += remove_part_of(absolute(f.path)) ? 1 : 0;
  return n;
}

void TileStore::backfill_ledger() {
  StoreIndex& index = *impl_->index;
  if (!index.files().empty()) return;
  std::vector<FileRecord> files;
  const std::string now = utc_now_iso8601();
  const auto slot_of = [](const std::string& path) {
    const fs::path p(path);
    auto it = p.begin();
    return ++it != p.end() ? it->string() : std::string();
  };
  for (const std::string& p : index.referenced_paths()) {
    const bool mosaic = p.rfind(std::string(paths::kMosaics) + "/", 0) == 0;
    files.push_back({p, mosaic ? "mosaic" : "unit", slot_of(p), std::nullopt, 0, now});
    if (mosaic) {
      const std::string stable = paths::stable_of(p);
      files.push_back({stable, "stable", slot_of(p), std::nullopt, 0, now});
      files.push_back({fs::path(stable).replace_extension(".qml").string(), "style", slot_of(p),
                       std::nullopt, 0, now});
    }
  }
  if (files.empty()) return;
  files.push_back({paths::kProject, "project", "", std::nullopt, 0, now});
  index.record_files(files);
}

namespace {
// Removes the now empty folders above a deleted file, up to the store's top-level folders;
// never a link (an operator's folder moved elsewhere stays linked).
void remove_empty_parents(const fs::path& store, fs::path dir) {
  std::error_code ec;
  while (dir.has_parent_path() && dir.parent_path() != store && dir != store &&
         dir.string().size() > store.string().size()) {
    if (fs::is_symlink(dir, ec) || !fs::is_directory(dir, ec) || !fs::is_empty(dir, ec)) return;
    if (!fs::remove(dir, ec)) return;
    dir = dir.parent_path();
  }
}
}  // namespace

std::size_t TileStore::collect_garbage() {
  return remove_recorded(impl_->index->garbage_files());
}

std::size_t TileStore::remove_recorded(const std::vector<FileRecord>& files) {
  std::vector<std::string> gone;
  std::size_t removed = 0;
  std::error_code ec;
  for (const FileRecord& f : files) {
    fs::path p;
    try {
      p = absolute(f.path);
    } catch (const std::runtime_error& e) {
      impl_->problems.push_back(e.what());  // never followed; reported, the rest goes on
      continue;
    }
    remove_part_of(p.string());
    // GDAL's statistics sidecar of this very file (written by a reader's `gdalinfo -stats`)
    // belongs to it and goes with it.
    fs::remove(p.string() + ".aux.xml", ec);
    if (fs::remove(p, ec)) ++removed;
    if (ec) continue;  // still there (e.g. no permission): kept in the ledger, tried next time
    gone.push_back(f.path);
    remove_empty_parents(impl_->dir, p.parent_path());
  }
  impl_->index->forget_files(gone);
  return removed;
}

long TileStore::publish_complete_slots(long run_id) {
  StoreIndex& index = *impl_->index;
  long published = 0;
  std::map<int, std::string> labels;
  for (const auto& h : index.heights()) labels[h.idx] = h.label;
  std::map<std::string, std::string> descriptions;
  for (const auto& v : index.variables()) descriptions[v.name] = v.name + ": " + v.description;
  for (const SlotState& st : index.slot_states()) {
    if (!st.needs_publish()) continue;
    // Sources per (height, variable), in tile order; the version's unit files.
    std::map<std::pair<int, std::string>, std::vector<std::string>> sources;
    std::map<std::pair<int, std::string>, int> band;
    std::map<std::string, std::string> unit_files;
    for (const auto& u : index.expected_unit_rows(st.slot.id)) {
      for (const auto& r : u.rasters) {
        sources[{u.key.height, r.variable}].push_back(absolute(r.path));
        band[{u.key.height, r.variable}] = r.band;
        unit_files[r.path] = r.sha256;
      }
    }
    // Readers get mosaics of this version only (mosaics/<slot>/v<version>/...: immutable, as
    // the tiles they point at), so a reader never mixes two versions of a slot; people get the
    // stable mosaics/<slot>/<height>/<variable>.vrt, rewritten in place, with its style.
    std::vector<MosaicRow> mosaics;
    std::vector<FileRecord> written;
    std::set<std::string> people_files;  // this version's stable mosaics and styles
    const std::string now = utc_now_iso8601();
    for (const auto& [k, files] : sources) {
      const std::string& label = labels.at(k.first);
      const std::string versioned =
          paths::versioned_mosaic(st.slot.id, st.version, label, k.second);
      const std::string stable = paths::stable_mosaic(st.slot.id, label, k.second);
      const std::string style = fs::path(stable).replace_extension(".qml").string();
      index.record_files({{versioned, "mosaic", st.slot.id, std::nullopt, run_id, now},
                          {stable, "stable", st.slot.id, std::nullopt, run_id, now},
                          {style, "style", st.slot.id, std::nullopt, run_id, now}});
      const auto d = descriptions.find(k.second);
      const std::string description = d == descriptions.end() ? k.second : d->second;
      for (const std::string& rel : {versioned, stable})
        write_vrt_mosaic(absolute(rel), files, band[k], description);
      if (impl_->decorations) {
        const std::string text = impl_->decorations->mosaic_style(k.second);
        if (!text.empty()) write_file_durably(absolute(style), text);
      }
      mosaics.push_back({k.first, k.second, versioned});
      people_files.insert(stable);
      people_files.insert(style);
    }
    index.publish(st.slot.id, st.version, run_id, mosaics, {unit_files.begin(), unit_files.end()});
    // Stable mosaics of variables this version no longer has (a job that dropped [integrity])
    // would point at removed tiles: they go, with their styles.
    std::vector<FileRecord> stale;
    for (const FileRecord& f : index.files())
      if ((f.kind == "stable" || f.kind == "style") && f.slot == st.slot.id &&
          !people_files.count(f.path))
        stale.push_back(f);
    remove_recorded(stale);
    ++published;
  }
  // Earlier versions' mosaics and unit files nothing refers to any more (a reader still on an
  // old version retries on the new one: see planner::load_slot_layers).
  if (published) collect_garbage();
  // Also when nothing was published: a project written by an older canyon (or for another
  // run's inputs) is brought up to date; an unchanged one is not touched.
  if (index.grid_key()) write_project();
  return published;
}

void TileStore::write_project() const {
  if (!impl_->decorations || !impl_->index->grid_key()) return;
  const std::string text = impl_->decorations->project(*this);
  {
    std::ifstream in(project_file(), std::ios::binary);
    const std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in && old == text) return;
  }
  impl_->index->record_files(
      {{paths::kProject, "project", "", std::nullopt, 0, utc_now_iso8601()}});
  write_file_durably(project_file(), text);
}

std::vector<std::string> TileStore::slots_ending_before(const std::string& cutoff) const {
  std::vector<std::string> out;
  for (const auto& s : impl_->index->slot_states())
    if (s.slot.end_utc <= cutoff) out.push_back(s.slot.id);
  return out;
}

TileStore::Pruned TileStore::prune_before(const std::string& cutoff) {
  // Index rows first (one transaction), then the files the ledger has for those slots: a crash
  // in between leaves ledger rows of gone slots, which the next prune or publish deletes.
  Pruned out;
  out.slots = impl_->index->prune_before(cutoff).second;
  out.files = collect_garbage();
  if (!out.slots.empty()) write_project();
  return out;
}

TileStore::Merged TileStore::merge_fragments() {
  const fs::path dir = fs::path(impl_->dir) / paths::kFragments;
  std::vector<std::pair<std::string, Shard>> fragments;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    Shard sh;
    char tail[8] = {0};
    const std::string name = e.path().filename().string();
    if (std::sscanf(name.c_str(), "shard-%d-of-%d.gpk%1s", &sh.index, &sh.count, tail) == 3 &&
        name == fs::path(paths::fragment(sh.index, sh.count)).filename().string())
      fragments.emplace_back(e.path().string(), sh);
  }
  std::sort(fragments.begin(), fragments.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  if (fragments.empty()) throw std::runtime_error("no shard fragments in " + dir.string());
  Merged out;
  for (const auto& [f, sh] : fragments) {
    // A shard still running holds its lock: merging now would miss its last units.
    const FileLock running(absolute(paths::fragment_lock(sh.index, sh.count)),
                           impl_->dir + " (shard " + sh.text() + ")");
    const long n = impl_->index->merge_fragment(f);
    out.fragments.emplace_back(f, n);
    out.units += n;
  }
  out.published = publish_complete_slots(0);
  // Fragments are removed only after their rows are committed to the index and the slots are
  // published: a crash before this point merges them again, harmlessly.
  for (const auto& [f, sh] : fragments) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(f + suffix, ec);
  }
  return out;
}

TileStore::Verified TileStore::verify() const {
  Verified out;
  const StoreIndex& index = *impl_->index;
  out.integrity = index.integrity_check();
  // What readers use (every published version's unit files), and what the next publish will
  // use (the units each slot expects).
  std::map<std::string, std::string> files;
  for (const auto& s : index.slot_states()) {
    for (const auto& [path, sha] : index.published_files(s.slot.id)) files.emplace(path, sha);
    for (const auto& u : index.expected_unit_rows(s.slot.id))
      for (const auto& r : u.rasters) files.emplace(r.path, r.sha256);
  }
  for (const auto& [path, sha] : files) {
    ++out.files;
    const std::string full = absolute(path);
    if (!fs::exists(full)) {
      out.problems.emplace_back(full, "missing");
    } else if (sha256_file(full) != sha) {
      out.problems.emplace_back(full, "checksum differs");
    }
  }
  return out;
}

}  // namespace canyon::store
