// canyon plan: batch route planning over a store's published slots.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "canyon/core/error.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/plan/potential_field.hpp"
#include "canyon/store/tile_store.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "departure_window.hpp"
#include "manifest.hpp"
#include "plan_writer.hpp"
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

// Landmarks pay off from a few dozen searches per layer on.
constexpr std::size_t kLandmarkMinRequests = 32;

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
      slot_states = store::TileStore::open(f.store).index().slot_states();
    } catch (const std::exception& e) {
      std::cerr << "canyon plan: error: " << f.store << ": " << e.what() << '\n';
      return kExitBadInput;
    }
  }
  const planner::DepartureExpansion expansion =
      planner::expand_departure_windows(requests, slot_states);
  const std::size_t manifest_size = requests.size();
  requests = expansion.requests;
  // For the memory estimate: the searchers, and the landmarks a batch will build (an upper
  // bound: one set per ka of the whole manifest, if a slot gets enough requests to build them).
  lo.searchers = omp_get_max_threads();
  if (requests.size() >= kLandmarkMinRequests) {
    std::vector<const planner::Request*> all;
    for (const auto& r : requests) all.push_back(&r);
    lo.landmarks_per_layer =
        f.landmarks * static_cast<int>(planner::SharedTrees::landmark_kas(all, o).size());
  }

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
    if (rs.size() >= kLandmarkMinRequests) trees[id].build_landmarks(*layers, rs, o, f.landmarks);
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

  // Outputs: per request (the chosen candidate of a windowed one) its rows and routes, and a
  // summary line on stdout; every file written at the end.
  planner::PlanWriter writer;
  const std::vector<std::size_t> chosen = planner::choose_departures(expansion, results);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (requests[k].departure_end_utc) {
      writer.add_departure(requests[k], results[k], slot_of[k] ? slot_of[k]->slot_id : "",
                           chosen[expansion.origin[k]] == k);
    }
  }
  long failed = 0;
  for (const std::size_t i : chosen) {
    const auto& res = results[i];
    writer.add_result(res, slot_of[i].get(),
                      slot_of[i] ? transforms.at(slot_of[i]->slot_id).to_wgs.get() : nullptr,
                      ends[i]);
    if (res.status != "ok") {
      ++failed;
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
  writer.write(f.out, f.smooth, f.plan_3d);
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
