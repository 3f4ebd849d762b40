#include "route_planner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "canyon/core/numbers.hpp"
#include "canyon/plan/potential_field.hpp"
#include "canyon/plan/search3d.hpp"

namespace canyon::planner {
namespace {

// Mean and max error and mean CP over the route's cells (each on its own layer: `layer_of`),
// then P(h) from r.distance_m. Cells without an error value (no fix) are left out of the
// error statistics, not of CP.
template <typename LayerOf>
void route_statistics(HeightRoute& r, LayerOf&& layer_of, double ka, double mu, double d0) {
  double err = 0, cp = 0, avail = 0;
  long n_err = 0, n_avail = 0;
  r.max_error_m = 0;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const SlotLayer& layer = layer_of(i);
    const std::size_t k = layer.grid.index(r.path[i]);
    if (std::isfinite(layer.error_m[k])) {
      err += layer.error_m[k];
      r.max_error_m = std::max(r.max_error_m, static_cast<double>(layer.error_m[k]));
      ++n_err;
    }
    cp += layer.grid.cost[k];
    if (!layer.availability.empty() && std::isfinite(layer.availability[k])) {
      avail += layer.availability[k];
      ++n_avail;
    }
  }
  r.mean_availability = n_avail ? avail / static_cast<double>(n_avail) : NAN;
  r.mean_error_m = n_err ? err / static_cast<double>(n_err) : NAN;
  r.mean_cp = r.path.empty() ? 0 : cp / static_cast<double>(r.path.size());
  r.p = (1.0 - ka) * r.distance_m / d0 + ka * mu * r.mean_cp;
}

// Take-off from the ground at the start up to `layer`, and landing from it at the destination:
// the layer's height above the ground, or a fixed altitude's height above the real ground
// under each endpoint.
double climb_and_descent(const SlotLayers& L, const SlotLayer& layer, plan::Cell start,
                         plan::Cell dest) {
  if (!layer.elevation_m || L.ground_m.empty()) return 2.0 * layer.height_m;
  return std::max(0.0, *layer.elevation_m - ground_at(L, start).value_or(0.0)) +
         std::max(0.0, *layer.elevation_m - ground_at(L, dest).value_or(0.0));
}

// A layer above the ground rises and falls with it: the vertical distance flown along the
// path's cells (0 over flat ground and for fixed altitudes).
double terrain_following_m(const SlotLayers& L, const std::vector<plan::Cell>& path,
                           const std::function<const SlotLayer&(std::size_t)>& layer_of) {
  if (L.ground_m.empty()) return 0;
  double v = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (layer_of(k).elevation_m || layer_of(k - 1).elevation_m) continue;
    v += std::abs(ground_at(L, path[k]).value_or(0.0) - ground_at(L, path[k - 1]).value_or(0.0));
  }
  return v;
}

void measure(const SlotLayers& L, const SlotLayer& layer, const RequestResult& req, HeightRoute& r,
             double mu) {
  const auto layer_of = [&](std::size_t) -> const SlotLayer& { return layer; };
  r.vertical_m =
      climb_and_descent(L, layer, req.start, req.dest) + terrain_following_m(L, r.path, layer_of);
  r.distance_m = r.horizontal_m + r.vertical_m;
  route_statistics(r, layer_of, req.ka, mu, req.d0_m);
}

// The chosen route's any-angle shortcut and its length-weighted means along the segments.
void smooth(const SlotLayer& layer, HeightRoute& r, const plan::CostModel& planner_model) {
  plan::CostModel m = planner_model;
  m.per_metre = true;  // a segment's cost is the integral of the per-metre cost along it
  r.smoothed = plan::smooth_route(layer.grid, m, r.path);
  double len = 0, cp = 0, err = 0, err_len = 0;
  const auto& pts = r.smoothed->points;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    for (const auto& s : plan::cells_touched(pts[k - 1], pts[k])) {
      if (s.length <= 0) continue;
      const std::size_t i = layer.grid.index(s.cell);
      len += s.length;
      cp += s.length * layer.grid.cost[i];
      if (std::isfinite(layer.error_m[i])) {
        err += s.length * layer.error_m[i];
        err_len += s.length;
      }
    }
  }
  r.smoothed_mean_cp = len > 0 ? cp / len : 0;
  r.smoothed_mean_error_m = err_len > 0 ? err / err_len : NAN;
}

// The slot's layers up to `max_height_m` (all without one), lowest first, as a 3D stack.
plan::LayerStack layer_stack(const SlotLayers& L, std::optional<double> max_height_m) {
  plan::LayerStack stack;
  for (const auto& l : L.layers) {
    if (max_height_m && l.height_m > *max_height_m) break;
    stack.layers.push_back(&l.grid);
    stack.heights_m.push_back(l.height_m);
  }
  return stack;
}

// The proposed cost over the whole layer stack (below max_height_m), as one more route.
HeightRoute plan_in_3d(const SlotLayers& L, const RequestResult& req, const PlannerOptions& o,
                       std::optional<double> max_height_m) {
  const plan::LayerStack stack = layer_stack(L, max_height_m);
  HeightRoute r;
  r.planner = PlannerKind::Proposed3d;
  const auto s = plan::search_3d(stack, req.start, req.dest,
                                 cost_model(PlannerKind::Proposed, req.ka, o, L.pixel));
  r.found = s.found;
  r.expanded = s.expanded;
  if (!s.found) {
    r.reason = "destination unreachable in 3D";
    return r;
  }
  r.graph_cost = s.cost;
  r.horizontal_m = s.horizontal_m;
  for (const auto& nd : s.path) {
    r.path.push_back(nd.cell);
    r.path_layers.push_back(nd.layer);
    r.height_m = std::max(r.height_m, L.layers[static_cast<std::size_t>(nd.layer)].height_m);
  }
  const auto layer_of = [&](std::size_t i) -> const SlotLayer& {
    return L.layers[static_cast<std::size_t>(r.path_layers[i])];
  };
  // Ground -> lowest layer and back, as in d(h), plus the climbs and descents on the way and
  // the ground's own rise and fall under layers that follow it.
  r.vertical_m = s.vertical_m + climb_and_descent(L, L.layers.front(), req.start, req.dest) +
                 terrain_following_m(L, r.path, layer_of);
  r.distance_m = s.horizontal_m + r.vertical_m;
  route_statistics(r, layer_of, req.ka, o.mu, req.d0_m);
  r.chosen = true;
  return r;
}

}  // namespace

plan::Cell cell_of(const SlotLayers& L, double x, double y) {
  return plan::Cell{static_cast<int>(std::floor((x - L.left) / L.pixel)),
                    static_cast<int>(std::floor((L.top - y) / L.pixel))};
}

std::optional<Snap> snap_endpoint(const SlotLayers& L, double x, double y, double snap_m,
                                  double& beyond_m) {
  beyond_m = 0;
  const SlotLayer& ground = L.layers.front();
  const plan::Cell c = cell_of(L, x, y);
  if (!ground.grid.inside(c) || ground.building_free(c)) return std::nullopt;
  // Every cell whose centre can be within the search radius; the nearest free centre wins
  // (ties: the first in row order, so the answer does not depend on anything else).
  const double radius = std::max(snap_m, 50.0);  // farther than 50 m: just "far"
  const int r = static_cast<int>(std::ceil(radius / L.pixel)) + 1;
  double best = std::numeric_limits<double>::infinity();
  Snap s;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const plan::Cell q{c.x + dx, c.y + dy};
      if (!ground.building_free(q)) continue;
      const double cx = L.left + (q.x + 0.5) * L.pixel, cy = L.top - (q.y + 0.5) * L.pixel;
      const double d = std::hypot(cx - x, cy - y);
      if (d < best) best = d, s = {cx, cy, d};
    }
  }
  if (best <= snap_m) return s;
  beyond_m = best;
  return std::nullopt;
}

bool plans(const PlannerOptions& o, PlannerKind k) {
  return std::find(o.planners.begin(), o.planners.end(), k) != o.planners.end();
}

plan::CostModel cost_model(PlannerKind planner, double ka, const PlannerOptions& o, double cell_m) {
  plan::CostModel m;
  m.cell_m = cell_m;
  if (planner == PlannerKind::Proposed) {
    m.ka = ka;
    m.mu = o.mu;
    m.per_metre = o.per_metre;
    m.heuristic = o.heuristic;
  }
  return m;
}

void SharedTrees::build(const SlotLayers& L, const std::vector<const Request*>& requests,
                        const std::vector<Endpoints>& ends, const PlannerOptions& o,
                        int min_requests, double max_bytes) {
  trees_.clear();  // the previous call's depots
  if (min_requests <= 0) return;
  std::map<std::tuple<double, int, int, plan::TreeDirection>, int> count;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const double ka = request_ka(*requests[i], o);
    const plan::Cell s = cell_of(L, ends[i].start_x, ends[i].start_y);
    const plan::Cell d = cell_of(L, ends[i].dest_x, ends[i].dest_y);
    ++count[{ka, s.x, s.y, plan::TreeDirection::FromRoot}];
    ++count[{ka, d.x, d.y, plan::TreeDirection::ToRoot}];
  }
  // The most shared endpoints first, while their trees fit in `max_bytes` (the others are
  // searched per request: the same cost, perhaps another of the equally cheap routes).
  std::vector<std::pair<int, std::tuple<double, int, int, plan::TreeDirection>>> shared;
  for (const auto& [k, n] : count)
    if (n >= min_requests) shared.emplace_back(-n, k);
  std::sort(shared.begin(), shared.end());
  const double tree_bytes =
      L.layers.empty() ? 0 : 12.0 * static_cast<double>(L.layers.front().grid.size());
  std::vector<Key> keys;
  for (const auto& [minus_n, k] : shared) {
    const auto& [ka, x, y, dir] = k;
    const std::size_t before = keys.size();
    for (const PlannerKind planner : o.planners) {
      if (planner == PlannerKind::Potential) continue;
      for (int h = 0; h < static_cast<int>(L.layers.size()); ++h)
        if (L.layers[static_cast<std::size_t>(h)].grid.free({x, y}))
          keys.emplace_back(planner, h, ka, x, y, dir);
    }
    if (max_bytes > 0 && static_cast<double>(keys.size()) * tree_bytes > max_bytes) {
      keys.resize(before);
      break;
    }
  }
  std::vector<std::unique_ptr<plan::ShortestPathTree>> built(keys.size());
  const long n = static_cast<long>(keys.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    const auto& [planner, h, ka, x, y, dir] = keys[static_cast<std::size_t>(i)];
    built[static_cast<std::size_t>(i)] = std::make_unique<plan::ShortestPathTree>(
        L.layers[static_cast<std::size_t>(h)].grid, plan::Cell{x, y},
        cost_model(planner, ka, o, L.pixel), dir);
  }
  for (std::size_t i = 0; i < keys.size(); ++i) trees_[keys[i]] = std::move(built[i]);
}

std::vector<double> SharedTrees::landmark_kas(const std::vector<const Request*>& requests,
                                              const PlannerOptions& o) {
  std::vector<double> kas;
  if (!plans(o, PlannerKind::Proposed)) return kas;
  for (const Request* r : requests) {
    const double ka = request_ka(*r, o);
    if (std::find(kas.begin(), kas.end(), ka) == kas.end()) kas.push_back(ka);
  }
  return kas;
}

void SharedTrees::build_landmarks(const SlotLayers& L, const std::vector<const Request*>& requests,
                                  const PlannerOptions& o, int count) {
  if (count <= 0) return;
  const std::vector<double> kas = landmark_kas(requests, o);
  std::vector<std::pair<int, double>> keys;
  for (double ka : kas)
    for (int h = 0; h < static_cast<int>(L.layers.size()); ++h)
      if (!landmarks_.count({h, ka})) keys.emplace_back(h, ka);  // kept from earlier chunks
  std::vector<std::unique_ptr<plan::Landmarks>> built(keys.size());
  const long n = static_cast<long>(keys.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    const auto& [h, ka] = keys[static_cast<std::size_t>(i)];
    built[static_cast<std::size_t>(i)] =
        std::make_unique<plan::Landmarks>(L.layers[static_cast<std::size_t>(h)].grid,
                                          cost_model(PlannerKind::Proposed, ka, o, L.pixel), count);
  }
  for (std::size_t i = 0; i < keys.size(); ++i) landmarks_[keys[i]] = std::move(built[i]);
}

double SharedTrees::bytes(long cells, int landmarks_each) const {
  return static_cast<double>(cells) *
         (12.0 * static_cast<double>(trees_.size()) +
          16.0 * landmarks_each * static_cast<double>(landmarks_.size()));
}

const plan::Landmarks* SharedTrees::landmarks(int layer, double ka) const {
  const auto it = landmarks_.find({layer, ka});
  return it == landmarks_.end() ? nullptr : it->second.get();
}

const plan::ShortestPathTree* SharedTrees::find(PlannerKind planner, int layer, double ka,
                                                plan::Cell c, plan::TreeDirection d) const {
  const auto it = trees_.find({planner, layer, ka, c.x, c.y, d});
  return it == trees_.end() ? nullptr : it->second.get();
}

namespace {

// Why a request cannot be planned at all (empty: it can): outside the area, one cell long, or
// starting or ending inside a building (take-off and landing are vertical from the ground).
std::string request_problem(const SlotLayers& L, RequestResult& out, const Endpoints& e) {
  out.start = cell_of(L, e.start_x, e.start_y);
  out.dest = cell_of(L, e.dest_x, e.dest_y);
  const plan::Grid& ground = L.layers.front().grid;
  if (!ground.inside(out.start) || !ground.inside(out.dest))
    return std::string(ground.inside(out.start) ? "destination" : "start") +
           " is outside the store's area";
  out.d0_m = std::hypot(e.dest_x - e.start_x, e.dest_y - e.start_y);
  if (out.d0_m < L.pixel) return "start and destination are in the same cell";
  const SlotLayer& bottom = L.layers.front();
  if (!bottom.building_free(out.start) || !bottom.building_free(out.dest))
    return std::string(bottom.building_free(out.start) ? "destination" : "start") +
           " is inside a building";
  return "";
}

// One planner's route on layer h (its climb and descent cross every layer below h).
HeightRoute plan_at_height(const SlotLayers& L, const std::vector<std::vector<float>>& distance,
                           const RequestResult& out, PlannerKind planner, std::size_t h,
                           const PlannerOptions& o, plan::Searcher& searcher,
                           const SharedTrees* trees) {
  const SlotLayer& layer = L.layers[h];
  HeightRoute r;
  r.planner = planner;
  r.layer = static_cast<int>(h);
  r.height_m = layer.height_m;
  bool start_free = true, dest_free = true;
  for (std::size_t k = 0; k <= h; ++k) {
    start_free = start_free && L.layers[k].building_free(out.start);
    dest_free = dest_free && L.layers[k].building_free(out.dest);
  }
  if (!start_free || !dest_free) {
    r.reason = std::string(start_free ? "destination" : "start") +
               " column blocked by a building (or its clearance) up to this height";
    return r;
  }
  // The alert limit closes cells at the flight height only (take-off and landing pass).
  for (const plan::Cell end : {out.start, out.dest}) {
    if (layer.grid.free(end)) continue;
    r.reason = std::string(end == out.start ? "start" : "destination") +
               " outside the alert limit at this height: availability " +
               format_g(layer.availability[layer.grid.index(end)], 3) + " below " +
               format_g(L.min_availability, 6);
    return r;
  }
  if (planner == PlannerKind::Potential) {
    plan::PotentialOptions po;
    po.escape = o.potential_escape;
    const auto p = plan::potential_field(layer.grid, distance[h], out.start, out.dest, po);
    r.found = p.found;
    r.local_minima = p.local_minima;
    r.reason = p.reason;
    r.path = p.path;
    r.horizontal_m = p.length_cells * L.pixel;
  } else {
    const int hi = static_cast<int>(h);
    // A depot's shortest-path tree serves its requests without a search.
    // The paper's heuristic is searched as such (a tree or ALT bound would give the optimum).
    const plan::CostModel model = cost_model(planner, out.ka, o, L.pixel);
    const bool paper = model.heuristic == plan::Heuristic::Manhattan;
    if (paper) trees = nullptr;
    const plan::ShortestPathTree* tree =
        trees ? trees->find(planner, hi, out.ka, out.start, plan::TreeDirection::FromRoot)
              : nullptr;
    plan::Cell other = out.dest;
    if (!tree && trees) {
      tree = trees->find(planner, hi, out.ka, out.dest, plan::TreeDirection::ToRoot);
      other = out.start;
    }
    const plan::Landmarks* landmarks =
        trees && planner == PlannerKind::Proposed ? trees->landmarks(hi, out.ka) : nullptr;
    const auto s = tree ? tree->route(other)
                        : searcher.search(layer.grid, out.start, out.dest, model, landmarks);
    r.found = s.found;
    r.expanded = s.expanded;
    r.cost = s.cost;
    if (paper && s.found) {
      plan::CostModel optimal = model;
      optimal.heuristic = plan::Heuristic::Octile;
      r.optimal_cost = searcher.search(layer.grid, out.start, out.dest, optimal).cost;
    }
    if (!s.found)
      r.reason = layer.unavailable_cells > 0
                     ? "no route within the alert limit at this height (" +
                           std::to_string(layer.unavailable_cells) +
                           " cells below the minimum availability are not flown)"
                     : "destination unreachable at this height";
    r.path = s.path;
    r.horizontal_m = s.length_m;
  }
  if (r.found) measure(L, layer, out, r, o.mu);
  return r;
}

// Height selection among routes [first, end): P(h) for the proposed planner, for the
// baselines P(h) or d(h) (PlannerOptions::baseline_by_p); ties go to the lower layer (listed
// first). The chosen route is marked, lifted into
// the 3D graph (--3d) and smoothed (--smooth).
void choose_height(const SlotLayers& L, RequestResult& out, std::size_t first, PlannerKind planner,
                   const PlannerOptions& o) {
  const bool by_p = planner == PlannerKind::Proposed || o.baseline_by_p;
  HeightRoute* best = nullptr;
  for (std::size_t k = first; k < out.routes.size(); ++k) {
    HeightRoute& r = out.routes[k];
    if (!r.found) continue;
    const double key = by_p ? r.p : r.distance_m;
    const double best_key =
        best ? (by_p ? best->p : best->distance_m) : std::numeric_limits<double>::infinity();
    if (key < best_key) best = &r;
  }
  if (!best) return;
  best->chosen = true;
  if (planner == PlannerKind::Proposed && o.plan_3d) {
    best->graph_cost =
        plan::lifted_route_cost(layer_stack(L, out.request.max_height_m), best->layer, best->path,
                                cost_model(planner, out.ka, o, L.pixel));
  }
  if (o.smooth) {
    smooth(L.layers[static_cast<std::size_t>(best->layer)], *best,
           cost_model(planner, out.ka, o, L.pixel));
  }
}

}  // namespace

RequestResult plan_request(const SlotLayers& L, const std::vector<std::vector<float>>& distance,
                           const Request& req, const Endpoints& e, const PlannerOptions& o,
                           plan::Searcher& searcher, const SharedTrees* trees) {
  RequestResult out;
  out.request = req;
  out.ka = request_ka(req, o);
  out.reason = req.error.empty() ? request_problem(L, out, e) : req.error;
  if (!out.reason.empty()) {
    out.status = "failed";
    return out;
  }
  for (const PlannerKind planner : o.planners) {
    const std::size_t first = out.routes.size();
    for (std::size_t h = 0; h < L.layers.size(); ++h) {
      if (req.max_height_m && L.layers[h].height_m > *req.max_height_m) continue;
      out.routes.push_back(plan_at_height(L, distance, out, planner, h, o, searcher, trees));
    }
    choose_height(L, out, first, planner, o);
  }
  if (o.plan_3d && plans(o, PlannerKind::Proposed))
    out.routes.push_back(plan_in_3d(L, out, o, req.max_height_m));
  bool any = false;
  for (const auto& r : out.routes) any |= r.found;
  if (!any) {
    out.status = "failed";
    out.reason = out.routes.empty() ? "no height layer allowed (max_height_m)"
                                    : "no route at any height: " + out.routes.front().reason;
  }
  return out;
}

}  // namespace canyon::planner
