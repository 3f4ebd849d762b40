#pragma once
// Building blocks of the ray-tracing tests' synthetic cities: box buildings and satellites at a
// given azimuth and elevation.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "canyon/city/building.hpp"
#include "canyon/city/city_model.hpp"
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

// A city of such buildings (UTM 18N) and its scene, for the tests that trace one point.
struct BoxCity {
  explicit BoxCity(std::vector<city::Building> b) {
    model.crs = geo::Crs::from_epsg(32618);
    model.buildings = std::move(b);
    scene = std::make_unique<raytrace::Scene>(model);
  }
  city::CityModel model;
  std::unique_ptr<raytrace::Scene> scene;
};

}  // namespace canyon::test
