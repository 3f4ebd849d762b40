#pragma once
// Building blocks of the ray-tracing tests' synthetic cities: box buildings and satellites at a
// given azimuth and elevation.

#include <cmath>
#include <string>

#include "canyon/city/building.hpp"
#include "canyon/geo/ellipsoid.hpp"
#include "canyon/raytrace/scene.hpp"

namespace canyon::test {

constexpr double kSatDistance = 2.0e7;  // a real, finite satellite distance [m]

// A box building over [x0, x1] x [y0, y1] from `base` to `top`, its ring counter-clockwise.
inline city::Building box(const std::string& id, double x0, double y0, double x1, double y1,
                          double top, double base = 0) {
  city::Building b;
  b.id = id;
  b.footprint.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  b.base_m = base;
  b.top_m = top;
  return b;
}

// Satellite at azimuth/elevation (degrees, grid frame) from `r`, at kSatDistance.
inline raytrace::Vec3 satellite(const raytrace::Vec3& r, double az_deg, double el_deg) {
  const double az = az_deg * geo::kDegToRad, el = el_deg * geo::kDegToRad;
  return r + kSatDistance * raytrace::Vec3(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                                           std::sin(el));
}

}  // namespace canyon::test
