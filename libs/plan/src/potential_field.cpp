#include "canyon/plan/potential_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <queue>
#include <string>
#include <utility>

namespace canyon::plan {

std::vector<float> obstacle_distance(const Grid& g) {
  constexpr float kD = 1.41421356f;
  const float far = static_cast<float>(g.width + g.height);
  std::vector<float> d(g.size(), far);
  const auto at = [&](int x, int y) -> float {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return 0.f;  // the border is a wall
    return d[g.index({x, y})];
  };
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      float& v = d[g.index({x, y})];
      if (g.blocked[g.index({x, y})]) {
        v = 0;
        continue;
      }
      v = std::min(
          {v, at(x - 1, y) + 1, at(x, y - 1) + 1, at(x - 1, y - 1) + kD, at(x + 1, y - 1) + kD});
    }
  }
  for (int y = g.height - 1; y >= 0; --y) {
    for (int x = g.width - 1; x >= 0; --x) {
      float& v = d[g.index({x, y})];
      v = std::min(
          {v, at(x + 1, y) + 1, at(x, y + 1) + 1, at(x + 1, y + 1) + kD, at(x - 1, y + 1) + kD});
    }
  }
  return d;
}

namespace {

// The flood's per-cell parents, kept across the floods of one descent: allocated once for the
// grid, and only the cells a flood touched are reset after it (a basin is small, the grid is
// not).
struct FloodScratch {
  std::vector<int> parent;  // -2 unseen; -1 the root
  std::vector<std::size_t> touched;
  explicit FloodScratch(std::size_t cells) : parent(cells, -2) {}
  void reset() {
    for (std::size_t i : touched) parent[i] = -2;
    touched.clear();
  }
};

// Best-first flood of a local minimum's basin: cells in order of potential from `from`, until
// one lower than `level` or the goal is taken off the queue; the moves from `from` to it (not
// including `from`), or none if the reachable cells hold neither.
template <typename Potential>
std::vector<Cell> flood_basin(const Grid& g, Cell from, Cell goal, double level,
                              const Potential& potential, FloodScratch& scratch, long& flooded) {
  std::vector<int>& parent = scratch.parent;
  const auto visit = [&](std::size_t j, int from_cell) {
    parent[j] = from_cell;
    scratch.touched.push_back(j);
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int root = static_cast<int>(g.index(from));
  visit(static_cast<std::size_t>(root), -1);
  open.push({potential(from), root});
  std::vector<Cell> moves;
  while (!open.empty()) {
    const auto [u, k] = open.top();
    open.pop();
    const Cell c{k % g.width, k / g.width};
    ++flooded;
    if (k != root && (u < level || c == goal)) {
      for (int i = k; i != root; i = parent[static_cast<std::size_t>(i)])
        moves.push_back({i % g.width, i / g.width});
      std::reverse(moves.begin(), moves.end());
      break;
    }
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if ((!dx && !dy) || !g.can_move(c, dx, dy)) continue;
        const Cell n{c.x + dx, c.y + dy};
        const auto j = g.index(n);
        if (parent[j] != -2) continue;
        visit(j, k);
        open.push({potential(n), static_cast<int>(j)});
      }
    }
  }
  scratch.reset();
  return moves;
}

}  // namespace

PotentialResult potential_field(const Grid& g, const std::vector<float>& dist, Cell start,
                                Cell goal, const PotentialOptions& o) {
  PotentialResult out;
  if (!g.free(start) || !g.free(goal)) {
    out.reason = "start or goal blocked";
    return out;
  }
  const auto potential = [&](Cell c) {
    double u = o.k_att * std::hypot(c.x - goal.x, c.y - goal.y);
    const double d = std::max(1e-3, static_cast<double>(dist[g.index(c)]));
    if (d < o.influence_cells) {
      const double r = 1.0 / d - 1.0 / o.influence_cells;
      u += o.k_rep * r * r;
    }
    return u;
  };
  const auto move_length = [](Cell a, Cell b) {
    return (a.x != b.x && a.y != b.y) ? std::sqrt(2.0) : 1.0;
  };
  const long limit = o.max_steps > 0 ? o.max_steps : 4L * (g.width + g.height);
  std::optional<FloodScratch> scratch;  // made at the first local minimum
  Cell c = start;
  out.path.push_back(c);
  for (long step = 0; step < limit; ++step) {
    if (c == goal) {
      out.found = true;
      return out;
    }
    const double here = potential(c);
    double best = here;
    Cell next = c;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        if (!g.can_move(c, dx, dy)) continue;
        const Cell n{c.x + dx, c.y + dy};
        const double u = potential(n);
        if (u < best) {
          best = u;
          next = n;
        }
      }
    }
    if (next == c) {
      ++out.local_minima;
      const std::string at = " at (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
      if (!o.escape) {
        out.reason = "local minimum" + at;
        return out;
      }
      if (!scratch) scratch.emplace(g.size());
      const std::vector<Cell> way = flood_basin(g, c, goal, here, potential, *scratch, out.flooded);
      if (way.empty()) {
        out.reason = "local minimum" + at + ": no lower cell and no goal reachable from it";
        return out;
      }
      for (const Cell& w : way) {
        out.length_cells += move_length(c, w);
        c = w;
        out.path.push_back(c);
      }
      continue;
    }
    out.length_cells += move_length(c, next);
    c = next;
    out.path.push_back(c);
  }
  out.reason = "step limit";
  return out;
}

}  // namespace canyon::plan
