#pragma once
// Points at walls: surveyed points and footprints both carry metre-level errors, so a site, a
// probe or a delivery endpoint may fall just inside a footprint. snap_outside() moves such a
// point, when it is at most `snap_m` inside, to the nearest point outside every footprint at
// that elevation, `clearance_m` beyond the wall (0.25 m: clear of the closed prisms the ray
// tracer tests, well below the footprints' own error); deeper points are left inside, with the
// building and the distance to its wall, for the caller to refuse.

#include <string>

#include "canyon/city/city_model.hpp"

namespace canyon::city {

struct SnapResult {
  double x = 0, y = 0;      // the point to use
  bool was_inside = false;  // the given point was inside a footprint at that elevation
  bool moved = false;       // ... and was moved out (shift_m)
  double shift_m = 0;
  std::string building;  // the footprint it was inside
  double depth_m = 0;    // how far inside: the distance to that footprint's nearest wall
};

inline constexpr double kSnapClearanceM = 0.25;

SnapResult snap_outside(const CityModel& model, double x, double y, double z, double snap_m,
                        double clearance_m = kSnapClearanceM);

}  // namespace canyon::city
