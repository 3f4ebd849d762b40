#include "canyon/plan/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

namespace canyon::plan {
namespace {

constexpr double kTouch = 1e-9;  // cells within this distance (in cells) of the segment count

Point2 centre(Cell c) {
  return {c.x + 0.5, c.y + 0.5};
}

double turn_rad(Point2 a, Point2 b, Point2 c) {
  const double h0 = std::atan2(b.y - a.y, b.x - a.x), h1 = std::atan2(c.y - b.y, c.x - b.x);
  double d = std::abs(h1 - h0);
  return d > M_PI ? 2 * M_PI - d : d;
}

}  // namespace

std::vector<CellSpan> cells_touched(Point2 a, Point2 b) {
  std::vector<CellSpan> out;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len = std::hypot(dx, dy);
  // Interior crossings: split the segment at every integer x and y line; each piece lies in
  // one cell, found from its midpoint.
  std::vector<double> ts = {0.0, 1.0};
  auto crossings = [&](double p0, double d) {
    if (d == 0) return;
    const double lo = std::min(p0, p0 + d), hi = std::max(p0, p0 + d);
    for (double k = std::ceil(lo); k <= hi; k += 1.0) {
      const double t = (k - p0) / d;
      if (t > 0 && t < 1) ts.push_back(t);
    }
  };
  crossings(a.x, dx);
  crossings(a.y, dy);
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] <= 0) continue;
    const double tm = 0.5 * (ts[i] + ts[i + 1]);
    const Cell c{static_cast<int>(std::floor(a.x + tm * dx)),
                 static_cast<int>(std::floor(a.y + tm * dy))};
    if (!out.empty() && out.back().cell == c) {
      out.back().length += (ts[i + 1] - ts[i]) * len;
    } else {
      out.push_back({c, (ts[i + 1] - ts[i]) * len});
    }
  }
  // Boundary touches: at every split point, the cells whose closed square contains it (a line
  // crossing touches 2 cells, a corner 4), each listed once (a set, not a scan of `out`: the DP
  // asks for hundreds of long segments per route).
  std::unordered_set<std::uint64_t> listed;
  const auto key = [](Cell c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x)) << 32) |
           static_cast<std::uint32_t>(c.y);
  };
  for (const auto& s : out) listed.insert(key(s.cell));
  auto add_touch = [&](Cell c) {
    if (listed.insert(key(c)).second) out.push_back({c, 0.0});
  };
  for (double t : ts) {
    const double px = a.x + t * dx, py = a.y + t * dy;
    const int x0 = static_cast<int>(std::floor(px - kTouch)),
              x1 = static_cast<int>(std::floor(px + kTouch));
    const int y0 = static_cast<int>(std::floor(py - kTouch)),
              y1 = static_cast<int>(std::floor(py + kTouch));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) add_touch({x, y});
  }
  return out;
}

bool segment_free(const Grid& grid, Point2 a, Point2 b) {
  for (const CellSpan& s : cells_touched(a, b))
    if (!grid.free(s.cell)) return false;
  return true;
}

namespace {

double spans_cost(const Grid& grid, const CostModel& m, const std::vector<CellSpan>& spans) {
  double cost = 0;
  for (const CellSpan& s : spans) {
    if (s.length <= 0) continue;
    const double cp = (m.ka > 0 && !grid.cost.empty()) ? grid.cost[grid.index(s.cell)] : 0.0;
    cost += s.length * m.cell_m * (m.ka > 0 ? distance_weight(m) + m.ka * m.mu * cp : 1.0);
  }
  return cost;
}

}  // namespace

double segment_cost(const Grid& grid, const CostModel& m, Point2 a, Point2 b) {
  return spans_cost(grid, m, cells_touched(a, b));
}

std::optional<double> free_segment_cost(const Grid& grid, const CostModel& m, Point2 a, Point2 b) {
  const auto spans = cells_touched(a, b);
  for (const CellSpan& s : spans)
    if (!grid.free(s.cell)) return std::nullopt;
  return spans_cost(grid, m, spans);
}

RouteShape route_shape(const std::vector<Point2>& p, double cell_m) {
  RouteShape s;
  for (std::size_t i = 1; i < p.size(); ++i) {
    s.length_m += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y) * cell_m;
  }
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double h0 = std::atan2(p[i].y - p[i - 1].y, p[i].x - p[i - 1].x);
    const double h1 = std::atan2(p[i + 1].y - p[i].y, p[i + 1].x - p[i].x);
    double d = std::abs(h1 - h0);
    if (d > M_PI) d = 2 * M_PI - d;
    if (d <= 1e-6) continue;
    ++s.turns;
    const double deg = d * 180.0 / M_PI;
    s.total_turn_deg += deg;
    s.max_turn_deg = std::max(s.max_turn_deg, deg);
  }
  return s;
}

namespace {

// Rounds every turn sharper than kFilletFromDeg inside the cell of its vertex: the corner
// a - j - b, with a and b on the two segments kFilletRadius cells from the vertex's cell
// centre j, becomes a quadratic Bezier arc with control point j, as a polyline of
// ceil(turn / kFilletStepDeg) chords. a, b and j lie in j's (free) cell and the arc stays in
// their triangle, so in the cell: nothing new is touched. The arc is shorter than a-j-b in the
// same cell, so the cost (per-metre integral) only goes down.
constexpr double kFilletFromDeg = 40, kFilletStepDeg = 30, kFilletRadius = 0.45;

std::vector<Point2> fillet_corners(const std::vector<Point2>& p) {
  if (p.size() < 3) return p;
  std::vector<Point2> out = {p.front()};
  for (std::size_t m = 1; m + 1 < p.size(); ++m) {
    const Point2 j = p[m];
    const double deg = turn_rad(p[m - 1], j, p[m + 1]) * 180.0 / M_PI;
    if (deg <= kFilletFromDeg) {
      out.push_back(j);
      continue;
    }
    auto towards = [&](Point2 q) {
      const double d = std::hypot(q.x - j.x, q.y - j.y);
      const double r = std::min(kFilletRadius, 0.5 * d);  // never past the segment's middle
      return Point2{j.x + (q.x - j.x) * r / d, j.y + (q.y - j.y) * r / d};
    };
    const Point2 a = towards(p[m - 1]), b = towards(p[m + 1]);
    const int chords = static_cast<int>(std::ceil(deg / kFilletStepDeg));
    for (int k = 0; k <= chords; ++k) {
      const double t = static_cast<double>(k) / chords, u = 1 - t;
      out.push_back({u * u * a.x + 2 * u * t * j.x + t * t * b.x,
                     u * u * a.y + 2 * u * t * j.y + t * t * b.y});
    }
  }
  out.push_back(p.back());
  return out;
}

}  // namespace

SmoothedRoute smooth_route(const Grid& grid, const CostModel& model, const std::vector<Cell>& path,
                           int max_reach) {
  SmoothedRoute out;
  const std::size_t n = path.size();
  std::vector<Point2> grid_points(n);
  for (std::size_t i = 0; i < n; ++i) grid_points[i] = centre(path[i]);
  out.before = route_shape(grid_points, model.cell_m);
  // step[i]: the grid route's own step i -> i + 1 (its cost before, and a DP candidate).
  std::vector<double> step(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    step[i - 1] = segment_cost(grid, model, grid_points[i - 1], grid_points[i]);
    out.cost_before += step[i - 1];
  }
  if (n < 3) {
    out.points = grid_points;
    out.cost_after = out.cost_before;
    out.after = out.before;
    return out;
  }
  // best[j]: cheapest chain cost to vertex j; hops[j] its vertex count; from[j] its predecessor.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> best(n, kInf);
  std::vector<int> hops(n, 0);
  std::vector<std::size_t> from(n, 0);
  best[0] = 0;
  // Ties within this relative margin prefer fewer vertices (straight runs cost exactly the same
  // as their steps, up to rounding).
  auto better = [](double c, int h, double bc, int bh) {
    if (bc == kInf) return true;
    const double eps = 1e-9 * std::max(1.0, std::abs(bc));
    return c < bc - eps || (c <= bc + eps && h < bh);
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (best[i] == kInf) continue;
    const std::size_t last = std::min(n - 1, i + static_cast<std::size_t>(std::max(1, max_reach)));
    for (std::size_t j = i + 1; j <= last; ++j) {
      // The route's own step (j = i + 1) is always allowed: the planner checked it. One
      // traversal of the segment gives both whether it is free and its cost.
      double segment = 0;
      if (j == i + 1) {
        segment = step[i];
      } else if (const auto c = free_segment_cost(grid, model, grid_points[i], grid_points[j])) {
        segment = *c;
      } else {
        break;
      }
      const double c = best[i] + segment;
      if (better(c, hops[i] + 1, best[j], hops[j])) {
        best[j] = c;
        hops[j] = hops[i] + 1;
        from[j] = i;
      }
    }
  }
  std::vector<std::size_t> chain = {n - 1};
  while (chain.back() != 0) chain.push_back(from[chain.back()]);
  std::reverse(chain.begin(), chain.end());
  std::vector<Point2> shortcut;
  for (std::size_t k : chain) shortcut.push_back(grid_points[k]);
  out.points = fillet_corners(shortcut);
  for (std::size_t k = 1; k < out.points.size(); ++k)
    out.cost_after += segment_cost(grid, model, out.points[k - 1], out.points[k]);
  out.after = route_shape(out.points, model.cell_m);
  return out;
}

}  // namespace canyon::plan
