#include "plan_batch.hpp"

#include <omp.h>

#include <algorithm>
#include <map>
#include <memory>

#include "canyon/geo/crs.hpp"
#include "canyon/plan/potential_field.hpp"
#include "canyon/store/tile_store.hpp"
#include "departure_window.hpp"
#include "manifest.hpp"
#include "plan_writer.hpp"

namespace canyon::planner {
namespace {

// Landmarks pay off from a few dozen searches per layer on.
constexpr std::size_t kLandmarkMinRequests = 32;

// A published slot as the batch uses it: its layers, obstacle distances for the potential
// field, and WGS 84 <-> store CRS transformations (made once: PROJ objects are costly).
struct LoadedSlot {
  std::shared_ptr<SlotLayers> layers;
  std::vector<std::vector<float>> distance;
  std::unique_ptr<geo::CoordinateTransform> to_grid, to_wgs;
  SharedTrees trees;
};

// Each request's slot (loaded once each) and endpoints in the store's CRS; a request whose
// departure has no published slot, or whose slot cannot be loaded, fails alone.
struct Assignment {
  std::map<std::string, LoadedSlot> slots;
  std::vector<LoadedSlot*> slot_of;
  std::vector<Endpoints> ends;
};

LoadedSlot* slot_containing(Assignment& a, const std::string& utc) {
  for (auto& [id, s] : a.slots)
    if (s.layers->start_utc <= utc && utc < s.layers->end_utc) return &s;
  return nullptr;
}

LoadedSlot& load_slot(Assignment& a, const PlanBatchOptions& o, const LayerOptions& lo,
                      const std::string& utc) {
  auto layers = std::make_shared<SlotLayers>(load_slot_layers(o.store, utc, lo));
  LoadedSlot s;  // complete before it joins the batch's slots
  s.layers = layers;
  const geo::Crs grid_crs = geo::Crs::from_user_input(layers->crs_wkt);
  s.to_grid = std::make_unique<geo::CoordinateTransform>(geo::Crs::wgs84(), grid_crs);
  s.to_wgs = std::make_unique<geo::CoordinateTransform>(grid_crs, geo::Crs::wgs84());
  if (plans(o.planner, PlannerKind::Potential)) {
    for (const auto& l : layers->layers) s.distance.push_back(plan::obstacle_distance(l.grid));
  } else {
    s.distance.resize(layers->layers.size());
  }
  return a.slots[layers->slot_id] = std::move(s);
}

Assignment assign_slots(std::vector<Request>& requests, const PlanBatchOptions& o,
                        const LayerOptions& lo) {
  Assignment a;
  a.slot_of.assign(requests.size(), nullptr);
  a.ends.resize(requests.size());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    Request& r = requests[i];
    if (!r.error.empty()) continue;
    LoadedSlot* s = slot_containing(a, r.departure_utc);
    try {
      if (!s) s = &load_slot(a, o, lo, r.departure_utc);
      const geo::XY start = s->to_grid->apply({r.start_lon, r.start_lat});
      const geo::XY dest = s->to_grid->apply({r.dest_lon, r.dest_lat});
      a.ends[i] = {start.x, start.y, dest.x, dest.y};
      a.slot_of[i] = s;
    } catch (const std::exception& e) {
      r.error = r.where + ": " + e.what();
    }
  }
  return a;
}

// Depots: one shortest-path tree per shared endpoint, layer and planner; landmarks.
void build_shared(Assignment& a, const std::vector<Request>& requests, const PlanBatchOptions& o,
                  Reporter& reporter) {
  for (auto& [id, slot] : a.slots) {
    std::vector<const Request*> rs;
    std::vector<Endpoints> es;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      if (a.slot_of[i] == &slot && requests[i].error.empty()) {
        rs.push_back(&requests[i]);
        es.push_back(a.ends[i]);
      }
    }
    slot.trees.build(*slot.layers, rs, es, o.planner, o.shared_tree_min);
    if (rs.size() >= kLandmarkMinRequests)
      slot.trees.build_landmarks(*slot.layers, rs, o.planner, o.landmarks);
    if (slot.trees.size()) {
      reporter.info("slot " + id + ": " + std::to_string(slot.trees.size()) +
                    " shortest-path trees for shared endpoints");
    }
  }
}

std::vector<RequestResult> plan_all(std::vector<Request>& requests, const Assignment& a,
                                    const PlanBatchOptions& o) {
  std::vector<RequestResult> results(requests.size());
  const long n = static_cast<long>(requests.size());
#pragma omp parallel
  {
    plan::Searcher searcher;  // one per thread: its buffers are reused between requests
#pragma omp for schedule(dynamic, 1)
    for (long i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      static const SlotLayers empty;
      static const std::vector<std::vector<float>> none;
      const LoadedSlot* s = a.slot_of[k];
      if (!s && requests[k].error.empty()) requests[k].error = "no slot";
      results[k] = plan_request(s ? *s->layers : empty, s ? s->distance : none, requests[k],
                                a.ends[k], o.planner, searcher, s ? &s->trees : nullptr);
    }
  }
  return results;
}

}  // namespace

PlanBatchOutcome run_plan_batch(const PlanBatchOptions& o, Reporter& reporter) {
  std::vector<Request> requests = read_manifest(o.manifest);
  PlanBatchOutcome out;
  out.manifest_requests = requests.size();
  // Departure windows: one candidate request per published slot in the window.
  std::vector<store::SlotState> slot_states;
  const bool windows = std::any_of(requests.begin(), requests.end(), [](const Request& r) {
    return r.departure_end_utc.has_value();
  });
  if (windows) slot_states = store::TileStore::open(o.store).index().slot_states();
  const DepartureExpansion expansion = expand_departure_windows(requests, slot_states);
  requests = expansion.requests;
  // For the memory estimate: the searchers, and the landmarks a batch will build (an upper
  // bound: one set per ka of the whole manifest, if a slot gets enough requests to build them).
  LayerOptions lo = o.layers;
  lo.searchers = omp_get_max_threads();
  if (requests.size() >= kLandmarkMinRequests) {
    std::vector<const Request*> all;
    for (const auto& r : requests) all.push_back(&r);
    lo.landmarks_per_layer =
        o.landmarks * static_cast<int>(SharedTrees::landmark_kas(all, o.planner).size());
  }
  Assignment a = assign_slots(requests, o, lo);
  build_shared(a, requests, o, reporter);
  const std::vector<RequestResult> results = plan_all(requests, a, o);

  // Outputs: per request (the chosen candidate of a windowed one) its rows and routes.
  PlanWriter writer;
  const std::vector<std::size_t> chosen = choose_departures(expansion, results);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (requests[k].departure_end_utc) {
      writer.add_departure(requests[k], results[k],
                           a.slot_of[k] ? a.slot_of[k]->layers->slot_id : "",
                           chosen[expansion.origin[k]] == k);
    }
  }
  for (const std::size_t i : chosen) {
    const LoadedSlot* s = a.slot_of[i];
    writer.add_result(results[i], s ? s->layers.get() : nullptr, s ? s->to_wgs.get() : nullptr,
                      a.ends[i]);
    if (results[i].status != "ok") ++out.failed;
    out.results.push_back(results[i]);
  }
  writer.write(o.out, o.planner.smooth, o.planner.plan_3d);
  return out;
}

}  // namespace canyon::planner
