#include "canyon/plan/landmarks.hpp"

#include <cmath>

#include "canyon/plan/shortest_path_tree.hpp"

namespace canyon::plan {
namespace {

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
  std::vector<std::vector<double>> from, to;
  // With the paper's per-step cost, a route's reverse costs the same except for the CP of its
  // end cells (the reverse enters the start instead of the end), so the tree towards L is the
  // tree from L shifted per cell: cost(v, L) = cost(L, v) - c(v) + c(L), c = ka mu CP. That
  // halves the Dijkstras. The per-metre variant weighs CP by the step entering the cell, which
  // differs between a route and its reverse: there both trees are computed.
  const bool with_cost = m.ka > 0 && !g.cost.empty();
  for (int k = 0; k < count && k < 8; ++k) {
    const Cell c = nearest_free(g, spots[k]);
    if (c.x < 0) break;
    from.push_back(ShortestPathTree(g, c, m, TreeDirection::FromRoot).release_costs());
    if (m.per_metre && with_cost) {
      to.push_back(ShortestPathTree(g, c, m, TreeDirection::ToRoot).release_costs());
      continue;
    }
    std::vector<double> back = from.back();
    if (with_cost) {
      const double weight = m.ka * m.mu;
      const double at_root = weight * g.cost[g.index(c)];
      for (std::size_t v = 0; v < back.size(); ++v)
        back[v] = back[v] - weight * g.cost[v] + at_root;
    }
    to.push_back(std::move(back));
  }
  // Interleaved per cell (see bounds_): a bound reads one or two cache lines per cell instead
  // of one per landmark and direction.
  count_ = from.size();
  bounds_.resize(g.size() * 2 * count_);
  for (std::size_t v = 0; v < g.size(); ++v) {
    for (std::size_t k = 0; k < count_; ++k) {
      bounds_[(v * count_ + k) * 2] = from[k][v];
      bounds_[(v * count_ + k) * 2 + 1] = to[k][v];
    }
  }
}

double Landmarks::lower_bound(std::size_t u, std::size_t t) const {
  // Unreachable cells hold +inf. No finiteness tests: inf - inf is NaN, which std::max(best, x)
  // ignores; x = -inf is ignored too; x = +inf (t unreachable from a landmark that reaches u, or
  // the reverse) means u cannot reach t at all (moves are symmetric, so reachability is), and
  // an infinite bound is then exact.
  double best = 0;
  const double* bu = bounds_.data() + u * 2 * count_;
  const double* bt = bounds_.data() + t * 2 * count_;
  for (std::size_t k = 0; k < count_; ++k) {
    best = std::max(best, bt[2 * k] - bu[2 * k]);
    best = std::max(best, bu[2 * k + 1] - bt[2 * k + 1]);
  }
  return best;
}

}  // namespace canyon::plan
