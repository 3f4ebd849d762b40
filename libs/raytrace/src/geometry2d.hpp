#pragma once
// 2D predicates on closed polygons and segments (private to libs/raytrace). Double precision:
// results differ from exact arithmetic only for configurations within ~1e-9 m of degeneracy
// (grazing a corner or an edge), which is how the fast engine is expected to differ from the
// CGAL reference.

#include <algorithm>
#include <vector>

#include "canyon/raytrace/scene.hpp"
#include "hot_path.hpp"

namespace canyon::raytrace::detail {

inline double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

inline bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share at least one point.
inline bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b);
  const double d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

// Even-odd rule over all rings (outer and holes); the crossing side is decided by the sign of
// a cross product (no division).
inline bool crosses_ray(const Vec2& a, const Vec2& b, const Vec2& p) {
  if ((a.y() > p.y()) == (b.y() > p.y())) return false;
  const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
  return (side > 0) == (b.y() > a.y());
}

inline bool point_in_rings(const std::vector<std::vector<Vec2>>& rings, const Vec2& p) {
  bool inside = false;
  for (const auto& ring : rings) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      if (crosses_ray(ring[j], ring[i], p)) inside = !inside;
    }
  }
  return inside;
}

// One pass over the edges: true if segment ab touches the closed polygon (an edge is crossed or
// touched, or a lies inside). `a_may_be_inside`: false when a is known to be outside (e.g. outside
// the polygon's box), which spares the parity count.
CANYON_HOT inline bool segment_touches_polygon(const std::vector<std::vector<Vec2>>& rings,
                                               const Vec2& a, const Vec2& b,
                                               bool a_may_be_inside = true) {
  // An edge whose bounding box misses the segment's cannot share a point with it: that cheap
  // comparison skips the four orientation tests for almost every edge.
  const double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
  const double y0 = std::min(a.y(), b.y()), y1 = std::max(a.y(), b.y());
  bool a_inside = false;
  for (const auto& ring : rings) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2& c = ring[j];
      const Vec2& d = ring[i];
      if (a_may_be_inside && crosses_ray(c, d, a)) a_inside = !a_inside;
      if (std::max(c.x(), d.x()) < x0 || std::min(c.x(), d.x()) > x1 ||
          std::max(c.y(), d.y()) < y0 || std::min(c.y(), d.y()) > y1) {
        continue;
      }
      if (segments_intersect(a, b, c, d)) return true;
    }
  }
  return a_inside;
}

// Signed area of a closed ring (positive when counter-clockwise), by the shoelace sum.
inline double signed_area(const std::vector<Vec2>& ring) {
  double a = 0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2& p = ring[k];
    const Vec2& q = ring[(k + 1) % ring.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return 0.5 * a;
}

// Convex hull (counter-clockwise, no collinear vertices) by the monotone chain.
inline std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& u, const Vec2& v) {
    return u.x() < v.x() || (u.x() == v.x() && u.y() < v.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace canyon::raytrace::detail
