#include "mission_waypoints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace canyon::planner {
namespace {

// CP and ground along one straight leg on a layer, and whether the leg is free (every cell it
// touches inside the grid and no obstacle: plan::segment_free's rule, in the same traversal).
struct LegStats {
  bool free = true;
  double length = 0, cp_integral = 0, max_cp = 0;
  double ground_min = std::numeric_limits<double>::infinity();
  double ground_max = -std::numeric_limits<double>::infinity();
};

LegStats leg_stats(const SlotLayers& L, int layer, plan::Point2 a, plan::Point2 b) {
  const plan::Grid& g = L.layers[static_cast<std::size_t>(layer)].grid;
  LegStats s;
  for (const plan::CellSpan& span : plan::cells_touched(a, b)) {
    s.free = s.free && g.free(span.cell);
    if (!g.inside(span.cell)) continue;
    const std::size_t i = g.index(span.cell);
    const double cp = g.cost.empty() ? 0.0 : static_cast<double>(g.cost[i]);
    s.length += span.length;
    s.cp_integral += span.length * cp;
    s.max_cp = std::max(s.max_cp, cp);
    if (!L.ground_m.empty()) {
      s.ground_min = std::min(s.ground_min, static_cast<double>(L.ground_m[i]));
      s.ground_max = std::max(s.ground_max, static_cast<double>(L.ground_m[i]));
    }
  }
  return s;
}

bool same_direction(plan::Point2 a, plan::Point2 b, plan::Point2 c) {
  const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
  const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
  return std::abs(cross) < 1e-9 && dot > 0;
}

std::vector<MissionPoint> route_points(const HeightRoute& r) {
  std::vector<MissionPoint> pts;
  if (r.smoothed) {
    for (const auto& p : r.smoothed->points) pts.push_back({p, r.layer});
    return pts;
  }
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    const int layer = r.path_layers.empty() ? r.layer : r.path_layers[k];
    pts.push_back({{r.path[k].x + 0.5, r.path[k].y + 0.5}, layer});
  }
  return pts;
}

std::vector<MissionPoint> collinear_dropped(const std::vector<MissionPoint>& pts) {
  std::vector<MissionPoint> out;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const bool interior = k > 0 && k + 1 < pts.size();
    if (interior && pts[k - 1].layer == pts[k].layer && pts[k + 1].layer == pts[k].layer &&
        same_direction(out.back().at, pts[k].at, pts[k + 1].at))
      continue;
    out.push_back(pts[k]);
  }
  return out;
}

// Greedy thinning of one run of points on one layer, [s, e] inclusive, appended to `out`
// (without pts[s], which the caller has placed).
void thin_run(const SlotLayers& L, const std::vector<MissionPoint>& pts, std::size_t s,
              std::size_t e, std::vector<MissionPoint>& out) {
  const int layer = pts[s].layer;
  const bool follows_ground =
      !L.layers[static_cast<std::size_t>(layer)].elevation_m && !L.ground_m.empty();
  std::size_t i = s;
  while (i < e) {
    std::size_t best = i + 1;
    // The run's own CP from pts[i] on, accumulated leg by leg.
    LegStats run = leg_stats(L, layer, pts[i].at, pts[i + 1].at);
    for (std::size_t k = i + 2; k <= e; ++k) {
      const LegStats step = leg_stats(L, layer, pts[k - 1].at, pts[k].at);
      run.length += step.length;
      run.cp_integral += step.cp_integral;
      run.max_cp = std::max(run.max_cp, step.max_cp);
      const LegStats leg = leg_stats(L, layer, pts[i].at, pts[k].at);
      if (!leg.free) break;
      const double leg_mean = leg.length > 0 ? leg.cp_integral / leg.length : 0;
      const double run_mean = run.length > 0 ? run.cp_integral / run.length : 0;
      if (leg_mean > run_mean + kMissionCpTolerance || leg.max_cp > run.max_cp) break;
      if (follows_ground && leg.ground_max - leg.ground_min > kMissionGroundStep_m) break;
      best = k;
    }
    out.push_back(pts[best]);
    i = best;
  }
}

}  // namespace

double polyline_mean_cp(const SlotLayers& L, const std::vector<MissionPoint>& pts) {
  double length = 0, integral = 0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    if (pts[k].layer != pts[k - 1].layer) continue;  // a climb or descent: no horizontal leg
    const LegStats s = leg_stats(L, pts[k].layer, pts[k - 1].at, pts[k].at);
    length += s.length;
    integral += s.cp_integral;
  }
  return length > 0 ? integral / length : 0;
}

MissionPath mission_path(const SlotLayers& L, const HeightRoute& r) {
  MissionPath out;
  const std::vector<MissionPoint> pts = route_points(r);
  if (pts.empty()) return out;
  out.route_mean_cp = polyline_mean_cp(L, pts);
  out.points.push_back(pts.front());
  std::size_t s = 0;
  while (s + 1 < pts.size()) {
    std::size_t e = s;
    while (e + 1 < pts.size() && pts[e + 1].layer == pts[s].layer) ++e;
    if (e == s) {  // a layer change: keep the step as it is
      out.points.push_back(pts[s + 1]);
      s = s + 1;
      continue;
    }
    thin_run(L, pts, s, e, out.points);
    s = e;
  }
  out.mean_cp = polyline_mean_cp(L, out.points);
  if (out.mean_cp > out.route_mean_cp + kMissionCpTolerance) {
    out.points = collinear_dropped(pts);
    out.mean_cp = polyline_mean_cp(L, out.points);
    out.collinear_only = true;
  }
  return out;
}

}  // namespace canyon::planner
