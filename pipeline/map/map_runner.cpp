#include "map_runner.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "canyon/core/digest.hpp"
#include "canyon/core/error.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/store_index.hpp"
#include "map_inputs.hpp"
#include "map_layout.hpp"
#include "progress.hpp"
#include "qgis_project.hpp"
#include "qgis_style.hpp"
#include "tile_scene.hpp"
#include "unit_predictor.hpp"

namespace canyon::map {
namespace fs = std::filesystem;

namespace {

struct Variable {
  const char* name;
  const char* unit;
  const char* description;
  int band;  // in the unit's Float32 file; 0 = the mask file
};

const Variable kVariables[] = {
    {"error_max_m", "m", "worst horizontal positioning error over the slot's epochs", 1},
    {"error_mean_m", "m", "mean horizontal positioning error over the slot's epochs with a fix", 2},
    {"cp", "", "contact points: buildings whose walls are within the worst error radius", 3},
    {"n_sats_used", "", "fewest satellites used in a fix over the slot's epochs", 4},
    {"hdop", "", "worst HDOP over the slot's epochs", 5},
    {"mask", "",
     "bit flags: 1 obstacle (inside a building), 2 no fix at any epoch, "
     "4 no fix at some epochs",
     0},
};

std::string hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

std::string inputs_json(const job::Job& job) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  auto add = [&](const std::string& role, const std::vector<std::string>& files) {
    for (const auto& f : files) {
      std::error_code ec;
      const auto bytes = fs::file_size(f, ec);
      a.push_back(
          {{"role", role}, {"path", f}, {"sha256", sha256_file(f)}, {"bytes", ec ? 0 : bytes}});
    }
  };
  add("buildings", job.building_files);
  add("navigation", job.navigation_files);
  return a.dump();
}

store::RasterRow stats_row(const Variable& v, const std::string& path, const std::string& sha,
                           const std::vector<float>& values) {
  store::RasterRow r;
  r.variable = v.name;
  r.path = path;
  r.band = v.band == 0 ? 1 : v.band;
  r.sha256 = sha;
  double lo = INFINITY, hi = -INFINITY, sum = 0;
  long n = 0;
  for (float x : values) {
    if (x == kNoData) continue;
    lo = std::min(lo, static_cast<double>(x));
    hi = std::max(hi, static_cast<double>(x));
    sum += x;
    ++n;
  }
  r.valid_cells = n;
  if (n) r.min = lo, r.max = hi, r.mean = sum / static_cast<double>(n);
  return r;
}

// True when every file of the unit exists with its recorded checksum (or at least exists when
// not verifying).
bool unit_files_ok(const std::string& store_dir, const store::UnitRow& u, bool verify,
                   std::string& why) {
  std::map<std::string, std::string> files;
  for (const auto& r : u.rasters) files[r.path] = r.sha256;
  if (files.empty()) {
    why = "no raster rows";
    return false;
  }
  for (const auto& [path, sha] : files) {
    const std::string full = (fs::path(store_dir) / path).string();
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

store::UnitRow write_unit(const std::string& store_dir, const MapLayout& layout, const UnitRef& u,
                          const std::string& fp, const UnitResult& r, long run, double seconds) {
  const Tile& t = layout.tiles()[static_cast<std::size_t>(u.tile)];
  store::RasterGrid g;
  g.crs_wkt = layout.area().crs_wkt;
  g.pixel = layout.resolution();
  g.left = layout.area().origin_x + static_cast<double>(t.col0) * g.pixel;
  g.top = layout.area().origin_y + static_cast<double>(t.row0 + t.ny) * g.pixel;
  g.cols = r.cols;
  g.rows = r.rows;
  const std::string raster = layout.raster_path(u, fp), mask = layout.mask_path(u, fp);
  const std::vector<const std::vector<float>*> values = {&r.error_max_m, &r.error_mean_m, &r.cp,
                                                         &r.n_sats_used, &r.hdop};
  std::vector<store::FloatBand> bands;
  for (std::size_t b = 0; b < values.size(); ++b) {
    bands.push_back(
        {kVariables[b].name, kVariables[b].unit, kVariables[b].description, values[b]->data()});
  }
  store::write_float_cog((fs::path(store_dir) / raster).string(), g, bands, kNoData);
  store::write_mask_cog((fs::path(store_dir) / mask).string(), g, "mask", r.mask.data(),
                        {"obstacle: inside a building at this height", "no fix at any epoch",
                         "no fix at some epochs"});
  const std::string raster_sha = sha256_file((fs::path(store_dir) / raster).string());
  const std::string mask_sha = sha256_file((fs::path(store_dir) / mask).string());
  store::UnitRow row;
  row.key = layout.key(u);
  row.fingerprint = fp;
  row.run_id = run;
  row.created_at = store::utc_now_iso8601();
  row.compute_s = seconds;
  row.cells = static_cast<long>(r.cols) * r.rows;
  row.obstacle_cells = r.obstacle_cells;
  row.nofix_cells = r.nofix_cells;
  for (std::size_t b = 0; b < values.size(); ++b)
    row.rasters.push_back(stats_row(kVariables[b], raster, raster_sha, *values[b]));
  std::vector<float> mask_values(r.mask.begin(), r.mask.end());
  row.rasters.push_back(stats_row(kVariables[5], mask, mask_sha, mask_values));
  return row;
}

}  // namespace

std::string mosaic_version_dir(const std::string& version) {
  return "v" + version.substr(0, 12);
}

bool is_mosaic_version_dir(const std::string& name) {
  return name.size() == 13 && name[0] == 'v' &&
         name.find_first_not_of("0123456789abcdef", 1) == std::string::npos;
}

std::string stable_mosaic_path(const std::string& path) {
  // mosaics/<slot>/v<version>/<height>/<variable>.vrt -> mosaics/<slot>/<height>/<variable>.vrt
  const fs::path p(path);
  std::vector<std::string> parts;
  for (const auto& c : p) parts.push_back(c.string());
  if (parts.size() == 5 && parts[0] == "mosaics" && is_mosaic_version_dir(parts[2]))
    return (fs::path(parts[0]) / parts[1] / parts[3] / parts[4]).string();
  return path;
}

std::string index_path(const std::string& store_dir) {
  return (fs::path(store_dir) / "index.gpkg").string();
}

std::string fragment_path(const std::string& store_dir, const Shard& s) {
  return (fs::path(store_dir) / "fragments" /
          ("shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) + ".gpkg"))
      .string();
}

long publish_complete_slots(const std::string& store_dir, long run_id) {
  store::StoreIndex index(index_path(store_dir));
  long published = 0;
  const auto run_start = fs::file_time_type::clock::now();
  // Raster rows do not change while slots are published: read the referenced set once.
  std::set<std::string> referenced;
  for (const auto& p : index.referenced_paths()) referenced.insert(p);
  for (const store::SlotState& st : index.slot_states()) {
    if (!st.needs_publish()) continue;
    const auto rows = index.expected_unit_rows(st.slot.id);
    // Sources per (height, variable), in tile order.
    std::map<std::pair<int, std::string>, std::vector<std::string>> sources;
    std::map<std::pair<int, std::string>, int> band;
    std::map<int, std::string> height_dir;
    for (const auto& u : rows) {
      for (const auto& r : u.rasters) {
        sources[{u.key.height, r.variable}].push_back((fs::path(store_dir) / r.path).string());
        band[{u.key.height, r.variable}] = r.band;
        height_dir[u.key.height] = fs::path(r.path).parent_path().filename().string();
      }
    }
    // Readers get mosaics of this version only (mosaics/<slot>/v<version>/...: immutable, as
    // the tiles they point at), so a reader never mixes two versions of a slot; people get the
    // stable mosaics/<slot>/<height>/<variable>.vrt, rewritten in place, with its QGIS style.
    const std::string current = mosaic_version_dir(st.version);
    const std::string version_dir = "mosaics/" + st.slot.id + "/" + current;
    std::vector<store::MosaicRow> mosaics;
    for (const auto& [k, files] : sources) {
      const std::string name = height_dir[k.first] + "/" + k.second + ".vrt";
      const std::string stable = "mosaics/" + st.slot.id + "/" + name;
      const std::string versioned = version_dir + "/" + name;
      std::string description = k.second;
      for (const auto& v : kVariables)
        if (k.second == v.name) description = std::string(v.name) + ": " + v.description;
      for (const std::string& rel : {versioned, stable})
        store::write_vrt_mosaic((fs::path(store_dir) / rel).string(), files, band[k], description);
      // QGIS applies <name>.qml next to <name>.vrt as the layer's default style.
      const std::string style = qgis_style(k.second);
      if (!style.empty()) {
        store::write_file_durably((fs::path(store_dir) / stable).replace_extension(".qml").string(),
                                  style);
      }
      mosaics.push_back({k.first, k.second, versioned});
    }
    index.publish(st.slot.id, st.version, run_id, mosaics);
    // Earlier versions' mosaics: a reader still on one retries on the new version (see
    // planner::load_slot_layers).
    std::error_code vec;
    for (const auto& e :
         fs::directory_iterator(fs::path(store_dir) / "mosaics" / st.slot.id, vec)) {
      const std::string n = e.path().filename().string();
      if (e.is_directory() && is_mosaic_version_dir(n) && n != current)
        fs::remove_all(e.path(), vec);
    }
    ++published;
    // Files of this slot no unit references any more (superseded versions), older than this
    // publish: a concurrent shard's fresh files are newer and stay.
    const fs::path slot_dir = fs::path(store_dir) / "rasters" / st.slot.id;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(slot_dir, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
      if (!it->is_regular_file()) continue;
      const std::string rel = fs::relative(it->path(), store_dir).string();
      if (!referenced.count(rel) && it->last_write_time() < run_start) fs::remove(it->path(), ec);
    }
  }
  if (index.grid_key() && (published > 0 || !fs::exists(qgis_project_path(store_dir)))) {
    write_qgis_project(store_dir);
  }
  return published;
}

MapOutcome run_map(const job::Job& job, const MapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  MapOutcome out;
  // Absolute, so paths written into mosaics and logs do not depend on the working directory.
  const std::string store_dir =
      fs::absolute(o.store_override.empty() ? job.store : o.store_override)
          .lexically_normal()
          .string();
  out.store = store_dir;
  const MapLayout layout(job);
  std::cerr << "canyon map: loading buildings and navigation\n";
  const MapInputs inputs(job, layout);
  const city::ContactMethod cp_method = city::contact_method_from_string(job.contact.method);

  fs::create_directories(store_dir);
  const std::size_t strays = store::remove_stray_parts(store_dir);
  if (strays)
    std::cerr << "canyon map: removed " << strays << " unfinished file(s) of an interrupted run\n";

  // Index: the store's, or this shard's fragment (merged later by `canyon store merge`).
  out.index = o.shard ? fragment_path(store_dir, *o.shard) : index_path(store_dir);
  store::StoreIndex index(out.index);
  std::optional<store::StoreIndex> main_index;
  // Shards only read the main index (to reuse its units), as a lock-free snapshot: shards of an
  // array job may run on many nodes over a network filesystem.
  if (o.shard && fs::exists(index_path(store_dir)))
    main_index.emplace(store::StoreIndex::snapshot(index_path(store_dir)));
  try {
    index.define_grid(layout.grid_definition(), layout.tile_defs());
    if (main_index) main_index->define_grid(layout.grid_definition(), layout.tile_defs());
  } catch (const std::invalid_argument& e) {
    throw InputError(job.path, 0, e.what());
  }
  std::vector<store::SlotDef> slot_defs;
  for (const Slot& s : layout.slots()) {
    slot_defs.push_back({s.id, geo::format_iso8601(s.start), geo::format_iso8601(s.end),
                         static_cast<int>(s.epochs.size())});
  }
  index.define_slots(slot_defs);
  std::vector<store::HeightDef> height_defs;
  for (std::size_t h = 0; h < layout.heights().size(); ++h)
    height_defs.push_back(
        {static_cast<int>(h), layout.heights()[h].agl_m, layout.heights()[h].label});
  index.define_heights(height_defs);

  store::RunInfo info;
  info.job_name = job.name;
  info.job_path = fs::absolute(job.path).string();
  info.job_hash = sha256_file(job.path);
  info.inputs_json = inputs_json(job);
  info.shard = o.shard ? o.shard->text() : "";
  info.host = hostname();
  info.units_total = static_cast<long>(layout.units().size());
  const long run = index.begin_run(info);

  // Fingerprints of every unit: parameters, the slot's satellites, the tile's buildings, height.
  const auto tile_defs = layout.tile_defs();
  std::vector<std::string> tile_digest;
  for (const auto& t : tile_defs)
    tile_digest.push_back(tile_buildings_digest(inputs.model(), t, inputs.halo_m()));
  std::vector<std::pair<store::UnitKey, std::string>> expected;
  std::vector<std::string> fingerprint;
  for (const UnitRef& u : layout.units()) {
    const auto& t = tile_defs[static_cast<std::size_t>(u.tile)];
    Sha256 d;
    d.update_field(inputs.parameters_digest()).update_field(inputs.slot_digest(u.slot));
    d.update_field(tile_digest[static_cast<std::size_t>(u.tile)]);
    d.update_int(t.tx).update_int(t.ty).update_int(t.nx).update_int(t.ny);
    d.update_double(inputs.layer_z(u.height));
    fingerprint.push_back(d.hex());
    expected.emplace_back(layout.key(u), fingerprint.back());
  }
  index.set_expected(run, expected);

  // This run's share, minus what is already there.
  std::vector<std::size_t> todo;
  double todo_cells = 0;
  for (std::size_t k = 0; k < layout.units().size(); ++k) {
    if (o.shard && static_cast<int>(k % static_cast<std::size_t>(o.shard->count)) != o.shard->index)
      continue;
    ++out.units_total;
    const UnitRef& u = layout.units()[k];
    if (!o.force) {
      bool fresh = false;
      for (const store::StoreIndex* idx : {&index, main_index ? &*main_index : nullptr}) {
        if (!idx || fresh) continue;
        const auto row = idx->unit(layout.key(u));
        if (!row || row->fingerprint != fingerprint[k]) continue;
        std::string why;
        if (unit_files_ok(store_dir, *row, o.verify, why)) {
          fresh = true;
        } else {
          std::cerr << "canyon map: recomputing " << row->key.slot << " "
                    << layout.heights()[static_cast<std::size_t>(u.height)].label << " tile "
                    << row->key.tx << "," << row->key.ty << ": " << why << '\n';
        }
      }
      if (fresh) {
        ++out.reused;
        continue;
      }
    }
    todo.push_back(k);
    const auto& t = layout.tiles()[static_cast<std::size_t>(u.tile)];
    todo_cells += static_cast<double>(t.nx) * t.ny;
  }
  if (todo.empty()) {
    std::cerr << "canyon map: all " << out.units_total
              << " units are up to date with their inputs: nothing to compute\n";
  } else {
    std::cerr << "canyon map: " << todo.size() << " of " << out.units_total << " units to compute ("
              << out.reused << " up to date), halo " << std::lround(inputs.halo_m()) << " m\n";
  }

  Progress progress("canyon map", todo_cells, static_cast<long>(todo.size()), o.progress);
  std::unique_ptr<TileScene> scene;
  int scene_tile = -1;
  for (std::size_t k : todo) {
    if (o.interrupt && o.interrupt->load()) {
      out.interrupted = true;
      break;
    }
    const UnitRef& u = layout.units()[k];
    const auto tu = std::chrono::steady_clock::now();
    try {
      if (scene_tile != u.tile) {
        scene.reset();
        scene = std::make_unique<TileScene>(
            inputs.model(), tile_defs[static_cast<std::size_t>(u.tile)], inputs.halo_m());
        scene_tile = u.tile;
      }
      const UnitResult r = predict_unit(inputs, layout, *scene, u, cp_method);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - tu).count();
      index.put_unit(write_unit(store_dir, layout, u, fingerprint[k], r, run, secs));
      ++out.computed;
      out.pairs += r.pairs;
      out.cells_computed += static_cast<double>(r.cols) * r.rows;
      progress.advance(static_cast<double>(r.cols) * r.rows);
    } catch (const std::exception& e) {
      ++out.failed;
      const auto key = layout.key(u);
      std::cerr << "\ncanyon map: unit " << key.slot << " "
                << layout.heights()[static_cast<std::size_t>(u.height)].label << " tile " << key.tx
                << "," << key.ty << " failed: " << e.what() << '\n';
      const auto& t = layout.tiles()[static_cast<std::size_t>(u.tile)];
      progress.advance(static_cast<double>(t.nx) * t.ny);
    }
  }
  progress.finish();

  const std::string status = out.interrupted ? "interrupted" : out.failed ? "failed" : "done";
  index.finish_run(run, status, out.computed, out.reused, out.failed,
                   out.interrupted ? "interrupted; re-run to resume" : "");
  if (!o.shard && !out.interrupted) out.slots_published = publish_complete_slots(store_dir, run);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace canyon::map
