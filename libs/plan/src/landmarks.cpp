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
  for (int k = 0; k < count && k < 8; ++k) {
    const Cell c = nearest_free(g, spots[k]);
    if (c.x < 0) break;
    from_.push_back(ShortestPathTree(g, c, m, TreeDirection::FromRoot).release_costs());
    to_.push_back(ShortestPathTree(g, c, m, TreeDirection::ToRoot).release_costs());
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
