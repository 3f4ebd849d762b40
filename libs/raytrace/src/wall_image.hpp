#pragma once
// One wall seen from one satellite (private to libs/raytrace): the image-method geometry that
// does not depend on the receiver, the exact reflection test for one receiver, and the wall's
// reflection region on a grid layer (the receivers that can have their reflection point on the
// face), used to visit only those cells.

#include <array>
#include <optional>

#include "canyon/raytrace/engine.hpp"
#include "central_projection.hpp"
#include "geometry2d.hpp"

namespace canyon::raytrace::detail {

// The legs of a reflection stop 1 mm short of the reflection point, so that the wall itself is
// not a hit (the reference engine does the same).
constexpr double kLegShrink = 1e-3;

struct WallImage {
  Vec2 a, normal, edge_scaled;  // edge_scaled = (b - a) / |b - a|^2
  Vec3 mirrored;                // the satellite mirrored in the wall's plane
  double ds;                    // satellite's distance in front of the wall plane: > 0 for
                                // every image a wall can reflect with
  double um;                    // the mirrored satellite's position along the wall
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
  im.um = (im.mirrored.head<2>() - w.a).dot(im.edge_scaled);
  im.base = w.base;
  im.top = w.top;
  im.wall = index;
  return im;
}

// How far r is in front of the wall's plane.
inline double distance_in_front(const WallImage& w, const Vec3& r) {
  return (r.head<2>() - w.a).dot(w.normal);
}

// Whether the reflection point of receiver r on wall w's plane is on the face, without
// computing it: R -> S' crosses the plane at t = dr / (dr + ds) (dr, ds: distances of R and S
// in front of the plane), where the height is r.z + t (S.z - r.z) and the position along the
// wall u = ur + t (um - ur). Both range checks are multiplied through by dr + ds > 0, so the
// test has no division. `dr` is returned (for the key and the point).
inline bool on_face(const WallImage& w, const Vec3& r, double& dr) {
  dr = distance_in_front(w, r);
  if (!(dr > 0)) return false;  // receiver behind (or in) the plane
  const double den = dr + w.ds;
  const double rise = dr * (w.mirrored.z() - r.z());
  if (rise < (w.base - r.z()) * den || rise > (w.top - r.z()) * den) return false;
  const double along = w.ds * (r.head<2>() - w.a).dot(w.edge_scaled) + dr * w.um;
  return along >= 0 && along <= den;
}

struct Candidate {
  double extra;  // reflected minus direct length
  int wall;
  Vec3 point;  // reflection point
};

// The reflection point of a receiver that passed on_face (with its dr), and its position u.
inline Vec3 reflection_point(const WallImage& w, const Vec3& r, double dr, double& u) {
  const double t = dr / (dr + w.ds);
  const double ur = (r.head<2>() - w.a).dot(w.edge_scaled);
  u = ur + t * (w.um - ur);
  return r + t * (w.mirrored - r);
}

// The legs of the reflection at p: leg 1 (receiver r -> p) ends and leg 2 (p -> satellite s)
// starts kLegShrink from p.
inline Vec3 leg1_end(const Vec3& r, const Vec3& p) {
  const Vec3 to_p = p - r;
  const double length = to_p.norm();
  return r + to_p * ((length - kLegShrink) / length);
}

inline Vec3 leg2_start(const Vec3& p, const Vec3& s) {
  return p + kLegShrink * (s - p).normalized();
}

// Central projection from the light s onto wall w's plane of a point (y, h) in front of it:
// s + (Y - s) t with t = ds / (ds - d_Y), as (u, height), u along the wall (0 at a, 1 at b).
// `w` must be the image of s (its ds). The light is the satellite (in front: Y between the
// plane and s) or its mirror image (behind: ds < 0, the plane between s and Y).
inline Vec2 project_onto_wall(const WallImage& w, const Vec3& s, const Vec2& y, double h) {
  const double t = w.ds / (w.ds - (y - w.a).dot(w.normal));
  const Vec2 q = s.head<2>() + (y - s.head<2>()) * t;
  return Vec2((q - w.a).dot(w.edge_scaled), s.z() + (h - s.z()) * t);
}

// Reflected minus direct path length: |S' - R|^2 - |S - R|^2 = 4 ds dr, so the difference is
// 4 ds dr / (|S' - R| + |S - R|), free of the cancellation of subtracting two 20,000 km lengths.
// For one receiver and satellite it grows with ds * dr: candidates sort by that key.
inline double extra_path(const WallImage& w, const Vec3& r, const Vec3& s, double dr) {
  return 4.0 * w.ds * dr / ((w.mirrored - r).norm() + (s - r).norm());
}

// Image-method geometry for one wall; false when the wall cannot host the reflection (receiver
// behind it, or the point where R -> S' crosses the plane outside the face). `s` is the
// satellite.
inline bool reflect(const WallImage& w, const Vec3& r, const Vec3& s, Candidate& out) {
  double dr, u;
  if (!on_face(w, r, dr)) return false;
  out.point = reflection_point(w, r, dr, u);
  out.extra = extra_path(w, r, s, dr);
  out.wall = w.wall;
  return true;
}

// The reflection region of wall `w` on layer `grid`, in grid units (cell (i, j) centred at
// (i, j)): the central projection from the mirrored satellite S' of the part of the face above
// the layer. A receiver R's reflection point is where R -> S' crosses the wall plane, so it is
// on the face exactly when R is in this projection: a convex quadrilateral (the face's bottom
// and top edges scaled about S'), empty (nullopt) when the face is below the layer, and not
// defined (all cells possible) when S' is not far above the roof — never for a satellite above
// the horizon. For receivers at heights of a range (a layer over sloping ground), the region is
// the convex hull of the quadrilaterals at the range's ends and at the wall's base (each corner
// moves linearly with the receivers' height between those): up to kMaxRegion vertices.
// A planar layer's region is a quadrilateral (Region); a sloping layer's a hull (HullRegion),
// kept apart so that a planar layer's per-wall records stay small.
constexpr int kMaxRegion = 12;
template <int N>
struct ConvexRegion {
  bool everywhere = false;
  int n = N;  // vertices
  std::array<Vec2, N> quad;
  // Per edge e (quad[e] -> quad[e + 1]), computed once (a region is tested on every tile and
  // row it may cover): dx/dy (0 for a horizontal edge) and the unit normal pointing into the
  // polygon (zero when it is degenerate: then no tile is wholly inside or outside).
  std::array<double, N> slope{};
  std::array<Vec2, N> inward{};
  // The vertices in use (a quadrilateral's are known at compile time).
  int count() const { return N == 4 ? 4 : n; }
};
using Region = ConvexRegion<4>;
using HullRegion = ConvexRegion<kMaxRegion>;

// Fills a region's per-edge slopes and inward normals from its vertices (convex, in order).
template <int N>
inline void prepare_edges(ConvexRegion<N>& r) {
  const auto n = static_cast<std::size_t>(r.count());
  double area = 0;
  for (std::size_t e = 0; e < n; ++e) area += cross(Vec2(0, 0), r.quad[e], r.quad[(e + 1) % n]);
  bool degenerate = !(std::abs(area) > 0);
  const double sign = area > 0 ? 1.0 : -1.0;
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2& u = r.quad[e];
    const Vec2& v = r.quad[(e + 1) % n];
    r.slope[e] = u.y() == v.y() ? 0.0 : (v.x() - u.x()) / (v.y() - u.y());
    const Vec2 d = v - u;
    const double length = d.norm();
    if (!(length > 0)) degenerate = true;
    r.inward[e] = Vec2(-d.y(), d.x()) * (sign / length);
  }
  if (degenerate) r.inward.fill(Vec2(0, 0));
}

// The quadrilateral of receivers at height z (grid units).
inline std::array<Vec2, 4> region_quad(const WallImage& w, const Vec2& b, const GridLayer& grid,
                                       double z) {
  const Vec3& s = w.mirrored;
  const double low = std::max(w.base, z);
  const auto project = [&](const Vec2& x, double h) {
    const Vec2 r = project_onto_level(x, h, s, z);
    return Vec2((r.x() - grid.x0) / grid.spacing, (r.y() - grid.y0) / grid.spacing);
  };
  return {project(w.a, low), project(b, low), project(b, w.top), project(w.a, w.top)};
}

inline std::optional<Region> reflection_region(const WallImage& w, const Vec2& b,
                                               const GridLayer& grid) {
  const double z = grid.z;
  if (w.top < z) return std::nullopt;
  Region out;
  const Vec3& s = w.mirrored;
  if (!(s.z() - w.top > 1e3)) {
    out.everywhere = true;
    out.quad.fill(Vec2::Zero());
    out.inward.fill(Vec2::Zero());
    return out;
  }
  const std::array<Vec2, 4> q = region_quad(w, b, grid, z);
  std::copy(q.begin(), q.end(), out.quad.begin());
  prepare_edges(out);
  return out;
}

// The region of receivers at any height in [z_low, z_high] (the layer's lowest: grid.z <=
// z_low), false when the face is below all of them.
inline bool reflection_region(const WallImage& w, const Vec2& b, const GridLayer& grid,
                              double z_low, double z_high, HullRegion& out) {
  if (w.top < z_low) return false;
  out.everywhere = false;
  if (!(w.mirrored.z() - w.top > 1e3)) {
    out.everywhere = true;
    out.n = 4;
    out.quad.fill(Vec2::Zero());
    out.inward.fill(Vec2::Zero());
    return true;
  }
  thread_local std::vector<Vec2> corners;
  corners.clear();
  const double high = std::min(z_high, w.top);
  for (double z : {z_low, high, w.base}) {
    if (z < z_low || z > high) continue;
    for (const Vec2& v : region_quad(w, b, grid, z)) corners.push_back(v);
  }
  const std::vector<Vec2> hull = convex_hull(corners);
  out.n = static_cast<int>(std::min<std::size_t>(hull.size(), kMaxRegion));
  if (out.n < 3) {  // a degenerate hull (a wall edge-on): its points twice, as a thin polygon
    for (std::size_t k = 0; k < 4; ++k) out.quad[k] = hull[std::min(k, hull.size() - 1)];
    out.n = 4;
  } else {
    std::copy(hull.begin(), hull.begin() + out.n, out.quad.begin());
  }
  prepare_edges(out);
  return true;
}

// Where the box [lo, hi] (grid units) lies against the region's quadrilateral: inside by more
// than `margin` (every cell centre in it is in the region), outside one of its edges by more
// than `margin` (none is), or across (the row spans decide).
enum class BoxSide { Inside, Outside, Across };

template <int N>
inline BoxSide box_side(const ConvexRegion<N>& r, const Vec2& lo, const Vec2& hi, double margin) {
  if (r.inward[0].x() == 0 && r.inward[0].y() == 0) return BoxSide::Across;  // degenerate
  const Vec2 corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  bool inside = true;
  for (std::size_t e = 0; e < static_cast<std::size_t>(r.count()); ++e) {
    int out = 0;
    for (const Vec2& c : corners) {
      const double dist = (c - r.quad[e]).dot(r.inward[e]);
      if (dist < -margin) ++out;
      if (!(dist > margin)) inside = false;
    }
    if (out == 4) return BoxSide::Outside;
  }
  return inside ? BoxSide::Inside : BoxSide::Across;
}

// The x range of the convex quadrilateral `q` within the strip y0 <= y <= y1 (grid units); empty
// (lo > hi) when they do not meet.
template <int N>
inline void quad_strip_range(const ConvexRegion<N>& r, double y0, double y1, double& lo,
                             double& hi) {
  lo = 1e300, hi = -1e300;
  const auto n = static_cast<std::size_t>(r.count());
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2& u = r.quad[e];
    const Vec2& v = r.quad[(e + 1) % n];
    // The edge clipped to the strip: its x range there.
    const double ylo = std::min(u.y(), v.y()), yhi = std::max(u.y(), v.y());
    if (yhi < y0 || ylo > y1) continue;
    if (u.y() == v.y()) {
      lo = std::min({lo, u.x(), v.x()}), hi = std::max({hi, u.x(), v.x()});
      continue;
    }
    const double k = r.slope[e];
    const double ya = std::max(ylo, y0), yb = std::min(yhi, y1);
    const double xa = u.x() + (ya - u.y()) * k, xb = u.x() + (yb - u.y()) * k;
    lo = std::min({lo, xa, xb}), hi = std::max({hi, xa, xb});
  }
}

// Cells of rows y0..y1 whose centre may lie in `q`, widened by `margin` cells so that rounding
// only adds cells: columns [i0, i1], empty when i0 > i1.
template <int N>
inline void quad_span(const ConvexRegion<N>& q, int y0, int y1, double margin, int& i0, int& i1) {
  double lo, hi;
  quad_strip_range(q, y0 - margin, y1 + margin, lo, hi);
  if (lo > hi) {
    i0 = 1, i1 = 0;
    return;
  }
  i0 = static_cast<int>(std::ceil(std::max(lo - margin, -1.0)));
  i1 = static_cast<int>(std::floor(std::min(hi + margin, 1e9)));
}

// The same for one row.
template <int N>
inline void quad_row_span(const ConvexRegion<N>& q, int j, double margin, int& i0, int& i1) {
  quad_span(q, j, j, margin, i0, i1);
}

}  // namespace canyon::raytrace::detail
