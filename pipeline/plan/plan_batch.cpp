#include "plan_batch.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <new>
#include <set>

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
// Requests planned together: enough to share depot trees and landmarks and keep both cores
// busy; few enough that their results stay small next to the layers.
constexpr std::size_t kMaxChunk = 2048;

// A published slot as the batch uses it: its layers, obstacle distances for the potential
// field, WGS 84 <-> store CRS transformations (made once: PROJ objects are costly), and the
// depot trees (per chunk) and landmarks (kept) built on it.
struct LoadedSlot {
  std::shared_ptr<SlotLayers> layers;
  std::vector<std::vector<float>> distance;
  std::unique_ptr<geo::CoordinateTransform> to_grid, to_wgs;
  SharedTrees trees;
  double layer_bytes = 0;
};

// The batch: its slots (loaded once each) and the memory they and a chunk's results take.
class Batch {
 public:
  Batch(const PlanBatchOptions& o, Reporter& reporter) : o_(o), reporter_(reporter) {
    const store::TileStore store = store::TileStore::open(o.store);
    grid_ = store.grid();
    heights_ = store.heights().size();
    slot_states_ = store.slot_states();
    layer_options_ = o.layers;
    layer_options_.searchers = omp_get_max_threads();
  }

  // Plans one chunk of manifest requests (in manifest order) and hands each result on.
  void plan_chunk(const std::vector<Request>& manifest_chunk, PlanWriter& writer,
                  const std::function<void(const RequestResult&)>& on_result,
                  PlanBatchOutcome& out);

  // How many requests fit in memory at a time next to the slots: the results of one request
  // are at most planners x heights routes of up to width + height cells (12 B each).
  // A route's result: its record and 12 B per cell of path (cell and layer).
  static double route_bytes(double cells) { return 400.0 + 12.0 * cells; }
  double routes_per_request() const {
    return static_cast<double>(o_.planner.planners.size() + (o_.planner.plan_3d ? 1 : 0)) *
           static_cast<double>(heights_);
  }
  double span_cells() const { return static_cast<double>(grid_.cells_x + grid_.cells_y); }
  double request_bytes() const { return routes_per_request() * route_bytes(span_cells()); }
  std::size_t chunk_size() const {
    const double per_request = request_bytes();
    const double one_slot =
        slot_layers_bytes(grid_.cells_x, grid_.cells_y, heights_, with_landmarks(1));
    const double room = memory_limit(layer_options_) - one_slot - held_bytes();
    return static_cast<std::size_t>(
        std::clamp(room / per_request, 1.0, static_cast<double>(kMaxChunk)));
  }

 private:
  LayerOptions with_landmarks(std::size_t kas) const {
    LayerOptions lo = layer_options_;
    lo.landmarks_per_layer = o_.landmarks * static_cast<int>(kas);
    return lo;
  }
  double held_bytes() const {
    double b = 0;
    for (const auto& [id, s] : slots_)
      b += s.layer_bytes + s.trees.bytes(grid_.cells_x * grid_.cells_y, o_.landmarks);
    return b;
  }
  LoadedSlot* slot_containing(const std::string& utc) {
    for (auto& [id, s] : slots_)
      if (s.layers->start_utc <= utc && utc < s.layers->end_utc) return &s;
    return nullptr;
  }
  LoadedSlot& load_slot(const std::string& utc, double results_bytes);
  void snap(Request& r, const SlotLayers& layers, Endpoints& e);
  void assign(std::vector<Request>& requests, std::vector<LoadedSlot*>& slot_of,
              std::vector<Endpoints>& ends, double results_bytes);
  void build_shared(const std::vector<Request>& requests, const std::vector<LoadedSlot*>& slot_of,
                    const std::vector<Endpoints>& ends, double results_bytes);
  std::vector<RequestResult> plan_all(std::vector<Request>& requests,
                                      const std::vector<LoadedSlot*>& slot_of,
                                      const std::vector<Endpoints>& ends) const;

  const PlanBatchOptions& o_;
  Reporter& reporter_;
  store::GridDefinition grid_;
  std::size_t heights_ = 0;
  std::vector<store::SlotState> slot_states_;
  LayerOptions layer_options_;
  std::set<double> kas_;  // every ka the batch has planned so far (landmark sets)
  std::map<std::string, LoadedSlot> slots_;
};

LoadedSlot& Batch::load_slot(const std::string& utc, double results_bytes) {
  LayerOptions lo = with_landmarks(std::max<std::size_t>(1, kas_.size()));
  lo.other_bytes = held_bytes() + results_bytes;
  auto layers = std::make_shared<SlotLayers>(load_slot_layers(o_.store, utc, lo));
  LoadedSlot s;  // complete before it joins the batch's slots
  s.layers = layers;
  s.layer_bytes =
      slot_layers_bytes(grid_.cells_x, grid_.cells_y, layers->layers.size(), with_landmarks(0));
  const geo::Crs grid_crs = geo::Crs::from_user_input(layers->crs_wkt);
  s.to_grid = std::make_unique<geo::CoordinateTransform>(geo::Crs::wgs84(), grid_crs);
  s.to_wgs = std::make_unique<geo::CoordinateTransform>(grid_crs, geo::Crs::wgs84());
  if (plans(o_.planner, PlannerKind::Potential)) {
    for (const auto& l : layers->layers) s.distance.push_back(plan::obstacle_distance(l.grid));
  } else {
    s.distance.resize(layers->layers.size());
  }
  return slots_[layers->slot_id] = std::move(s);
}

// Each request's slot and endpoints in the store's CRS; a request whose departure has no
// published slot, or whose slot cannot be loaded, fails alone.
// Endpoints just inside a building (survey and footprint errors of a metre or two) move to the
// nearest free cell of the ground layer within --snap-m, with a warning; farther ones keep
// their cell and the request fails, saying how far the nearest free cell is.
void Batch::snap(Request& r, const SlotLayers& layers, Endpoints& e) {
  const auto one = [&](const char* which, double& x, double& y, double& shifted) {
    double beyond = 0;
    if (const auto s = snap_endpoint(layers, x, y, o_.planner.snap_m, beyond)) {
      x = s->x, y = s->y, shifted = s->shift_m;
      char text[64];
      std::snprintf(text, sizeof text, "%.2f", s->shift_m);
      reporter_.warn(r.where + " (" + r.id + "): the " + which +
                     " is in a building cell of the ground layer: moved " + text +
                     " m to the nearest free cell");
    } else if (beyond > 0) {
      char text[96];
      std::snprintf(text, sizeof text, "%.1f m from the nearest free cell (--snap-m %.1f)", beyond,
                    o_.planner.snap_m);
      r.error = r.where + ": the " + which + " is inside a building, " +
                (std::isfinite(beyond) ? std::string(text) : std::string("far from any free cell"));
    }
  };
  one("start", e.start_x, e.start_y, e.start_snapped_m);
  if (r.error.empty()) one("destination", e.dest_x, e.dest_y, e.dest_snapped_m);
}

void Batch::assign(std::vector<Request>& requests, std::vector<LoadedSlot*>& slot_of,
                   std::vector<Endpoints>& ends, double results_bytes) {
  slot_of.assign(requests.size(), nullptr);
  ends.assign(requests.size(), {});
  for (std::size_t i = 0; i < requests.size(); ++i) {
    Request& r = requests[i];
    if (!r.error.empty()) continue;
    kas_.insert(request_ka(r, o_.planner));
    LoadedSlot* s = slot_containing(r.departure_utc);
    try {
      if (!s) s = &load_slot(r.departure_utc, results_bytes);
      const geo::XY start = s->to_grid->apply({r.start_lon, r.start_lat});
      const geo::XY dest = s->to_grid->apply({r.dest_lon, r.dest_lat});
      ends[i] = {start.x, start.y, dest.x, dest.y};
      snap(r, *s->layers, ends[i]);
      slot_of[i] = s;
    } catch (const std::exception& e) {
      r.error = r.where + ": " + e.what();
    }
  }
}

// Depots of the chunk: one shortest-path tree per shared endpoint, layer and planner;
// landmarks for large chunks.
void Batch::build_shared(const std::vector<Request>& requests,
                         const std::vector<LoadedSlot*>& slot_of,
                         const std::vector<Endpoints>& ends, double results_bytes) {
  for (auto& [id, slot] : slots_) {
    std::vector<const Request*> rs;
    std::vector<Endpoints> es;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      if (slot_of[i] == &slot && requests[i].error.empty()) {
        rs.push_back(&requests[i]);
        es.push_back(ends[i]);
      }
    }
    if (rs.size() >= kLandmarkMinRequests)
      slot.trees.build_landmarks(*slot.layers, rs, o_.planner, o_.landmarks);
    // Trees get what memory the layers, landmarks, searchers and results leave.
    const double searchers =
        24.0 * static_cast<double>(grid_.cells_x * grid_.cells_y) * layer_options_.searchers;
    const double room = memory_limit(layer_options_) - held_bytes() - results_bytes - searchers;
    slot.trees.build(*slot.layers, rs, es, o_.planner, o_.shared_tree_min, std::max(room, 1.0));
    if (slot.trees.size()) {
      reporter_.info("slot " + id + ": " + std::to_string(slot.trees.size()) +
                     " shortest-path trees for shared endpoints");
    }
  }
}

std::vector<RequestResult> Batch::plan_all(std::vector<Request>& requests,
                                           const std::vector<LoadedSlot*>& slot_of,
                                           const std::vector<Endpoints>& ends) const {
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
      const LoadedSlot* s = slot_of[k];
      if (!s && requests[k].error.empty()) requests[k].error = "no slot";
      try {
        results[k] = plan_request(s ? *s->layers : empty, s ? s->distance : none, requests[k],
                                  ends[k], o_.planner, searcher, s ? &s->trees : nullptr);
      } catch (const std::bad_alloc&) {
        // One request too large for the memory left fails alone.
        results[k] = RequestResult{};
        results[k].request = requests[k];
        results[k].status = "failed";
        results[k].reason = requests[k].where + ": out of memory planning this request";
      }
    }
  }
  return results;
}

void Batch::plan_chunk(const std::vector<Request>& manifest_chunk, PlanWriter& writer,
                       const std::function<void(const RequestResult&)>& on_result,
                       PlanBatchOutcome& out) {
  // Departure windows: one candidate request per published slot in the window.
  const DepartureExpansion expansion = expand_departure_windows(manifest_chunk, slot_states_);
  std::vector<Request> requests = expansion.requests;
  std::vector<LoadedSlot*> slot_of;
  std::vector<Endpoints> ends;
  assign(requests, slot_of, ends, static_cast<double>(requests.size()) * request_bytes());
  // Now that the endpoints are known: routes of about three times their Manhattan distance (a
  // generous detour) per planner and height, for the memory left to depot trees.
  double results_bytes = 0;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    const double cells =
        (std::abs(ends[k].dest_x - ends[k].start_x) + std::abs(ends[k].dest_y - ends[k].start_y)) /
        grid_.resolution_m;
    results_bytes += routes_per_request() * route_bytes(std::min(3.0 * cells, span_cells()));
  }
  build_shared(requests, slot_of, ends, results_bytes);
  const std::vector<RequestResult> results = plan_all(requests, slot_of, ends);
  const std::vector<std::size_t> chosen = choose_departures(expansion, results);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    if (requests[k].departure_end_utc) {
      writer.add_departure(requests[k], results[k], slot_of[k] ? slot_of[k]->layers->slot_id : "",
                           chosen[expansion.origin[k]] == k);
    }
  }
  for (const std::size_t i : chosen) {
    const LoadedSlot* s = slot_of[i];
    writer.add_result(results[i], s ? s->layers.get() : nullptr, s ? s->to_wgs.get() : nullptr,
                      ends[i]);
    if (results[i].status != "ok") ++out.failed;
    if (on_result) on_result(results[i]);
  }
  out.manifest_requests += manifest_chunk.size();
  // A chunk's depot trees are for its requests: free them before the next chunk is sized.
  for (auto& [id, slot] : slots_) slot.trees.clear_trees();
}

}  // namespace

PlanBatchOutcome run_plan_batch(const PlanBatchOptions& o, Reporter& reporter,
                                const std::function<void(const RequestResult&)>& on_result) {
  ManifestReader manifest(o.manifest);
  Batch batch(o, reporter);
  PlanWriter writer(o.out, o.planner.smooth, o.planner.plan_3d, o.planner.planners, reporter,
                    o.mission, o.layers.alert_limit_m > 0);
  PlanBatchOutcome out;
  std::vector<Request> chunk;
  while (manifest.next(chunk, batch.chunk_size())) {
    batch.plan_chunk(chunk, writer, on_result, out);
    if (!reporter.progress({"canyon plan", static_cast<double>(out.manifest_requests), 0,
                            std::to_string(out.manifest_requests) + " requests planned", false}))
      throw std::runtime_error("interrupted: nothing written");
  }
  writer.finish();
  return out;
}

}  // namespace canyon::planner
