#pragma once
// Central projection from a light point (a satellite, or its image in a wall) onto a horizontal
// plane (private to libs/raytrace): what the direct-path raster, the reflection regions and the
// leg boxes all project with.

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace::detail {

// The point where the line from `light` through (x, h) meets the plane z:
// R = X + (X - L) (h - z) / (L.z - h), written so that X's own digits are kept. `light` must be
// above h.
inline Vec2 project_onto_level(const Vec2& x, double h, const Vec3& light, double z) {
  return x + (x - light.head<2>()) * ((h - z) / (light.z() - h));
}

}  // namespace canyon::raytrace::detail
