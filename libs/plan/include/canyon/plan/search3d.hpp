#pragma once
// True 3D planning over a stack of height layers (an alternative to the paper's 2D + height
// selection): A* over (cell, layer) nodes with the 8-connected moves of each layer (its own
// obstacles, no corner cutting) and vertical moves to the adjacent layer in the same cell
// (free there), a vertical move of |dh| metres costing step_cost(model, |dh|, cost(next)) like
// a horizontal one. Start and goal are on the lowest layer: the climb from the ground to it and
// the descent from it are the same for every route and are not part of the cost.
// Heuristic: (1 - ka) x (octile distance + height above the lowest layer), admissible.

#include <vector>

#include "canyon/plan/grid.hpp"
#include "canyon/plan/search.hpp"

namespace canyon::plan {

// Layers of one size, lowest first, at strictly increasing heights (metres).
struct LayerStack {
  std::vector<const Grid*> layers;
  std::vector<double> heights_m;
};

struct Node3 {
  Cell cell;
  int layer = 0;
  friend bool operator==(const Node3&, const Node3&) = default;
};

struct Search3dResult {
  bool found = false;
  std::vector<Node3> path;  // start .. goal, both on layer 0
  double cost = 0;
  double horizontal_m = 0, vertical_m = 0;
  long expanded = 0;
};

// `model.ka` > 0 uses the layers' cost fields (CP). Throws std::invalid_argument for a stack
// whose layers differ in size or whose heights do not increase.
Search3dResult search_3d(const LayerStack& stack, Cell start, Cell goal, const CostModel& model);

// The cost, under the same model and graph, of a 2D + height route: climb at its first cell
// from layer 0 to `layer`, fly `path` on that layer, descend at its last cell. Infinite when a
// cell of the climb or descent column is blocked.
double lifted_route_cost(const LayerStack& stack, int layer, const std::vector<Cell>& path,
                         const CostModel& model);

}  // namespace canyon::plan
