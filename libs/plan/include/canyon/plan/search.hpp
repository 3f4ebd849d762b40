#pragma once
// Grid search: A* with a 4-ary heap on flat arrays (lazy deletion, no allocation per node,
// buffers reused between searches by one Searcher), for the conventional cost (step length) and
// the paper's proposed cost (eq. 11):
//   step cost = (1 - ka) * |step| + ka * mu * CP(next)          (per cell entered, the paper's)
//   step cost = ((1 - ka) + ka * mu * CP(next)) * |step|        (per metre, the default)
// with |step| = 1 or sqrt(2) cells times the cell size. Per metre, a route's CP term is CP
// integrated along it: the same whatever the grid's resolution; per step it is summed over the
// cells entered, so its weight per metre grows as the cells shrink. Heuristics: octile
// distance scaled by the least cost per metre (admissible: routes are optimal for the cost),
// the paper's unscaled Manhattan distance in metres (F = G + M, eq. 9: inadmissible, routes may
// cost more than the optimum), or none (Dijkstra).
// A Searcher is not thread-safe; use one per thread.

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canyon/plan/grid.hpp"

namespace canyon::plan {

enum class Heuristic { Octile, Manhattan, None };

struct CostModel {
  double cell_m = 1.0;  // cell size
  double ka = 0.0;      // weight of the CP term; 0 = conventional (distance only)
  double mu = 3.7;
  bool per_metre = true;
  Heuristic heuristic = Heuristic::Octile;
};

// Weight of distance in the cost, 1 - ka; at ka = 1 a tiny one, so that among routes of equal
// CP the shorter wins (with none, every CP-free route costs 0 and the search returns whichever
// it meets first, kilometres long).
inline constexpr double kDistanceTieBreak = 1e-6;
inline double distance_weight(const CostModel& m) {
  return m.ka > 0 ? std::max(1.0 - m.ka, kDistanceTieBreak) : 1.0;
}

// Cost of one move of `length_m` into a cell of cost `cp` under the model.
inline double step_cost(const CostModel& m, double length_m, double cp) {
  if (m.ka <= 0) return length_m;
  const double w = distance_weight(m);
  return m.per_metre ? (w + m.ka * m.mu * cp) * length_m : w * length_m + m.ka * m.mu * cp;
}

struct SearchResult {
  bool found = false;
  std::vector<Cell> path;  // start .. goal
  double cost = 0;         // total cost under the model
  double length_m = 0;     // horizontal length of the path
  long expanded = 0;       // nodes taken off the open list
};

class Landmarks;
namespace detail {
struct OpenEntry {
  double key;
  unsigned node;
};
class RadixHeap;
}  // namespace detail

class Searcher {
 public:
  Searcher();
  ~Searcher();
  Searcher(Searcher&&) noexcept;
  Searcher& operator=(Searcher&&) noexcept;

  // `landmarks` (optional) must be built for the same grid and model: their ALT bound is
  // combined with the model's heuristic.
  SearchResult search(const Grid& grid, Cell start, Cell goal, const CostModel& model,
                      const Landmarks* landmarks = nullptr);

 private:
  // Per-node state in one place: an expansion touches one 24-byte record per neighbour.
  struct Node {
    double g = 0;
    double h = 0;  // the heuristic, computed once per search (ALT bounds read 2 cache lines)
    unsigned parent = 0;
    unsigned stamp = 0;  // 2 x generation of the last search that saw it, + 1 once closed
  };
  std::vector<Node> node_;
  // Open lists, reused between searches: a radix heap for consistent heuristics, else a 4-ary
  // heap.
  std::unique_ptr<detail::RadixHeap> radix_;
  std::vector<detail::OpenEntry> heap_;
  unsigned generation_ = 0;
};

}  // namespace canyon::plan
