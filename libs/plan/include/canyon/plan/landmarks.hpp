#pragma once
// ALT lower bounds (A*, landmarks, triangle inequality; Goldberg & Harrelson 2005) for a grid
// and cost model: exact costs from and to a few landmark cells give, for any u -> t,
//   cost(u, t) >= max over landmarks L of  max(cost(L, t) - cost(L, u), cost(u, L) - cost(t, L)).
// The bound is consistent, so A* with it (and the octile bound) still returns optimal routes,
// and it is far tighter than the octile bound when the CP term dominates the cost.
// Memory: 2 x count doubles per cell (8 landmarks on a 1 M-cell layer: 128 MB).

#include <vector>

#include "canyon/plan/search.hpp"

namespace canyon::plan {

class Landmarks {
 public:
  // `count` landmarks: the free cells nearest to the grid's corners and edge midpoints, in that
  // order (spread on the boundary, where ALT bounds are tightest).
  Landmarks(const Grid& grid, const CostModel& model, int count = 4);

  double lower_bound(std::size_t from, std::size_t to) const;
  const CostModel& model() const { return model_; }
  std::size_t size() const { return count_; }

 private:
  CostModel model_;
  std::size_t count_ = 0;
  // Per cell v, per landmark L: cost(L, v), cost(v, L).
  std::vector<double> bounds_;
};

}  // namespace canyon::plan
