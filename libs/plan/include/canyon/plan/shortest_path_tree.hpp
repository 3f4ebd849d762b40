#pragma once
// One Dijkstra for many requests: the shortest-path tree of a grid from a root cell (routes from
// a depot) or towards it (routes to a depot), under the same moves and cost model as Searcher.
// Every route read off the tree is optimal for the cost, exactly as an A* search would find it
// (same cost; among equal-cost routes it may pick another one).

#include <vector>

#include "canyon/plan/search.hpp"

namespace canyon::plan {

enum class TreeDirection { FromRoot, ToRoot };

class ShortestPathTree {
 public:
  ShortestPathTree(const Grid& grid, Cell root, const CostModel& model, TreeDirection direction);

  Cell root() const { return root_; }
  TreeDirection direction() const { return direction_; }
  long expanded() const { return expanded_; }
  bool reaches(Cell c) const;
  // The route between the root and `c`, start first (root..c or c..root); found = false when
  // `c` is unreachable.
  SearchResult route(Cell c) const;
  // Cost between the root and every cell (index y * width + x), infinite where unreachable;
  // the tree gives them up (ALT landmarks keep only these).
  std::vector<double> release_costs() && { return std::move(cost_); }

 private:
  int width_ = 0, height_ = 0;
  double cell_m_ = 1;
  Cell root_;
  TreeDirection direction_;
  std::vector<double> cost_;
  std::vector<unsigned> next_;  // towards the root
  long expanded_ = 0;
};

}  // namespace canyon::plan
