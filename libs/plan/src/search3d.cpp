#include "canyon/plan/search3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include "grid_moves.hpp"

namespace canyon::plan {
namespace {

using detail::kSqrt2;
using detail::octile;
constexpr double kInf = std::numeric_limits<double>::infinity();

double cell_cost(const Grid& g, Cell c, const CostModel& m) {
  return (m.ka > 0 && !g.cost.empty()) ? g.cost[g.index(c)] : 0.0;
}

void check_stack(const LayerStack& s) {
  if (s.layers.empty() || s.layers.size() != s.heights_m.size())
    throw std::invalid_argument("3D planning: the layer stack is empty or heights are missing");
  for (std::size_t k = 1; k < s.layers.size(); ++k) {
    if (s.layers[k]->width != s.layers[0]->width || s.layers[k]->height != s.layers[0]->height)
      throw std::invalid_argument("3D planning: layers differ in size");
    if (!(s.heights_m[k] > s.heights_m[k - 1]))
      throw std::invalid_argument("3D planning: layer heights must increase");
  }
}

}  // namespace

Search3dResult search_3d(const LayerStack& s, Cell start, Cell goal, const CostModel& m) {
  check_stack(s);
  Search3dResult out;
  const Grid& g0 = *s.layers[0];
  if (!g0.free(start) || !g0.free(goal)) return out;
  const std::size_t per_layer = g0.size(), layers = s.layers.size();
  const std::size_t n = per_layer * layers;
  std::vector<double> g(n, kInf);
  std::vector<std::uint32_t> parent(n, 0);
  std::vector<std::uint8_t> closed(n, 0);
  const double floor_rate = distance_weight(m);  // least cost per metre
  const auto h = [&](Cell c, int k) {
    return floor_rate * (m.cell_m * octile(goal.x - c.x, goal.y - c.y) +
                         (s.heights_m[static_cast<std::size_t>(k)] - s.heights_m[0]));
  };
  using Entry = std::pair<double, std::uint32_t>;  // (f, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto id = [&](Cell c, int k) {
    return static_cast<std::uint32_t>(static_cast<std::size_t>(k) * per_layer + g0.index(c));
  };
  const auto node = [&](std::uint32_t v) {
    const std::size_t k = v / per_layer, i = v % per_layer;
    return Node3{{static_cast<int>(i % static_cast<std::size_t>(g0.width)),
                  static_cast<int>(i / static_cast<std::size_t>(g0.width))},
                 static_cast<int>(k)};
  };
  const std::uint32_t s0 = id(start, 0), goal_id = id(goal, 0);
  g[s0] = 0;
  open.push({h(start, 0), s0});
  while (!open.empty()) {
    const std::uint32_t v = open.top().second;  // (no structured binding: lambdas use it)
    open.pop();
    if (closed[v]) continue;
    closed[v] = 1;
    ++out.expanded;
    if (v == goal_id) break;
    const Node3 a = node(v);
    const Grid& grid = *s.layers[static_cast<std::size_t>(a.layer)];
    const auto relax = [&](Cell c, int k, double length_m) {
      const std::uint32_t w = id(c, k);
      if (closed[w]) return;
      const double cost =
          g[v] + step_cost(m, length_m, cell_cost(*s.layers[static_cast<std::size_t>(k)], c, m));
      if (cost < g[w]) {
        g[w] = cost;
        parent[w] = v;
        open.push({cost + h(c, k), w});
      }
    };
    for (int d = 0; d < 8; ++d) {
      const int dx = detail::kMoveDx[d], dy = detail::kMoveDy[d];
      if (!grid.can_move(a.cell, dx, dy)) continue;
      relax({a.cell.x + dx, a.cell.y + dy}, a.layer, detail::kMoveLength[d] * m.cell_m);
    }
    for (int dk : {-1, 1}) {
      const int k = a.layer + dk;
      if (k < 0 || k >= static_cast<int>(layers)) continue;
      if (!s.layers[static_cast<std::size_t>(k)]->free(a.cell)) continue;
      relax(a.cell, k,
            std::abs(s.heights_m[static_cast<std::size_t>(k)] -
                     s.heights_m[static_cast<std::size_t>(a.layer)]));
    }
  }
  if (g[goal_id] == kInf) return out;
  out.found = true;
  out.cost = g[goal_id];
  for (std::uint32_t v = goal_id;; v = parent[v]) {
    out.path.push_back(node(v));
    if (v == s0) break;
  }
  std::reverse(out.path.begin(), out.path.end());
  for (std::size_t i = 1; i < out.path.size(); ++i) {
    const Node3 &p = out.path[i - 1], &q = out.path[i];
    if (p.layer != q.layer) {
      out.vertical_m += std::abs(s.heights_m[static_cast<std::size_t>(q.layer)] -
                                 s.heights_m[static_cast<std::size_t>(p.layer)]);
    } else {
      out.horizontal_m += (p.cell.x != q.cell.x && p.cell.y != q.cell.y ? kSqrt2 : 1.0) * m.cell_m;
    }
  }
  return out;
}

double lifted_route_cost(const LayerStack& s, int layer, const std::vector<Cell>& path,
                         const CostModel& m) {
  check_stack(s);
  if (path.empty() || layer < 0 || layer >= static_cast<int>(s.layers.size())) return kInf;
  double cost = 0;
  // Climb at the first cell: one vertical move per layer, each into a free cell.
  const Cell c0 = path.front();
  for (int k = 1; k <= layer; ++k) {
    const Grid& upper = *s.layers[static_cast<std::size_t>(k)];
    if (!upper.free(c0) || !s.layers[static_cast<std::size_t>(k - 1)]->free(c0)) return kInf;
    cost += step_cost(
        m, s.heights_m[static_cast<std::size_t>(k)] - s.heights_m[static_cast<std::size_t>(k - 1)],
        cell_cost(upper, c0, m));
  }
  const Grid& g = *s.layers[static_cast<std::size_t>(layer)];
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Cell a = path[i - 1], b = path[i];
    cost += step_cost(m, (a.x != b.x && a.y != b.y ? kSqrt2 : 1.0) * m.cell_m, cell_cost(g, b, m));
  }
  // Descent: from `layer` down to 0, each move into the lower cell.
  const Cell d = path.back();
  for (int k = layer - 1; k >= 0; --k) {
    const Grid& lower = *s.layers[static_cast<std::size_t>(k)];
    if (!lower.free(d)) return kInf;
    cost += step_cost(
        m, s.heights_m[static_cast<std::size_t>(k + 1)] - s.heights_m[static_cast<std::size_t>(k)],
        cell_cost(lower, d, m));
  }
  return cost;
}

}  // namespace canyon::plan
