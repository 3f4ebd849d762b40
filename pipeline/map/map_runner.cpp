#include "map_runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "canyon/core/digest.hpp"
#include "canyon/core/error.hpp"
#include "map_inputs.hpp"
#include "map_layout.hpp"
#include "progress.hpp"
#include "qgis_project.hpp"
#include "tile_scene.hpp"
#include "unit_predictor.hpp"
#include "unit_variables.hpp"

namespace canyon::map {
namespace fs = std::filesystem;

namespace {

std::string hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

std::string inputs_json(const job::Job& job, const city::Terrain& ground) {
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
  if (!job.terrain.dem.empty()) add("terrain", {job.terrain.dem});
  // The ground_m band (and fixed altitudes) are in the city model's vertical reference; the
  // planner needs it (and the geoid) to write routes as ellipsoidal heights.
  // Where the ground came from: a flat ground nobody gave (no DEM, no elevations in the
  // sources, no ground_m) is an assumption, and mission files say altitudes relative to it.
  a.push_back({{"role", "ground"},
               {"vertical_reference", city::to_string(job.terrain.model_vertical)},
               {"geoid", job.terrain.geoid},
               {"source", city::to_string(ground.source())},
               {"given", job.terrain.ground_m.has_value()}});
  // The integrity bands' error model and budget: the planner's --alert-limit-m must be the
  // limit the availability band was counted against.
  if (job.integrity.enabled) {
    const job::Integrity& in = job.integrity;
    a.push_back({{"role", "integrity"},
                 {"path", job.error_model},
                 {"sha256", sha256_file(job.error_model)},
                 {"alert_limit_m", in.alert_limit_m},
                 {"p_hmi", in.budget.p_hmi},
                 {"p_fa", in.budget.p_fa},
                 {"p_sat", in.budget.p_sat},
                 {"p_const", in.budget.p_const}});
  }
  return a.dump();
}

// A slot's orbits: per satellite above the mask, its least precise source over the slot's
// epochs (gnss::OrbitSource is in order of precision) and the range of its records' ages.
std::vector<store::SlotOrbit> slot_orbits(const MapInputs& inputs, int slot,
                                          const std::string& id) {
  std::map<std::string, std::pair<store::SlotOrbit, gnss::OrbitSource>> by_sat;
  for (const EpochSky& e : inputs.epochs(slot)) {
    for (std::size_t s = 0; s < e.ids.size(); ++s) {
      const double age_h = e.age_s[s] / 3600.0;
      auto [it, fresh] = by_sat.try_emplace(e.ids[s]);
      auto& [o, worst] = it->second;
      if (fresh) o = {id, e.ids[s], "", 0, age_h, age_h}, worst = e.sources[s];
      worst = std::max(worst, e.sources[s]);
      ++o.epochs;
      o.age_min_h = std::min(o.age_min_h, age_h);
      o.age_max_h = std::max(o.age_max_h, age_h);
    }
  }
  std::vector<store::SlotOrbit> rows;
  for (auto& [_, entry] : by_sat) {
    entry.first.source = std::string(gnss::to_string(entry.second));
    rows.push_back(std::move(entry.first));
  }
  return rows;
}

// The job's grid, slots, heights and variables recorded in the store, and this run begun.
store::StoreRun define_run(store::TileStore& store, const job::Job& job, const MapLayout& layout,
                           const MapInputs& inputs) {
  try {
    store.define_grid(layout.grid_definition(), layout.tile_defs());
  } catch (const std::invalid_argument& e) {
    throw InputError(job.path, 0, e.what());
  }
  std::vector<store::SlotDef> slot_defs;
  for (const Slot& s : layout.slots()) {
    slot_defs.push_back({s.id, geo::format_iso8601(s.start), geo::format_iso8601(s.end),
                         static_cast<int>(s.epochs.size())});
  }
  store.define_slots(slot_defs);
  for (std::size_t k = 0; k < layout.slots().size(); ++k)
    store.set_slot_orbits(slot_defs[k].id,
                          slot_orbits(inputs, static_cast<int>(k), slot_defs[k].id));
  std::vector<store::HeightDef> height_defs;
  const bool above_ground = job.grid.heights_reference == job::HeightsReference::Ground;
  for (std::size_t h = 0; h < layout.heights().size(); ++h) {
    store::HeightDef d{static_cast<int>(h), layout.heights()[h].agl_m, layout.heights()[h].label,
                       std::string(spelling(job::kHeightsReferences, job.grid.heights_reference)),
                       std::nullopt};
    if (!above_ground) d.elevation_m = inputs.lowest_z(static_cast<int>(h));
    height_defs.push_back(d);
  }
  store.define_heights(height_defs);
  store.define_variables(unit_variables(job.integrity.enabled));

  store::RunInfo info;
  info.job_name = job.name;
  info.job_path = fs::absolute(job.path).string();
  info.job_hash = sha256_file(job.path);
  info.inputs_json = inputs_json(job, *inputs.model().terrain);
  info.shard = store.shard() ? store.shard()->text() : "";
  info.host = hostname();
  info.units_total = static_cast<long>(layout.units().size());
  return store.begin_run(info);
}

// Fingerprints of every unit: parameters, the slot's satellites, the tile's buildings, height.
std::vector<std::string> unit_fingerprints(const MapInputs& inputs, const MapLayout& layout) {
  const auto tile_defs = layout.tile_defs();
  std::vector<std::string> tile_digest;
  for (const auto& t : tile_defs)
    tile_digest.push_back(tile_buildings_digest(inputs.model(), t, inputs.halo_m()));
  std::vector<std::string> out;
  for (const UnitRef& u : layout.units()) {
    const auto& t = tile_defs[static_cast<std::size_t>(u.tile)];
    Sha256 d;
    d.update_field(inputs.parameters_digest()).update_field(inputs.slot_digest(u.slot));
    d.update_field(tile_digest[static_cast<std::size_t>(u.tile)]);
    d.update_int(t.tx).update_int(t.ty).update_int(t.nx).update_int(t.ny);
    // The receivers' elevations: the height and the ground under the tile.
    const auto e = inputs.layer_elevations(
        layout.layer(layout.tiles()[static_cast<std::size_t>(u.tile)], 0), u.height);
    for (double z : e.z) d.update_double(z);
    out.push_back(d.hex());
  }
  return out;
}

std::string unit_name(const MapLayout& layout, const UnitRef& u) {
  const auto key = layout.key(u);
  return key.slot + " " + layout.heights()[static_cast<std::size_t>(u.height)].label + " tile " +
         std::to_string(key.tx) + "," + std::to_string(key.ty);
}

// This run's share of the units, minus those the store holds up to date.
std::vector<std::size_t> units_to_compute(const store::TileStore& store, const MapLayout& layout,
                                          const std::vector<std::string>& fingerprint,
                                          const MapOptions& o, Reporter& reporter,
                                          MapOutcome& out) {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < layout.units().size(); ++k) {
    if (o.shard && static_cast<int>(k % static_cast<std::size_t>(o.shard->count)) != o.shard->index)
      continue;
    ++out.units_total;
    const UnitRef& u = layout.units()[k];
    if (!o.force) {
      std::string why;
      if (store.reusable_unit(layout.key(u), fingerprint[k], o.verify, why)) {
        ++out.reused;
        continue;
      }
      if (!why.empty()) reporter.info("recomputing " + unit_name(layout, u) + ": " + why);
    }
    todo.push_back(k);
  }
  return todo;
}

// Computes the units `todo`, writing each as it is done. Stops early when asked to.
void compute_units(store::TileStore& store, const MapInputs& inputs, const MapLayout& layout,
                   const job::Job& job, const std::vector<std::size_t>& todo,
                   const std::vector<std::string>& fingerprint, long run, Reporter& reporter,
                   MapOutcome& out) {
  const city::ContactMethod cp_method = job.contact.method;
  const auto tile_defs = layout.tile_defs();
  double todo_cells = 0;
  for (std::size_t k : todo) {
    const auto& t = layout.tiles()[static_cast<std::size_t>(layout.units()[k].tile)];
    todo_cells += static_cast<double>(t.nx) * t.ny;
  }
  Progress progress("canyon map", todo_cells, static_cast<long>(todo.size()), reporter);
  std::unique_ptr<TileScene> scene;
  int scene_tile = -1;
  for (std::size_t k : todo) {
    if (progress.stop_requested()) {
      out.interrupted = true;
      break;
    }
    const UnitRef& u = layout.units()[k];
    const auto& t = layout.tiles()[static_cast<std::size_t>(u.tile)];
    const auto tu = std::chrono::steady_clock::now();
    try {
      if (scene_tile != u.tile) {
        scene.reset();
        const store::TileDef& td = tile_defs[static_cast<std::size_t>(u.tile)];
        scene = std::make_unique<TileScene>(inputs.model(), td, inputs.halo_m(),
                                            inputs.terrain_occlusion(td));
        scene_tile = u.tile;
      }
      const UnitResult r = predict_unit(inputs, layout, *scene, u, cp_method);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - tu).count();
      write_unit(store, layout, u, fingerprint[k], r, run, secs);
      ++out.computed;
      out.pairs += r.pairs;
      out.trace_s += r.trace_s;
      out.predict_s += r.predict_s;
      out.hpl_computed += r.hpl_computed;
      out.hpl_reused += r.hpl_reused;
      out.cells_computed += static_cast<double>(r.cols) * r.rows;
    } catch (const std::exception& e) {
      ++out.failed;
      reporter.warn("unit " + unit_name(layout, u) + " failed: " + e.what());
    }
    progress.advance(static_cast<double>(t.nx) * t.ny);
  }
  progress.finish();
}

}  // namespace

MapOutcome run_map(const job::Job& job, const MapOptions& o, Reporter& reporter) {
  const auto t0 = std::chrono::steady_clock::now();
  MapOutcome out;
  const MapLayout layout(job);
  reporter.info("loading buildings and navigation");
  const MapInputs inputs(job, layout);

  store::TileStore store = store::TileStore::open_writer(
      o.store_override.empty() ? job.store : o.store_override, o.shard);
  store.set_decorations(gis::qgis_decorations());
  out.store = store.dir();
  out.index = store.index_file();
  if (const long died = store.died_runs())
    reporter.warn(std::to_string(died) +
                  " earlier run(s) of this store ended without finishing (killed?): resuming");
  if (const std::size_t strays = store.remove_stray_parts())
    reporter.info("removed " + std::to_string(strays) +
                  " unfinished file(s) of an interrupted run");
  store::StoreRun run = define_run(store, job, layout, inputs);
  const std::vector<std::string> fingerprint = unit_fingerprints(inputs, layout);
  {
    std::vector<std::pair<store::UnitKey, std::string>> expected;
    for (std::size_t k = 0; k < layout.units().size(); ++k)
      expected.emplace_back(layout.key(layout.units()[k]), fingerprint[k]);
    run.expect(expected);
  }

  const std::vector<std::size_t> todo =
      units_to_compute(store, layout, fingerprint, o, reporter, out);
  if (todo.empty()) {
    reporter.info("all " + std::to_string(out.units_total) +
                  " units are up to date with their inputs: nothing to compute");
  } else {
    reporter.info(std::to_string(todo.size()) + " of " + std::to_string(out.units_total) +
                  " units to compute (" + std::to_string(out.reused) + " up to date), halo " +
                  std::to_string(std::lround(inputs.halo_m())) + " m");
  }
  compute_units(store, inputs, layout, job, todo, fingerprint, run.id(), reporter, out);

  const std::string status = out.interrupted ? "interrupted" : out.failed ? "failed" : "done";
  run.finish(status, out.computed, out.reused, out.failed,
             out.interrupted ? "interrupted; re-run to resume" : "");
  if (!o.shard && !out.interrupted) out.slots_published = store.publish_complete_slots(run.id());
  for (const auto& problem : store.cleanup_problems()) reporter.warn(problem);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace canyon::map
