#include "canyon/plan/landmarks.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace canyon::plan {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// Dijkstra costs from (`forward`) or to the root over every free cell.
std::vector<double> costs(const Grid& g, Cell root, const CostModel& m, bool forward) {
  std::vector<double> d(g.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, unsigned>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const bool with_cost = m.ka > 0 && !g.cost.empty();
  const auto r = static_cast<unsigned>(g.index(root));
  d[r] = 0;
  open.push({0, r});
  while (!open.empty()) {
    const auto [c, u] = open.top();
    open.pop();
    if (c > d[u]) continue;
    const int x = static_cast<int>(u % static_cast<unsigned>(g.width));
    const int y = static_cast<int>(u / static_cast<unsigned>(g.width));
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        const Cell n{x + dx, y + dy};
        if (!g.free(n)) continue;
        if (dx && dy && (!g.free({x + dx, y}) || !g.free({x, y + dy}))) continue;
        const auto k = static_cast<unsigned>(g.index(n));
        const double len = (dx && dy ? kSqrt2 : 1.0) * m.cell_m;
        const double step = with_cost ? step_cost(m, len, g.cost[forward ? k : u]) : len;
        if (c + step < d[k]) {
          d[k] = c + step;
          open.push({d[k], k});
        }
      }
    }
  }
  return d;
}

Cell nearest_free(const Grid& g, Cell target) {
  Cell best{-1, -1};
  long best_d = -1;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (g.blocked[g.index({x, y})]) continue;
      const long d = static_cast<long>(x - target.x) * (x - target.x) +
                     static_cast<long>(y - target.y) * (y - target.y);
      if (best_d < 0 || d < best_d) best_d = d, best = {x, y};
    }
  }
  return best;
}

}  // namespace

Landmarks::Landmarks(const Grid& g, const CostModel& m, int count) : model_(m) {
  const int w = g.width - 1, h = g.height - 1;
  const Cell spots[8] = {{0, 0},     {w, h},     {w, 0},     {0, h},
                         {w / 2, 0}, {w / 2, h}, {0, h / 2}, {w, h / 2}};
  for (int k = 0; k < count && k < 8; ++k) {
    const Cell c = nearest_free(g, spots[k]);
    if (c.x < 0) break;
    from_.push_back(costs(g, c, m, true));
    to_.push_back(costs(g, c, m, false));
  }
}

double Landmarks::lower_bound(std::size_t u, std::size_t t) const {
  double best = 0;
  for (std::size_t k = 0; k < from_.size(); ++k) {
    const double lt = from_[k][t], lu = from_[k][u];
    if (std::isfinite(lt) && std::isfinite(lu)) best = std::max(best, lt - lu);
    const double ul = to_[k][u], tl = to_[k][t];
    if (std::isfinite(ul) && std::isfinite(tl)) best = std::max(best, ul - tl);
  }
  return best;
}

}  // namespace canyon::plan
