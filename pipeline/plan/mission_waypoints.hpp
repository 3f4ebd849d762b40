#pragma once
// Waypoints for ground-control software from a planned route: the route's vertices thinned to
// the few an autopilot flies straight between, without giving up what the route was planned
// for. A straight leg replaces a run of the route only if
//  - every cell it touches is free on its layer (plan::segment_free: the planner's own
//    obstacle and no-corner-cutting rule, clearance included);
//  - its mean CP per metre is at most the run's + kMissionCpTolerance, and it touches no cell
//    of higher CP than the run's highest (no new exposure);
//  - on a layer that follows the ground, the ground under it varies by at most
//    kMissionGroundStep_m (the autopilot holds one altitude above home along a leg).
// The whole route's mean CP per metre is checked once more at the end; should the thinned one
// exceed the route's by more than the tolerance, only collinear vertices are dropped (same
// geometry, same CP).

#include <vector>

#include "canyon/plan/smoothing.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"

namespace canyon::planner {

// Mean CP per metre a mission may add to its route (CP units: buildings).
inline constexpr double kMissionCpTolerance = 0.05;
// Largest change of the ground along one leg of a ground-following layer (metres).
inline constexpr double kMissionGroundStep_m = 1.0;

struct MissionPoint {
  plan::Point2 at;  // in cells of the slot's grid (x from the west edge, y from the north edge)
  int layer = 0;    // the height layer flown there
};

struct MissionPath {
  std::vector<MissionPoint> points;  // start .. destination at the cruise layer(s)
  double route_mean_cp = 0;          // per metre, along the route's own vertices
  double mean_cp = 0;                // per metre, along `points`
  bool collinear_only = false;       // the fallback above was taken
};

// The route's vertices (grid cell centres, the smoothed points, or a 3D route's nodes with
// their layers), thinned as above.
MissionPath mission_path(const SlotLayers& layers, const HeightRoute& route);

// Mean of the layer's CP per metre along a polyline (cells_touched lengths; no-fix cells count
// as the planner counts them). Shared with the test of the rule above.
double polyline_mean_cp(const SlotLayers& layers, const std::vector<MissionPoint>& points);

}  // namespace canyon::planner
