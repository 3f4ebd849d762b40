#pragma once
// Artificial potential field planner (the paper's rejected baseline): potential
//   U(c) = k_att * |c - goal| + k_rep * sum over obstacles within d0 of (1/d - 1/d0)^2
// approximated with the distance to the nearest obstacle d(c) (a chamfer distance transform), and
// steepest descent over the 8 neighbours (same no-corner-cutting rule as A*). Reaching a cell
// with no lower neighbour before the goal is a local minimum: reported as a failure.

#include <string>
#include <vector>

#include "canyon/plan/grid.hpp"

namespace canyon::plan {

struct PotentialOptions {
  double k_att = 1.0;
  double k_rep = 50.0;
  double influence_cells = 4.0;  // d0
  long max_steps = 0;            // 0 = 4 * (width + height)
};

struct PotentialResult {
  bool found = false;
  std::string reason;  // "local minimum at (x, y)", "step limit", "start or goal blocked"
  std::vector<Cell> path;
  double length_cells = 0;
};

// Distance (in cells) from every cell to the nearest obstacle or the grid border, 8-connected
// chamfer (1, sqrt 2), two passes.
std::vector<float> obstacle_distance(const Grid& grid);

PotentialResult potential_field(const Grid& grid, const std::vector<float>& distance, Cell start,
                                Cell goal, const PotentialOptions& options = {});

}  // namespace canyon::plan
