// canyon plan: batch route planning over a store's published slots.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "canyon/core/error.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/plan/potential_field.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/store_index.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "departure_window.hpp"
#include "manifest.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"

namespace canyon::cli {
namespace {
namespace fs = std::filesystem;

struct PlanFlags {
  std::string store, manifest, planner = "all", out = "plan-out", heuristic = "octile";
  double ka = 0.7, mu = 3.7, clearance_m = 0;
  int shared_tree_min = 8;
  int landmarks = 8;  // a full Dijkstra costs about as much as several A* searches
  bool per_metre = false;
  bool smooth = false;
  bool plan_3d = false;
  double max_memory_mb = 0;
};

// A CSV field in double quotes, inner quotes doubled (RFC 4180): reasons quote file names.
std::string csv_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

int run_plan(const PlanFlags& f) {
  std::vector<planner::Request> requests;
  try {
    requests = planner::read_manifest(f.manifest);
  } catch (const InputError& e) {
    std::cerr << "canyon plan: error: " << e.what() << '\n';
    return kExitBadInput;
  }
  planner::PlannerOptions o;
  o.ka = f.ka;
  o.mu = f.mu;
  o.per_metre = f.per_metre;
  o.heuristic = f.heuristic == "paper" ? plan::Heuristic::Manhattan : plan::Heuristic::Octile;
  if (f.planner != "all") o.planners = {f.planner};
  o.smooth = f.smooth;
  o.plan_3d = f.plan_3d;
  planner::LayerOptions lo;
  lo.clearance_m = f.clearance_m;
  lo.max_bytes = f.max_memory_mb * 1e6;

  // Departure windows: one candidate request per published slot in the window.
  std::vector<store::SlotState> slot_states;
  if (std::any_of(requests.begin(), requests.end(),
                  [](const planner::Request& r) { return r.departure_end_utc.has_value(); })) {
    try {
      slot_states = store::StoreIndex((fs::path(f.store) / "index.gpkg").string()).slot_states();
    } catch (const std::exception& e) {
      std::cerr << "canyon plan: error: " << f.store << ": " << e.what() << '\n';
      return kExitBadInput;
    }
  }
  const planner::DepartureExpansion expansion =
      planner::expand_departure_windows(requests, slot_states);
  const std::size_t manifest_size = requests.size();
  requests = expansion.requests;

  // Slots: loaded once each; a request whose departure has no published slot fails alone.
  std::map<std::string, std::shared_ptr<planner::SlotLayers>> by_slot;
  std::map<std::string, std::vector<std::vector<float>>> distances;
  std::vector<std::shared_ptr<planner::SlotLayers>> slot_of(requests.size());
  std::vector<planner::Endpoints> ends(requests.size());
  // WGS 84 <-> the store's CRS, made once per slot (PROJ transformations are costly to create).
  struct Transforms {
    std::unique_ptr<geo::CoordinateTransform> to_grid, to_wgs;
  };
  std::map<std::string, Transforms> transforms;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    planner::Request& r = requests[i];
    if (!r.error.empty()) continue;
    std::shared_ptr<planner::SlotLayers> layers;
    for (const auto& [id, s] : by_slot)
      if (s->start_utc <= r.departure_utc && r.departure_utc < s->end_utc) layers = s;
    if (!layers) {
      try {
        layers = std::make_shared<planner::SlotLayers>(
            planner::load_slot_layers(f.store, r.departure_utc, lo));
        by_slot[layers->slot_id] = layers;
        const geo::Crs grid_crs = geo::Crs::from_user_input(layers->crs_wkt);
        transforms[layers->slot_id] = {
            std::make_unique<geo::CoordinateTransform>(geo::Crs::wgs84(), grid_crs),
            std::make_unique<geo::CoordinateTransform>(grid_crs, geo::Crs::wgs84())};
        auto& d = distances[layers->slot_id];
        if (std::find(o.planners.begin(), o.planners.end(), "potential") != o.planners.end())
          for (const auto& l : layers->layers) d.push_back(plan::obstacle_distance(l.grid));
        else
          d.resize(layers->layers.size());
      } catch (const std::exception& e) {
        r.error = r.where + ": " + e.what();
        continue;
      }
    }
    slot_of[i] = layers;
    try {
      const geo::CoordinateTransform& to_grid = *transforms.at(layers->slot_id).to_grid;
      const geo::XY s = to_grid.apply({r.start_lon, r.start_lat});
      const geo::XY d = to_grid.apply({r.dest_lon, r.dest_lat});
      ends[i] = {s.x, s.y, d.x, d.y};
    } catch (const std::exception& e) {
      r.error = r.where + ": " + e.what();
    }
  }

  // Depots: one shortest-path tree per shared endpoint, layer and planner.
  std::map<std::string, planner::SharedTrees> trees;
  for (const auto& [id, layers] : by_slot) {
    std::vector<const planner::Request*> rs;
    std::vector<planner::Endpoints> es;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      if (slot_of[i] == layers && requests[i].error.empty()) {
        rs.push_back(&requests[i]);
        es.push_back(ends[i]);
      }
    }
    trees[id].build(*layers, rs, es, o, f.shared_tree_min);
    // Landmarks pay off from a few dozen searches per layer on.
    if (rs.size() >= 32) trees[id].build_landmarks(*layers, rs, o, f.landmarks);
    if (trees[id].size())
      std::fprintf(stderr, "canyon plan: slot %s: %zu shortest-path trees for shared endpoints\n",
                   id.c_str(), trees[id].size());
  }

  std::vector<planner::RequestResult> results(requests.size());
  const long n = static_cast<long>(requests.size());
#pragma omp parallel
  {
    plan::Searcher searcher;  // one per thread: its buffers are reused between requests
#pragma omp for schedule(dynamic, 1)
    for (long i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      static const planner::SlotLayers empty;
      static const std::vector<std::vector<float>> none;
      const auto& layers = slot_of[k] ? *slot_of[k] : empty;
      const auto& dist = slot_of[k] ? distances.at(slot_of[k]->slot_id) : none;
      if (!slot_of[k] && requests[k].error.empty()) requests[k].error = "no slot";
      const planner::SharedTrees* shared = slot_of[k] ? &trees.at(slot_of[k]->slot_id) : nullptr;
      results[k] = planner::plan_request(layers, dist, requests[k], ends[k], o, searcher, shared);
    }
  }

  // Outputs.
  fs::create_directories(f.out);
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  std::ostringstream csv;
  csv << "id,planner,height_m,status,distance_m,horizontal_m,mean_error_m,max_error_m,mean_cp,"
         "p_h,chosen,expanded,reason\n";
  // With --smooth: one row per smoothed (chosen) route, grid route vs its shortcut.
  std::ostringstream smoothing;
  smoothing << "id,planner,height_m,turns_grid,turns_smooth,total_turn_deg_grid,"
               "total_turn_deg_smooth,max_turn_deg_grid,max_turn_deg_smooth,horizontal_grid_m,"
               "horizontal_smooth_m,cost_grid,cost_smooth,mean_cp_grid,mean_cp_smooth,"
               "mean_error_grid_m,mean_error_smooth_m\n";
  // Windows: every candidate slot with its key, the chosen one marked.
  const std::vector<std::size_t> chosen = planner::choose_departures(expansion, results);
  std::ostringstream departures;
  departures << "id,window,slot,departure_utc,status,planner,height_m,p_h,distance_m,mean_cp,"
                "chosen\n";
  for (std::size_t k = 0; k < requests.size(); ++k) {
    const auto& req = requests[k];
    if (!req.departure_end_utc) continue;
    const auto& res = results[k];
    const planner::HeightRoute* best = nullptr;
    for (const auto& r : res.routes)
      if (r.chosen && (!best || r.planner == "proposed")) best = &r;
    departures << req.id << ',' << req.departure_window << ','
               << (slot_of[k] ? slot_of[k]->slot_id : "") << ',' << req.departure_utc << ','
               << res.status << ',' << (best ? best->planner : "") << ','
               << (best ? num(best->height_m, 1) : "") << ',' << (best ? num(best->p, 4) : "")
               << ',' << (best ? num(best->distance_m) : "") << ','
               << (best ? num(best->mean_cp) : "") << ','
               << (chosen[expansion.origin[k]] == k ? 1 : 0) << '\n';
  }
  // With --3d: the 3D route next to the chosen 2D + height route, both costed in the 3D graph.
  std::ostringstream compare3d;
  compare3d << "id,cost_3d,cost_2d,p_h_3d,p_h_2d,distance_3d_m,distance_2d_m,mean_cp_3d,"
               "mean_cp_2d,mean_error_3d_m,mean_error_2d_m,max_height_3d_m,height_2d_m,"
               "layer_changes_3d\n";
  long failed = 0;
  for (const std::size_t i : chosen) {
    const auto& res = results[i];
    if (f.plan_3d && res.status == "ok") {
      const planner::HeightRoute *r3 = nullptr, *r2 = nullptr;
      for (const auto& r : res.routes) {
        if (r.planner == "proposed-3d" && r.found) r3 = &r;
        if (r.planner == "proposed" && r.chosen) r2 = &r;
      }
      if (r3 && r2) {
        int changes = 0;
        for (std::size_t k = 1; k < r3->path_layers.size(); ++k)
          changes += r3->path_layers[k] != r3->path_layers[k - 1];
        compare3d << res.request.id << ',' << num(r3->graph_cost) << ',' << num(r2->graph_cost)
                  << ',' << num(r3->p, 4) << ',' << num(r2->p, 4) << ',' << num(r3->distance_m)
                  << ',' << num(r2->distance_m) << ',' << num(r3->mean_cp) << ','
                  << num(r2->mean_cp) << ',' << num(r3->mean_error_m) << ','
                  << num(r2->mean_error_m) << ',' << num(r3->height_m, 1) << ','
                  << num(r2->height_m, 1) << ',' << changes << '\n';
      }
    }
    if (res.status != "ok") ++failed;
    const geo::CoordinateTransform* to_wgs =
        slot_of[i] ? transforms.at(slot_of[i]->slot_id).to_wgs.get() : nullptr;
    for (const auto& r : res.routes) {
      csv << res.request.id << ',' << r.planner << ',' << num(r.height_m, 1) << ','
          << (r.found ? "ok" : "failed") << ',' << (r.found ? num(r.distance_m) : "") << ','
          << (r.found ? num(r.horizontal_m) : "") << ',' << (r.found ? num(r.mean_error_m) : "")
          << ',' << (r.found ? num(r.max_error_m) : "") << ',' << (r.found ? num(r.mean_cp) : "")
          << ',' << (r.found ? num(r.p, 4) : "") << ',' << (r.chosen ? 1 : 0) << ',' << r.expanded
          << ',' << csv_quote(r.reason) << '\n';
      if (!r.chosen || !to_wgs) continue;
      const auto& L = *slot_of[i];
      nlohmann::ordered_json coords = nlohmann::ordered_json::array();
      const auto lonlat = [&](double x, double y, double h) {
        const geo::XY p = to_wgs->apply({x, y});
        coords.push_back({std::round(p.x * 1e7) / 1e7, std::round(p.y * 1e7) / 1e7, h});
      };
      const auto& e = ends[i];
      lonlat(e.start_x, e.start_y, 0);  // climb
      if (r.smoothed) {  // points in cell units: x from the west edge, y from the north edge
        for (const auto& p : r.smoothed->points)
          lonlat(L.left + p.x * L.pixel, L.top - p.y * L.pixel, r.height_m);
        const auto& sm = *r.smoothed;
        smoothing << res.request.id << ',' << r.planner << ',' << num(r.height_m, 1) << ','
                  << sm.before.turns << ',' << sm.after.turns << ','
                  << num(sm.before.total_turn_deg, 1) << ',' << num(sm.after.total_turn_deg, 1)
                  << ',' << num(sm.before.max_turn_deg, 1) << ',' << num(sm.after.max_turn_deg, 1)
                  << ',' << num(sm.before.length_m) << ',' << num(sm.after.length_m) << ','
                  << num(sm.cost_before) << ',' << num(sm.cost_after) << ',' << num(r.mean_cp)
                  << ',' << num(r.smoothed_mean_cp) << ',' << num(r.mean_error_m) << ','
                  << num(r.smoothed_mean_error_m) << '\n';
      } else {
        for (std::size_t k = 0; k < r.path.size(); ++k) {
          const auto& c = r.path[k];
          const double h = r.path_layers.empty()
                               ? r.height_m
                               : L.layers[static_cast<std::size_t>(r.path_layers[k])].height_m;
          lonlat(L.left + (c.x + 0.5) * L.pixel, L.top - (c.y + 0.5) * L.pixel, h);
        }
      }
      lonlat(e.dest_x, e.dest_y, 0);  // descend
      features.push_back(
          {{"type", "Feature"},
           {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
           {"properties",
            {{"id", res.request.id},
             {"planner", r.planner},
             {"slot", L.slot_id},
             {"height_m", r.height_m},
             {"distance_m", r.distance_m},
             {"horizontal_m", r.horizontal_m},
             {"mean_error_m", std::isfinite(r.mean_error_m) ? nlohmann::ordered_json(r.mean_error_m)
                                                            : nlohmann::ordered_json(nullptr)},
             {"max_error_m", r.max_error_m},
             {"mean_cp", r.mean_cp},
             {"p_h", r.p},
             {"d0_m", res.d0_m},
             {"ka", res.ka},
             {"smoothed", r.smoothed.has_value()}}}});
      if (r.smoothed) {
        auto& props = features.back()["properties"];
        props["turns_grid"] = r.smoothed->before.turns;
        props["turns"] = r.smoothed->after.turns;
        props["max_turn_deg_grid"] = r.smoothed->before.max_turn_deg;
        props["max_turn_deg"] = r.smoothed->after.max_turn_deg;
        props["horizontal_smoothed_m"] = r.smoothed->after.length_m;
        props["cost_grid"] = r.smoothed->cost_before;
        props["cost_smoothed"] = r.smoothed->cost_after;
      }
    }
    if (res.status != "ok") {
      csv << res.request.id << ",,,failed,,,,,,,0,0," << csv_quote(res.reason) << "\n";
      std::printf("%-12s FAILED  %s\n", res.request.id.c_str(), res.reason.c_str());
      continue;
    }
    std::printf("%-12s", res.request.id.c_str());
    for (const auto& r : res.routes) {
      if (!r.chosen) continue;
      std::printf("  %s: h %gm, %.0f m, err %.1f m, CP %.2f, P %.3f", r.planner.c_str(), r.height_m,
                  r.distance_m, r.mean_error_m, r.mean_cp, r.p);
    }
    std::printf("\n");
  }
  const nlohmann::ordered_json fc = {{"type", "FeatureCollection"}, {"features", features}};
  store::write_file_durably((fs::path(f.out) / "routes.geojson").string(), fc.dump() + "\n");
  store::write_file_durably((fs::path(f.out) / "metrics.csv").string(), csv.str());
  if (f.smooth)
    store::write_file_durably((fs::path(f.out) / "smoothing.csv").string(), smoothing.str());
  if (f.plan_3d)
    store::write_file_durably((fs::path(f.out) / "compare3d.csv").string(), compare3d.str());
  if (departures.str().find('\n') + 1 < departures.str().size())
    store::write_file_durably((fs::path(f.out) / "departures.csv").string(), departures.str());
  std::fprintf(stderr,
               "canyon plan: %zu requests, %ld failed; routes.geojson and metrics.csv in %s\n",
               manifest_size, failed, f.out.c_str());
  return failed ? kExitBadInput : kExitOk;
}

}  // namespace

void register_plan(CLI::App& app, int& result) {
  auto f = std::make_shared<PlanFlags>();
  CLI::App* c = app.add_subcommand(
      "plan", "Plan every request of a manifest over a store's published slots, on every height");
  c->add_option("--store", f->store, "Store directory (written by canyon map)")->required();
  c->add_option("--manifest", f->manifest,
                "CSV (id,start_lat,start_lon,dest_lat,dest_lon,departure[,ka,max_height_m]) or "
                "GeoJSON (.geojson: LineString/MultiPoint start->destination, properties id, "
                "departure[, ka, max_height_m])")
      ->required();
  c->add_option("--planner", f->planner, "Planner(s)")
      ->check(CLI::IsMember({"proposed", "conventional", "potential", "all"}));
  c->add_option("--ka", f->ka, "Weight of the CP term (paper: 0.7)")->check(CLI::Range(0.0, 1.0));
  c->add_option("--mu", f->mu, "CP scale (paper: 3.7)")->check(CLI::Range(0.0, 1e6));
  c->add_flag("--per-metre", f->per_metre, "CP cost per metre of step instead of per step");
  c->add_option("--max-memory-mb", f->max_memory_mb,
                "Refuse (fail the requests of) a slot whose layers would need more memory; "
                "default half the physical memory")
      ->check(CLI::Range(0.0, 1e9));
  c->add_flag("--3d", f->plan_3d,
              "Also plan the proposed cost in 3D over the layer stack (planner proposed-3d: "
              "moves between adjacent layers cost their height); compare3d.csv compares it with "
              "the 2D + height choice in the same 3D graph");
  c->add_flag("--smooth", f->smooth,
              "Any-angle shortcut of each chosen route (same obstacles and corner rule; cost "
              "integrated along each segment, never higher); routes.geojson gets the smoothed "
              "geometry, smoothing.csv the before/after figures");
  c->add_option("--heuristic", f->heuristic,
                "octile (admissible: optimal routes) or paper (Manhattan, eq. 9)")
      ->check(CLI::IsMember({"octile", "paper"}));
  c->add_option("--clearance-m", f->clearance_m, "Grow obstacles by this distance [m]")
      ->check(CLI::Range(0.0, 1000.0));
  c->add_option("--out", f->out, "Output directory (routes.geojson, metrics.csv)");
  c->add_option("--shared-tree-min", f->shared_tree_min,
                "Endpoints shared by at least this many requests (a depot) get one shortest-path "
                "tree per layer instead of a search per request; 0 = never")
      ->check(CLI::Range(0, 1000000));
  c->add_option("--landmarks", f->landmarks,
                "ALT landmarks per layer for the proposed planner (batches of >= 32 requests); "
                "0 = octile heuristic only")
      ->check(CLI::Range(0, 8));
  c->footer("Exit status: 0 every request planned, 1 some failed (their rows say why).");
  c->callback([f, &result] { result = run_plan(*f); });
}

}  // namespace canyon::cli
