#include "canyon/plan/potential_field.hpp"

#include <algorithm>
#include <cmath>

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
  const long limit = o.max_steps > 0 ? o.max_steps : 4L * (g.width + g.height);
  Cell c = start;
  out.path.push_back(c);
  for (long step = 0; step < limit; ++step) {
    if (c == goal) {
      out.found = true;
      return out;
    }
    double best = potential(c);
    Cell next = c;
    bool moved = false;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        if (!g.can_move(c, dx, dy)) continue;
        const Cell n{c.x + dx, c.y + dy};
        const double u = potential(n);
        if (u < best) {
          best = u;
          next = n;
          moved = true;
        }
      }
    }
    if (!moved) {
      out.reason = "local minimum at (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
      return out;
    }
    out.length_cells += (next.x != c.x && next.y != c.y) ? std::sqrt(2.0) : 1.0;
    c = next;
    out.path.push_back(c);
  }
  out.reason = "step limit";
  return out;
}

}  // namespace canyon::plan
