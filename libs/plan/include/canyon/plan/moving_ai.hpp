#pragma once
// Moving AI benchmark files (movingai.com/benchmarks): `.map` grids and `.map.scen` problem
// lists with their optimal octile lengths (8-connected, no corner cutting, diagonal sqrt 2).
// Passable: '.', 'G', 'S'; blocked: '@', 'O', 'T', 'W'. Row 0 of the file is y = 0.
// Errors throw InputError with the file and line.

#include <string>
#include <vector>

#include "canyon/plan/grid.hpp"

namespace canyon::plan {

Grid read_moving_ai_map(const std::string& path);

struct ScenarioProblem {
  int bucket = 0;
  std::string map;
  Cell start, goal;
  double optimal = 0;
};
std::vector<ScenarioProblem> read_moving_ai_scen(const std::string& path);

}  // namespace canyon::plan
