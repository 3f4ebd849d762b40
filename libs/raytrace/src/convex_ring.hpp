#pragma once
// Whether a footprint ring is convex (private to libs/raytrace). A prism with such a footprint
// is the convex hull of its corners, so its shadow from a point is the convex hull of their
// projections: one polygon to fill instead of the roof and each wall facing the light, with no
// uncertain seams between them. A ring taken for convex when it is not would make a raster
// call cells blocked that are not, so the test leaves out anything doubtful.

#include <cmath>
#include <vector>

#include "canyon/raytrace/scene.hpp"
#include "geometry2d.hpp"

namespace canyon::raytrace::detail {

// True for a counter-clockwise ring (scene.hpp: outer rings are CCW) whose vertices all lie on
// or left of every edge's line (at most kTolM to its right: far below every raster margin,
// 1e-5 m and more) and that winds once (its area is its hull's, to 1e-9 relative: a doubly
// wound ring has twice the area). Rings of more than kMaxVertices vertices are not tested
// (O(n^2)) and count as not convex: they only keep the fill by roof and walls.
inline bool is_convex_ring(const std::vector<Vec2>& ring) {
  constexpr double kTolM = 1e-9;
  constexpr std::size_t kMaxVertices = 64;
  const std::size_t n = ring.size();
  if (n < 3 || n > kMaxVertices) return false;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = ring[k];
    const Vec2& b = ring[(k + 1) % n];
    const double length = (b - a).norm();
    if (!(length > kTolM)) continue;  // a repeated vertex: no line to be on the left of
    for (const Vec2& v : ring) {
      if (cross(a, b, v) < -kTolM * length) return false;  // cross / length: the distance
    }
  }
  const std::vector<Vec2> hull = convex_hull(ring);
  if (hull.size() < 3) return false;
  const double area = signed_area(ring), hull_area = signed_area(hull);
  return area > 0 && std::abs(area - hull_area) <= 1e-9 * hull_area;
}

// The shadow of a convex prism's part between `low` and `top` (footprint `ring`, convex:
// is_convex_ring) from a point: the convex hull of its corners' projections, `project(v, h)`
// being the projection of footprint vertex v at height h. `corners` is scratch.
template <class Project>
std::vector<Vec2> convex_prism_shadow(const std::vector<Vec2>& ring, double low, double top,
                                      const Project& project, std::vector<Vec2>& corners) {
  corners.clear();
  for (const Vec2& v : ring) {
    corners.push_back(project(v, low));
    corners.push_back(project(v, top));
  }
  return convex_hull(corners);
}

}  // namespace canyon::raytrace::detail
