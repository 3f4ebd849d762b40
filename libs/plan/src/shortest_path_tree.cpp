#include "canyon/plan/shortest_path_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_moves.hpp"

namespace canyon::plan {

ShortestPathTree::ShortestPathTree(const Grid& g, Cell root, const CostModel& m,
                                   TreeDirection direction)
    : width_(g.width), height_(g.height), cell_m_(m.cell_m), root_(root), direction_(direction) {
  const double inf = std::numeric_limits<double>::infinity();
  cost_.assign(g.size(), inf);
  next_.assign(g.size(), 0);
  if (!g.free(root)) return;
  const bool with_cost = m.ka > 0 && !g.cost.empty();
  const float* cp = with_cost ? g.cost.data() : nullptr;
  detail::RadixHeap open;  // Dijkstra's keys never decrease
  const auto r = static_cast<unsigned>(g.index(root));
  cost_[r] = 0;
  next_[r] = r;
  open.push(0, r);
  std::vector<unsigned char> done(g.size(), 0);
  const detail::MoveOffsets offsets(g.width);
  double len[8];
  for (int i = 0; i < 8; ++i) len[i] = detail::kMoveLength[i] * m.cell_m;
  const bool from_root = direction == TreeDirection::FromRoot;
  while (!open.empty()) {
    const auto [c, u] = open.pop();
    if (done[u]) continue;
    done[u] = 1;
    ++expanded_;
    const int x = static_cast<int>(u % static_cast<unsigned>(g.width));
    const int y = static_cast<int>(u / static_cast<unsigned>(g.width));
    // The corner rule is symmetric: the same two cells guard n -> u and u -> n.
    unsigned moves = detail::allowed_moves(g, offsets, u, x, y);
    while (moves) {
      const int i = __builtin_ctz(moves);
      moves &= moves - 1;
      const auto k = static_cast<unsigned>(static_cast<long>(u) + offsets.d[i]);
      if (done[k]) continue;
      // From the root the move enters k; towards it the move k -> u enters u.
      const double step = cp ? step_cost(m, len[i], cp[from_root ? k : u]) : len[i];
      if (c + step < cost_[k]) {
        cost_[k] = c + step;
        next_[k] = u;
        open.push(cost_[k], k);
      }
    }
  }
}

bool ShortestPathTree::reaches(Cell c) const {
  if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return false;
  return std::isfinite(cost_[static_cast<std::size_t>(c.y) * width_ + c.x]);
}

SearchResult ShortestPathTree::route(Cell c) const {
  SearchResult out;
  if (!reaches(c)) return out;
  out.found = true;
  auto k = static_cast<unsigned>(c.y * width_ + c.x);
  out.cost = cost_[k];
  while (true) {
    out.path.push_back({static_cast<int>(k % static_cast<unsigned>(width_)),
                        static_cast<int>(k / static_cast<unsigned>(width_))});
    if (next_[k] == k) break;
    k = next_[k];
  }
  // path runs c .. root: that is start first for routes to the root.
  if (direction_ == TreeDirection::FromRoot) std::reverse(out.path.begin(), out.path.end());
  out.length_m = path_length_cells(out.path) * cell_m_;
  return out;
}

}  // namespace canyon::plan
