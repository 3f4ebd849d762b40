#pragma once
// Artificial potential field planner (the paper's rejected baseline): potential
//   U(c) = k_att * |c - goal| + k_rep * sum over obstacles within d0 of (1/d - 1/d0)^2
// approximated with the distance to the nearest obstacle d(c) (a chamfer distance transform), and
// steepest descent over the 8 neighbours (same no-corner-cutting rule as A*).
//
// A cell with no lower neighbour before the goal is a local minimum. Without an escape that
// ends the route (a failure: the paper's baseline). With the best-first escape (the default)
// the basin is flooded from the minimum in order of potential until a cell lower than the
// minimum (or the goal) is reached: the best-first planning of Barraquand and Latombe
// (Latombe, Robot Motion Planning, 1991, ch. 7); the route goes through the basin to that cell
// and the descent goes on. Every minimum met after that is lower than the last, so the planner
// ends: at the goal whenever the goal is reachable. The route keeps every move, detours
// included.

#include <string>
#include <vector>

#include "canyon/plan/grid.hpp"

namespace canyon::plan {

struct PotentialOptions {
  double k_att = 1.0;
  double k_rep = 50.0;
  double influence_cells = 4.0;  // d0
  long max_steps = 0;  // descent steps; 0 = 4 * (width + height) (+ the escapes' own moves)
  bool escape = true;  // flood local minima best-first; false: stop there (a failure)
};

struct PotentialResult {
  bool found = false;
  std::string reason;  // "local minimum at (x, y)", "step limit", "start or goal blocked"
  std::vector<Cell> path;
  double length_cells = 0;
  long local_minima = 0;  // local minima met (escaped, with the escape)
  long flooded = 0;       // cells the escapes expanded
};

// Distance (in cells) from every cell to the nearest obstacle or the grid border, 8-connected
// chamfer (1, sqrt 2), two passes.
std::vector<float> obstacle_distance(const Grid& grid);

PotentialResult potential_field(const Grid& grid, const std::vector<float>& distance, Cell start,
                                Cell goal, const PotentialOptions& options = {});

}  // namespace canyon::plan
