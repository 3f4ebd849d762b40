#include "canyon/plan/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/plan/landmarks.hpp"
#include "grid_moves.hpp"

namespace canyon::plan {

using detail::kSqrt2;
using detail::octile;

Searcher::Searcher() = default;
Searcher::~Searcher() = default;
Searcher::Searcher(Searcher&&) noexcept = default;
Searcher& Searcher::operator=(Searcher&&) noexcept = default;

SearchResult Searcher::search(const Grid& grid, Cell start, Cell goal, const CostModel& m,
                              const Landmarks* landmarks) {
  SearchResult out;
  if (!grid.free(start) || !grid.free(goal)) return out;
  const std::size_t n = grid.size();
  if (node_.size() != n) {
    node_.assign(n, Node{});
    generation_ = 0;
  }
  // A node's stamp is 2 * generation while open, + 1 once closed; older stamps mean unseen.
  if (++generation_ >= 0x7fffffffu) {
    for (Node& v : node_) v.stamp = 0;
    generation_ = 1;
  }
  const unsigned open_stamp = 2 * generation_, closed_stamp = open_stamp + 1;
  const bool with_cost = m.ka > 0 && !grid.cost.empty();
  // Least cost of a metre of route: the distance term alone (the CP term is >= 0).
  const double per_cell = (with_cost ? distance_weight(m) : 1.0) * m.cell_m;
  const auto goal_index = static_cast<unsigned>(grid.index(goal));
  const auto h = [&](int x, int y, std::size_t k) {
    switch (m.heuristic) {
      case Heuristic::Octile: {
        const double o = per_cell * octile(goal.x - x, goal.y - y);
        return landmarks ? std::max(o, landmarks->lower_bound(k, goal_index)) : o;
      }
      case Heuristic::Manhattan:
        // The paper's F = G + M (eq. 9): M the Manhattan distance in metres, not scaled by the
        // least cost per metre; an overestimate of the remaining cost, so routes may cost more
        // than the optimum.
        return m.cell_m * (std::abs(goal.x - x) + std::abs(goal.y - y));
      case Heuristic::None:
        return 0.0;
    }
    return 0.0;
  };
  const auto s = static_cast<unsigned>(grid.index(start));
  const int w = grid.width;
  const detail::MoveOffsets offsets(w);
  double step_of_move[8];
  for (int i = 0; i < 8; ++i) step_of_move[i] = detail::kMoveLength[i] * m.cell_m;
  const float* cost = with_cost ? grid.cost.data() : nullptr;
  // An infinite bound at the start (ALT: a landmark reaches one end but not the other) means the
  // goal is unreachable: no search.
  const double h_start = h(start.x, start.y, s);
  if (!std::isfinite(h_start)) return out;
  const auto run = [&](auto& open) {
    node_[s] = {0.0, h_start, s, open_stamp};
    open.push(node_[s].h, s);
    while (!open.empty()) {
      const unsigned u = open.pop().second;
      Node& nu = node_[u];
      if (nu.stamp == closed_stamp) continue;  // a stale entry (lazy deletion)
      nu.stamp = closed_stamp;
      ++out.expanded;
      if (u == goal_index) break;
      const int x = static_cast<int>(u % static_cast<unsigned>(w));
      const int y = static_cast<int>(u / static_cast<unsigned>(w));
      const double g = nu.g;
      unsigned moves = detail::allowed_moves(grid, offsets, u, x, y);
      while (moves) {
        const int i = __builtin_ctz(moves);
        moves &= moves - 1;
        const auto k = static_cast<unsigned>(static_cast<long>(u) + offsets.d[i]);
        Node& nk = node_[k];
        if (nk.stamp == closed_stamp) continue;
        const double len = step_of_move[i];
        const double ng = g + (cost ? step_cost(m, len, cost[k]) : len);
        if (nk.stamp == open_stamp) {
          if (ng >= nk.g) continue;
        } else {
          nk.h = h(x + detail::kMoveDx[i], y + detail::kMoveDy[i], k);
        }
        nk.g = ng;
        nk.parent = u;
        nk.stamp = open_stamp;
        open.push(ng + nk.h, k);
      }
    }
  };
  // The octile bound (alone or with landmarks) and none are consistent: f never decreases, so
  // the monotone radix heap applies. The paper's Manhattan bound is not: a 4-ary heap.
  if (m.heuristic == Heuristic::Manhattan) {
    detail::QuadHeap heap(heap_);
    run(heap);
  } else {
    if (!radix_) radix_ = std::make_unique<detail::RadixHeap>();
    radix_->clear();
    run(*radix_);
  }
  if (node_[goal_index].stamp != closed_stamp) return out;
  out.found = true;
  out.cost = node_[goal_index].g;
  for (unsigned k = goal_index;; k = node_[k].parent) {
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
