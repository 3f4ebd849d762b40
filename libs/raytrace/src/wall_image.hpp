#pragma once
// One wall seen from one satellite (private to libs/raytrace): the image-method geometry that
// does not depend on the receiver, the exact reflection test for one receiver, and the wall's
// reflection region on a grid layer (the receivers that can have their reflection point on the
// face), used to visit only those cells.

#include <array>
#include <optional>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace::detail {

// The legs of a reflection stop 1 mm short of the reflection point, so that the wall itself is
// not a hit (the reference engine does the same).
constexpr double kLegShrink = 1e-3;

struct WallImage {
  Vec2 a, normal, edge_scaled;  // edge_scaled = (b - a) / |b - a|^2
  Vec3 mirrored;                // the satellite mirrored in the wall's plane
  double ds;                    // satellite's distance in front of the wall plane: > 0 for
                                // every image a wall can reflect with
  double base, top;
  int wall;
};

inline WallImage make_image(const Wall& w, int index, const Vec3& s) {
  WallImage im;
  im.a = w.a;
  im.normal = w.normal;
  const Vec2 edge = w.b - w.a;
  im.edge_scaled = edge / edge.squaredNorm();
  im.ds = (s.head<2>() - w.a).dot(w.normal);
  im.mirrored = s;
  im.mirrored.head<2>() -= 2.0 * im.ds * w.normal;
  im.base = w.base;
  im.top = w.top;
  im.wall = index;
  return im;
}

struct Candidate {
  double extra;  // reflected minus direct length
  int wall;
  Vec3 point;  // reflection point
  double u;    // its position along the wall: 0 at a, 1 at b
};

// Image-method geometry for one wall; false when the wall cannot host the reflection (receiver
// behind it, or the point where R -> S' crosses the plane outside the face). `s` is the
// satellite.
inline bool reflect(const WallImage& w, const Vec3& r, const Vec3& s, Candidate& out) {
  const double dr = (r.head<2>() - w.a).dot(w.normal);
  if (dr <= 0) return false;
  const double t = dr / (dr + w.ds);
  const Vec3 p = r + t * (w.mirrored - r);
  if (p.z() < w.base || p.z() > w.top) return false;
  const double u = (p.head<2>() - w.a).dot(w.edge_scaled);
  if (u < 0 || u > 1) return false;
  out.extra = (w.mirrored - r).norm() - (s - r).norm();
  out.point = p;
  out.wall = w.wall;
  out.u = u;
  return true;
}

// The reflection region of wall `w` on layer `grid`, in grid units (cell (i, j) centred at
// (i, j)): the central projection from the mirrored satellite S' of the part of the face above
// the layer. A receiver R's reflection point is where R -> S' crosses the wall plane, so it is
// on the face exactly when R is in this projection: a convex quadrilateral (the face's bottom
// and top edges scaled about S'), empty (nullopt) when the face is below the layer, and not
// defined (all cells possible) when S' is not far above the roof — never for a satellite above
// the horizon.
struct Region {
  bool everywhere = false;
  std::array<Vec2, 4> quad;
};

inline std::optional<Region> reflection_region(const WallImage& w, const Vec2& b,
                                               const GridLayer& grid) {
  const double z = grid.z;
  if (w.top < z) return std::nullopt;
  Region out;
  const Vec3& s = w.mirrored;
  if (!(s.z() - w.top > 1e3)) {
    out.everywhere = true;
    return out;
  }
  const double low = std::max(w.base, z);
  const auto project = [&](const Vec2& x, double h) {
    const Vec2 r = x + (x - s.head<2>()) * ((h - z) / (s.z() - h));
    return Vec2((r.x() - grid.x0) / grid.spacing, (r.y() - grid.y0) / grid.spacing);
  };
  out.quad = {project(w.a, low), project(b, low), project(b, w.top), project(w.a, w.top)};
  return out;
}

// Cells of row j whose centre may lie in the convex quadrilateral `q` (grid units), widened by
// `margin` cells so that rounding only adds cells: [i0, i1], empty when i0 > i1.
inline void quad_row_span(const std::array<Vec2, 4>& q, int j, double margin, int& i0, int& i1) {
  const double s0 = j - margin, s1 = j + margin;
  double lo = 1e300, hi = -1e300;
  for (std::size_t e = 0; e < 4; ++e) {
    const Vec2& u = q[e];
    const Vec2& v = q[(e + 1) % 4];
    // The edge clipped to the strip [s0, s1]: its x range there.
    const double ylo = std::min(u.y(), v.y()), yhi = std::max(u.y(), v.y());
    if (yhi < s0 || ylo > s1) continue;
    if (u.y() == v.y()) {
      lo = std::min({lo, u.x(), v.x()}), hi = std::max({hi, u.x(), v.x()});
      continue;
    }
    const double k = (v.x() - u.x()) / (v.y() - u.y());
    const double ya = std::max(ylo, s0), yb = std::min(yhi, s1);
    const double xa = u.x() + (ya - u.y()) * k, xb = u.x() + (yb - u.y()) * k;
    lo = std::min({lo, xa, xb}), hi = std::max({hi, xa, xb});
  }
  if (lo > hi) {
    i0 = 1, i1 = 0;
    return;
  }
  i0 = static_cast<int>(std::ceil(std::max(lo - margin, -1.0)));
  i1 = static_cast<int>(std::floor(std::min(hi + margin, 1e9)));
}

}  // namespace canyon::raytrace::detail
