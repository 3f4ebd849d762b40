#pragma once
// One delivery request over a published slot: every planner on every height layer, the paper's
// height selection (eqs. 12-16), and the metrics of Tables 3-4.
//   d(h) = horizontal length + climb + descent + the ground's rise and fall under the route
//          (start and destination on the ground; a layer above the ground climbs h at each end
//          and follows the ground; a fixed altitude climbs from the real ground under each
//          endpoint: the map's ground_m band)
//   d0   = straight-line distance start-destination
//   P(h) = (1 - ka) d(h) / d0 + ka mu mean CP(h)
// The proposed planner picks argmin P(h); the conventional and potential-field baselines pick
// theirs by P(h) too (Table 4's rule), or their shortest d(h) (--baseline-height shortest).

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "canyon/plan/landmarks.hpp"
#include "canyon/plan/search.hpp"
#include "canyon/plan/shortest_path_tree.hpp"
#include "canyon/plan/smoothing.hpp"
#include "manifest.hpp"
#include "planner_kind.hpp"
#include "slot_layers.hpp"

namespace canyon::planner {

struct PlannerOptions {
  double ka = 0.7, mu = 3.7;
  bool force_ka = false;  // every request at `ka`, the manifest's own ka ignored (ka sweeps)
  // CP per metre of route (resolution invariant) or per cell entered (the paper's eq. 11).
  bool per_metre = true;
  plan::Heuristic heuristic = plan::Heuristic::Octile;
  std::vector<PlannerKind> planners = batch_planners();
  // Heights of the baselines: by P(h) like the proposed planner (the paper's Table 4), or their
  // shortest d(h) (false).
  bool baseline_by_p = true;
  // The potential field escapes local minima best-first (plan/potential_field.hpp);
  // false: it stops in them, as the paper's baseline.
  bool potential_escape = true;
  bool smooth = false;  // any-angle shortcut of each planner's chosen route (plan/smoothing.hpp)
  // Also plan the proposed cost in 3D over the layer stack (plan/search3d.hpp): a route
  // "proposed-3d" next to the 2D + height choice, both costed in the same 3D graph.
  bool plan_3d = false;
  // An endpoint in an obstacle cell of the ground layer (a building, grown by the clearance)
  // at most this far [m] from a free cell's centre moves there (snap_endpoint); 0: refused.
  double snap_m = 3.0;
};

// The ka a request is planned with.
inline double request_ka(const Request& r, const PlannerOptions& o) {
  return o.force_ka ? o.ka : r.ka.value_or(o.ka);
}

// Whether the batch runs planner `k`.
bool plans(const PlannerOptions& o, PlannerKind k);

struct HeightRoute {
  PlannerKind planner = PlannerKind::Proposed;
  int layer = 0;
  double height_m = 0;
  bool found = false;
  std::string reason;
  std::vector<plan::Cell> path;
  double horizontal_m = 0, distance_m = 0;  // distance = d(h)
  double vertical_m = 0;  // of d(h): take-off, landing, layer changes, the ground's rise and fall
  double mean_error_m = 0, max_error_m = 0, mean_cp = 0, p = 0;
  // With --alert-limit-m: the mean over the route's cells of their availability (the share of
  // epochs whose protection level is within the limit): the expected share of the route
  // flown inside it. NaN otherwise.
  double mean_availability = NAN;
  long expanded = 0;
  long local_minima = 0;  // potential field: local minima met (escaped, with the escape)
  // The route's cost under its planner's model, and with the paper's (inadmissible) heuristic
  // the optimum's for the same request and layer (an admissible search): cost / optimum - 1 is
  // what the heuristic gives away.
  double cost = NAN, optimal_cost = NAN;
  bool chosen = false;
  // With PlannerOptions::smooth, on the chosen route: its any-angle shortcut (points in cells)
  // under the per-metre integral of the planner's cost (distance only for the baselines), and
  // the length-weighted mean CP and error along its segments.
  std::optional<plan::SmoothedRoute> smoothed;
  double smoothed_mean_cp = 0, smoothed_mean_error_m = 0;
  // With PlannerOptions::plan_3d: the layer of each path cell ("proposed-3d" routes change
  // layer; `height_m` is then their highest), and the cost in the 3D graph (for the chosen 2D
  // proposed route: lifted into it, climb and descent included).
  std::vector<int> path_layers;
  double graph_cost = NAN;
};

struct RequestResult {
  Request request;
  std::string status = "ok";  // ok | failed
  std::string reason;
  double d0_m = 0, ka = 0;
  plan::Cell start, dest;
  std::vector<HeightRoute> routes;  // planner-major, then height
};

// Start and destination in grid cells of `layers` (working-CRS coordinates given).
struct Endpoints {
  double start_x = 0, start_y = 0, dest_x = 0, dest_y = 0;
  double start_snapped_m = 0, dest_snapped_m = 0;  // how far snap_endpoint moved each
};

// An endpoint (working-CRS x, y) in an obstacle cell of the ground layer: the centre of the
// nearest free cell, when it is within `snap_m`, and the shift; nothing when the point's cell
// is free or outside the area. Otherwise the distance to the nearest free cell (or infinity)
// in `beyond_m`.
struct Snap {
  double x = 0, y = 0, shift_m = 0;
};
std::optional<Snap> snap_endpoint(const SlotLayers& layers, double x, double y, double snap_m,
                                  double& beyond_m);

// Grid cell of a working-CRS point.
plan::Cell cell_of(const SlotLayers& layers, double x, double y);

// The cost model a planner uses for a request.
plan::CostModel cost_model(PlannerKind planner, double ka, const PlannerOptions& o, double cell_m);

// Shortest-path trees of shared endpoints (a depot): built once per (planner, layer, ka, cell,
// direction) and used instead of an A* search by every request starting or ending there.
class SharedTrees {
 public:
  using Key = std::tuple<PlannerKind, int, double, int, int, plan::TreeDirection>;
  // Endpoints shared by at least `min_requests` of `requests` get trees for every A* planner
  // and layer, built in parallel (replacing the trees of an earlier call); the most shared
  // first, as long as they fit in `max_bytes` (0: no bound).
  void build(const SlotLayers& layers, const std::vector<const Request*>& requests,
             const std::vector<Endpoints>& ends, const PlannerOptions& o, int min_requests,
             double max_bytes = 0);
  void clear_trees() { trees_.clear(); }
  const plan::ShortestPathTree* find(PlannerKind planner, int layer, double ka, plan::Cell c,
                                     plan::TreeDirection d) const;
  std::size_t size() const { return trees_.size(); }

  // ALT landmarks for the proposed planner on every layer, for every ka the requests use
  // (`count` landmarks each; 0 = none), built in parallel; kept across calls.
  void build_landmarks(const SlotLayers& layers, const std::vector<const Request*>& requests,
                       const PlannerOptions& o, int count);
  // The kas build_landmarks() builds landmarks for: each ka the requests use, none when the
  // proposed planner is not planned.
  static std::vector<double> landmark_kas(const std::vector<const Request*>& requests,
                                          const PlannerOptions& o);
  const plan::Landmarks* landmarks(int layer, double ka) const;
  std::size_t landmark_sets() const { return landmarks_.size(); }
  // Bytes the trees and landmarks take (12 B per cell and tree, 16 per cell and landmark).
  double bytes(long cells_per_layer, int landmarks_each) const;

 private:
  std::map<Key, std::unique_ptr<plan::ShortestPathTree>> trees_;
  std::map<std::pair<int, double>, std::unique_ptr<plan::Landmarks>> landmarks_;
};

RequestResult plan_request(const SlotLayers& layers,
                           const std::vector<std::vector<float>>& distance, const Request& request,
                           const Endpoints& endpoints, const PlannerOptions& options,
                           plan::Searcher& searcher, const SharedTrees* trees = nullptr);

}  // namespace canyon::planner
