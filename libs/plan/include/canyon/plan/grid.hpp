#pragma once
// A planning layer: a W x H grid of cells, each free or an obstacle, with an optional
// non-negative per-cell cost field (contact points on a map layer). Cell (x, y) is index
// y * width + x. Moves are 8-connected; a diagonal move needs both orthogonal neighbours free
// (no corner cutting: a drone must not clip a building corner).

#include <cstdint>
#include <vector>

namespace canyon::plan {

struct Cell {
  int x = 0, y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct Grid {
  int width = 0, height = 0;
  std::vector<std::uint8_t> blocked;  // 1 = obstacle
  std::vector<float> cost;            // per-cell cost (e.g. CP); empty = none

  std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(c.x);
  }
  bool free(Cell c) const { return inside(c) && !blocked[index(c)]; }
  // The one move rule of every planner: from `c` by (dx, dy) in {-1, 0, 1}^2 the target must be
  // free, and a diagonal also needs both orthogonal neighbours free (no corner cutting).
  bool can_move(Cell c, int dx, int dy) const {
    if (!free({c.x + dx, c.y + dy})) return false;
    return dx == 0 || dy == 0 || (free({c.x + dx, c.y}) && free({c.x, c.y + dy}));
  }
};

// Length of an 8-connected path in cells (1 per straight step, sqrt 2 per diagonal).
double path_length_cells(const std::vector<Cell>& path);

}  // namespace canyon::plan
