#include "canyon/store/tile_store.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "canyon/core/digest.hpp"
#include "canyon/store/durable_file.hpp"
#include "store_paths.hpp"

namespace canyon::store {
namespace fs = std::filesystem;

struct TileStore::Impl {
  std::string dir;
  std::optional<Shard> shard;
  std::unique_ptr<StoreIndex> index;
  std::unique_ptr<StoreIndex> main;  // shards: the main index's snapshot
  std::shared_ptr<const StoreDecorations> decorations;
};

TileStore::TileStore() : impl_(std::make_unique<Impl>()) {}
TileStore::~TileStore() = default;
TileStore::TileStore(TileStore&&) noexcept = default;
TileStore& TileStore::operator=(TileStore&&) noexcept = default;

namespace {
std::string normalised(const std::string& dir) {
  return fs::absolute(dir).lexically_normal().string();
}
}  // namespace

namespace {
void require_store(const std::string& dir, const std::string& index) {
  if (!fs::exists(index)) throw std::runtime_error(dir + ": not a canyon store (no index.gpkg)");
}
}  // namespace

TileStore TileStore::open(const std::string& dir) {
  TileStore s;
  s.impl_->dir = normalised(dir);
  const std::string index = s.absolute(paths::kIndex);
  require_store(dir, index);
  s.impl_->index = std::make_unique<StoreIndex>(index);
  return s;
}

TileStore TileStore::open_writer(const std::string& dir, std::optional<Shard> shard, bool create) {
  TileStore s;
  s.impl_->dir = normalised(dir);
  s.impl_->shard = shard;
  const std::string main = s.absolute(paths::kIndex);
  // A folder that only has shard fragments yet (an array job before its merge) is a store too.
  if (!create && !fs::is_directory(s.absolute(paths::kFragments))) require_store(dir, main);
  fs::create_directories(s.impl_->dir);
  if (shard) {
    s.impl_->index =
        std::make_unique<StoreIndex>(s.absolute(paths::fragment(shard->index, shard->count)));
    // Shards only read the main index (to reuse its units), as a lock-free snapshot: the shards
    // of an array job may run on many nodes over a network filesystem.
    if (fs::exists(main)) s.impl_->main = std::make_unique<StoreIndex>(StoreIndex::snapshot(main));
  } else {
    s.impl_->index = std::make_unique<StoreIndex>(main);
  }
  return s;
}

const std::string& TileStore::dir() const {
  return impl_->dir;
}
const std::optional<Shard>& TileStore::shard() const {
  return impl_->shard;
}
StoreIndex& TileStore::index() {
  return *impl_->index;
}
const StoreIndex& TileStore::index() const {
  return *impl_->index;
}
const StoreIndex* TileStore::main_index() const {
  return impl_->main.get();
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
  return (fs::path(impl_->dir) / relative).string();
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
  return store::remove_stray_parts(impl_->dir);
}

long TileStore::publish_complete_slots(long run_id) {
  StoreIndex& index = *impl_->index;
  long published = 0;
  const auto run_start = fs::file_time_type::clock::now();
  // Raster rows do not change while slots are published: read the referenced set once.
  std::set<std::string> referenced;
  for (const auto& p : index.referenced_paths()) referenced.insert(p);
  std::map<int, std::string> labels;
  for (const auto& h : index.heights()) labels[h.idx] = h.label;
  std::map<std::string, std::string> descriptions;
  for (const auto& v : index.variables()) descriptions[v.name] = v.name + ": " + v.description;
  for (const SlotState& st : index.slot_states()) {
    if (!st.needs_publish()) continue;
    // Sources per (height, variable), in tile order.
    std::map<std::pair<int, std::string>, std::vector<std::string>> sources;
    std::map<std::pair<int, std::string>, int> band;
    for (const auto& u : index.expected_unit_rows(st.slot.id)) {
      for (const auto& r : u.rasters) {
        sources[{u.key.height, r.variable}].push_back(absolute(r.path));
        band[{u.key.height, r.variable}] = r.band;
      }
    }
    // Readers get mosaics of this version only (mosaics/<slot>/v<version>/...: immutable, as
    // the tiles they point at), so a reader never mixes two versions of a slot; people get the
    // stable mosaics/<slot>/<height>/<variable>.vrt, rewritten in place, with its style.
    std::vector<MosaicRow> mosaics;
    for (const auto& [k, files] : sources) {
      const std::string& label = labels.at(k.first);
      const std::string versioned =
          paths::versioned_mosaic(st.slot.id, st.version, label, k.second);
      const std::string stable = paths::stable_mosaic(st.slot.id, label, k.second);
      const auto d = descriptions.find(k.second);
      const std::string description = d == descriptions.end() ? k.second : d->second;
      for (const std::string& rel : {versioned, stable})
        write_vrt_mosaic(absolute(rel), files, band[k], description);
      if (impl_->decorations) {
        const std::string style = impl_->decorations->mosaic_style(k.second);
        if (!style.empty())
          write_file_durably(fs::path(absolute(stable)).replace_extension(".qml").string(), style);
      }
      mosaics.push_back({k.first, k.second, versioned});
    }
    index.publish(st.slot.id, st.version, run_id, mosaics);
    // Earlier versions' mosaics: a reader still on one retries on the new version (see
    // planner::load_slot_layers).
    const std::string current = paths::version_dir(st.version);
    std::error_code vec;
    for (const auto& e :
         fs::directory_iterator(fs::path(impl_->dir) / paths::kMosaics / st.slot.id, vec)) {
      const std::string n = e.path().filename().string();
      if (e.is_directory() && paths::is_version_dir(n) && n != current)
        fs::remove_all(e.path(), vec);
    }
    ++published;
    // Files of this slot no unit references any more (superseded versions), older than this
    // publish: a concurrent shard's fresh files are newer and stay.
    const fs::path slot_dir = fs::path(impl_->dir) / paths::kRasters / st.slot.id;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(slot_dir, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
      if (!it->is_regular_file()) continue;
      const std::string rel = fs::relative(it->path(), impl_->dir).string();
      if (!referenced.count(rel) && it->last_write_time() < run_start) fs::remove(it->path(), ec);
    }
  }
  if (index.grid_key() && (published > 0 || !fs::exists(project_file()))) write_project();
  return published;
}

void TileStore::write_project() const {
  if (!impl_->decorations || !impl_->index->grid_key()) return;
  write_file_durably(project_file(), impl_->decorations->project(*this));
}

std::vector<std::string> TileStore::slots_ending_before(const std::string& cutoff) const {
  std::vector<std::string> out;
  for (const auto& s : impl_->index->slot_states())
    if (s.slot.end_utc <= cutoff) out.push_back(s.slot.id);
  return out;
}

TileStore::Pruned TileStore::prune_before(const std::string& cutoff) {
  // Index rows first (one transaction), then the files: a crash in between leaves only
  // unreferenced files, which the next prune or publish removes.
  const auto [files, slots] = impl_->index->prune_before(cutoff);
  Pruned out;
  out.slots = slots;
  std::error_code ec;
  for (const auto& p : files) out.files += fs::remove(absolute(p), ec) ? 1 : 0;
  for (const auto& s : slots) {
    fs::remove_all(fs::path(impl_->dir) / paths::kRasters / s, ec);
    fs::remove_all(fs::path(impl_->dir) / paths::kMosaics / s, ec);
  }
  if (!slots.empty()) write_project();
  return out;
}

TileStore::Merged TileStore::merge_fragments() {
  const fs::path dir = fs::path(impl_->dir) / paths::kFragments;
  std::vector<std::string> fragments;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".gpkg") fragments.push_back(e.path().string());
  std::sort(fragments.begin(), fragments.end());
  if (fragments.empty()) throw std::runtime_error("no shard fragments in " + dir.string());
  Merged out;
  for (const auto& f : fragments) {
    const long n = impl_->index->merge_fragment(f);
    out.fragments.emplace_back(f, n);
    out.units += n;
  }
  out.published = publish_complete_slots(0);
  // Fragments are removed only after their rows are committed to the index and the slots are
  // published: a crash before this point merges them again, harmlessly.
  for (const auto& f : fragments) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(f + suffix, ec);
  }
  return out;
}

TileStore::Verified TileStore::verify() const {
  Verified out;
  out.integrity = impl_->index->integrity_check();
  std::set<std::string> seen;
  for (const auto& s : impl_->index->slot_states()) {
    for (const auto& u : impl_->index->expected_unit_rows(s.slot.id)) {
      for (const auto& r : u.rasters) {
        if (!seen.insert(r.path).second) continue;
        ++out.files;
        const std::string full = absolute(r.path);
        if (!fs::exists(full)) {
          out.problems.emplace_back(full, "missing");
        } else if (sha256_file(full) != r.sha256) {
          out.problems.emplace_back(full, "checksum differs");
        }
      }
    }
  }
  return out;
}

}  // namespace canyon::store
