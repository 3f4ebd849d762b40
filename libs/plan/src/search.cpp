#include "canyon/plan/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/plan/landmarks.hpp"

namespace canyon::plan {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

struct Move {
  int dx, dy;
  double length;  // in cells
};
constexpr Move kMoves[8] = {{1, 0, 1},      {-1, 0, 1},      {0, 1, 1},       {0, -1, 1},
                            {1, 1, kSqrt2}, {1, -1, kSqrt2}, {-1, 1, kSqrt2}, {-1, -1, kSqrt2}};

double octile(int dx, int dy) {
  dx = std::abs(dx), dy = std::abs(dy);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

}  // namespace

SearchResult Searcher::search(const Grid& grid, Cell start, Cell goal, const CostModel& m,
                              const Landmarks* landmarks) {
  SearchResult out;
  if (!grid.free(start) || !grid.free(goal)) return out;
  const std::size_t n = grid.size();
  if (g_.size() != n) {
    g_.assign(n, 0);
    parent_.assign(n, 0);
    stamp_.assign(n, 0);
    closed_.assign(n, 0);
    generation_ = 0;
  }
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  const bool with_cost = m.ka > 0 && !grid.cost.empty();
  // Least cost of a metre of route: the distance term alone (the CP term is >= 0).
  const double per_cell = (with_cost ? 1.0 - m.ka : 1.0) * m.cell_m;
  const std::size_t goal_cell = grid.index(goal);
  const auto h = [&](int x, int y) {
    if (landmarks && m.heuristic == Heuristic::Octile) {
      return std::max(per_cell * octile(goal.x - x, goal.y - y),
                      landmarks->lower_bound(grid.index({x, y}), goal_cell));
    }
    switch (m.heuristic) {
      case Heuristic::Octile:
        return per_cell * octile(goal.x - x, goal.y - y);
      case Heuristic::Manhattan:
        return per_cell * (std::abs(goal.x - x) + std::abs(goal.y - y));
      case Heuristic::None:
        return 0.0;
    }
    return 0.0;
  };
  const auto greater = [](const Entry& a, const Entry& b) { return a.f > b.f; };
  heap_.clear();
  const unsigned s = static_cast<unsigned>(grid.index(start));
  const unsigned goal_index = static_cast<unsigned>(grid.index(goal));
  g_[s] = 0;
  stamp_[s] = generation_;
  closed_[s] = 0;
  parent_[s] = s;
  heap_.push_back({h(start.x, start.y), s});
  const int w = grid.width;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const Entry e = heap_.back();
    heap_.pop_back();
    if (closed_[e.node]) continue;  // a stale entry (lazy deletion)
    closed_[e.node] = 1;
    ++out.expanded;
    if (e.node == goal_index) break;
    const int x = static_cast<int>(e.node % static_cast<unsigned>(w));
    const int y = static_cast<int>(e.node / static_cast<unsigned>(w));
    const double g = g_[e.node];
    for (const Move& mv : kMoves) {
      if (!grid.can_move({x, y}, mv.dx, mv.dy)) continue;
      const Cell next{x + mv.dx, y + mv.dy};
      const unsigned k = static_cast<unsigned>(grid.index(next));
      const bool seen = stamp_[k] == generation_;
      if (seen && closed_[k]) continue;
      const double len = mv.length * m.cell_m;
      const double step = with_cost ? step_cost(m, len, grid.cost[k]) : len;
      const double ng = g + step;
      if (seen && ng >= g_[k]) continue;
      if (!seen) {
        stamp_[k] = generation_;
        closed_[k] = 0;
      }
      g_[k] = ng;
      parent_[k] = e.node;
      heap_.push_back({ng + h(next.x, next.y), k});
      std::push_heap(heap_.begin(), heap_.end(), greater);
    }
  }
  if (stamp_[goal_index] != generation_ || !closed_[goal_index]) return out;
  out.found = true;
  out.cost = g_[goal_index];
  for (unsigned k = goal_index;; k = parent_[k]) {
    out.path.push_back({static_cast<int>(k % static_cast<unsigned>(w)),
                        static_cast<int>(k / static_cast<unsigned>(w))});
    if (k == s) break;
  }
  std::reverse(out.path.begin(), out.path.end());
  out.length_m = path_length_cells(out.path) * m.cell_m;
  return out;
}

double path_length_cells(const std::vector<Cell>& path) {
  double cells = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool diagonal = path[i].x != path[i - 1].x && path[i].y != path[i - 1].y;
    cells += diagonal ? kSqrt2 : 1.0;
  }
  return cells;
}

}  // namespace canyon::plan
