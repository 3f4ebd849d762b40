#pragma once
// Any-angle post-smoothing of grid routes (line-of-sight shortcutting), keeping the grid's
// safety rules and never hiding risk:
//  - a straight segment is allowed only if every cell its closed segment touches is free — a
//    segment through a cell corner needs all four cells around it free, the continuous form of
//    the grid's no-corner-cutting rule (clearance is already in the obstacles);
//  - a segment's cost integrates the per-metre cost along it: the sum over the cells it crosses
//    of (length inside the cell) x ((1 - ka) + ka mu cost(cell)), not only its end cell.
// Coordinates are in cells: cell (x, y) is the square [x, x+1] x [y, y+1], centre (x+.5, y+.5).

#include <optional>
#include <vector>

#include "canyon/plan/grid.hpp"
#include "canyon/plan/search.hpp"

namespace canyon::plan {

struct Point2 {
  double x = 0, y = 0;
};

struct CellSpan {
  Cell cell;
  double length = 0;  // inside the cell, in cells (0 for a cell touched at an edge or corner)
};

// Every cell the closed segment a-b touches, with the length of the segment inside it. A cell
// touched only at its boundary is listed with length 0 (it must still be free).
std::vector<CellSpan> cells_touched(Point2 a, Point2 b);

// True when every touched cell is inside the grid and free.
bool segment_free(const Grid& grid, Point2 a, Point2 b);

// Integral of the per-metre cost (1 - ka) + ka mu cost(cell) along a-b, in metres-equivalent
// (cell_m per cell); plain length for ka = 0. The grid's cost field gives cost(cell).
double segment_cost(const Grid& grid, const CostModel& model, Point2 a, Point2 b);
// Both at once (one traversal): the cost when the segment is free, nullopt when it is not.
std::optional<double> free_segment_cost(const Grid& grid, const CostModel& model, Point2 a,
                                        Point2 b);

struct RouteShape {
  int turns = 0;              // vertices where the heading changes (> 1e-6 rad)
  double total_turn_deg = 0;  // sum of |heading change|
  double max_turn_deg = 0;    // largest |heading change| at one vertex
  double length_m = 0;
};
RouteShape route_shape(const std::vector<Point2>& polyline, double cell_m);

struct SmoothedRoute {
  std::vector<Point2> points;              // start .. goal: shortcut vertices, corners rounded
  double cost_before = 0, cost_after = 0;  // segment_cost summed along the grid route / after
  RouteShape before, after;
};

// Shortcutting by dynamic programming over the grid route's vertices: the cheapest chain of
// free segments between them (ties: fewer vertices), with each vertex trying the next
// `max_reach` vertices and stopping at its first blocked segment. The grid route itself is one
// such chain, so the cost never increases. Then turns sharper than 40 degrees are rounded into
// arcs of <= 30-degree chords inside their vertex's cell (which the route already crosses),
// which only shortens the route there. `path` as the planners return it (start .. goal).
SmoothedRoute smooth_route(const Grid& grid, const CostModel& model, const std::vector<Cell>& path,
                           int max_reach = 400);

}  // namespace canyon::plan
