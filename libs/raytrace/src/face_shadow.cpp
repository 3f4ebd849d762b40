#include "face_shadow.hpp"

#include <algorithm>
#include <cmath>

#include "convex_ring.hpp"
#include "scanline_raster.hpp"
#include "wall_image.hpp"

namespace canyon::raytrace::detail {
namespace {

constexpr double kCellM = 1.0;           // target cell size on the face
constexpr int kMaxU = 128, kMaxH = 256;  // cells along and up the face, at most
// Half a cell, plus room for the rounding of the projection (1e-6 cell is ~1e-7 m here).
constexpr double kMargin = 0.5 + 1e-6;
constexpr double kClipM = 2e-3;  // twice the legs' 1 mm start offset

// Sutherland-Hodgman of one ring against the half-plane (v - a) . n >= c, into `out` (even-odd
// filling copes with the doubled edges it leaves along the clip line of a non-convex ring).
void clip_ring(const std::vector<Vec2>& ring, const Vec2& a, const Vec2& n, double c,
               std::vector<Vec2>& out) {
  out.clear();
  const std::size_t k = ring.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Vec2& p = ring[i];
    const Vec2& q = ring[(i + 1) % k];
    const double dp = (p - a).dot(n) - c, dq = (q - a).dot(n) - c;
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
}

// `rings` as `n` empty rings, keeping their storage.
void empty_rings(std::vector<std::vector<Vec2>>& rings, std::size_t n) {
  if (rings.size() < n) rings.resize(n);
  for (auto& r : rings) r.clear();
}

// A thread's scratch storage: tens of thousands of face rasters per layer, each of a few
// polygons, would otherwise allocate for every ring.
struct Scratch {
  Rasteriser raster;
  std::vector<std::vector<Vec2>> clipped, shape;
  std::vector<Vec2> corners;
};

}  // namespace

FaceShadow::FaceShadow(const Scene& scene, const Wall& wall, const FaceLeg& leg, double low,
                       std::span<const int> prisms, double reach)
    : low_(low) {
  const double height = std::max(wall.top - low, 1e-3);
  nu_ = std::clamp(static_cast<int>(std::ceil((wall.b - wall.a).norm() / kCellM)), 1, kMaxU);
  nh_ = std::clamp(static_cast<int>(std::ceil(height / kCellM)), 1, kMaxH);
  per_m_ = nh_ / height;
  state_.assign(static_cast<std::size_t>(nu_) * static_cast<std::size_t>(nh_),
                DirectState::Visible);
  rasterise(scene, wall, leg, prisms, reach);
}

CANYON_HOT void FaceShadow::rasterise(const Scene& scene, const Wall& wall, const FaceLeg& leg,
                                      std::span<const int> prisms, double reach) {
  const Vec2 edge = wall.b - wall.a;
  const double length = edge.norm();
  thread_local Scratch scratch;
  Rasteriser& raster = scratch.raster;
  raster.target(state_, nu_, nh_, kMargin);
  const Vec3& light = leg.light;
  const WallImage image = make_image(wall, 0, light);  // S' is behind the plane: ds < 0
  const Vec2& edge_scaled = image.edge_scaled;
  // Central projection from the light onto the wall's plane of a point in front of it, in
  // raster units (cell (i, j) centred at (i, j)).
  const auto project = [&](const Vec2& y, double h) {
    const Vec2 uh = project_onto_wall(image, light, y, h);
    return Vec2(uh.x() * nu_ - 0.5, (uh.y() - low_) * per_m_ - 0.5);
  };
  // How far along the wall (in u) a leg drifts while it gets kClipM out of the plane: the
  // leg's ground direction is that of S from the wall, or away from S' (the same for every
  // point of the face to ~1e-5 rad at 20,000 km).
  const Vec2 to_light = light.head<2>() - wall.a;
  const Vec2 dir = (leg.descends ? -to_light : to_light).normalized();
  const double out_rate = dir.dot(wall.normal);
  // (1 % and 1e-6 more for the direction's change over the face and rounding.)
  const double drift =
      out_rate > 1e-9 ? 1.01 * kClipM * std::abs(dir.dot(edge)) / length / out_rate / length + 1e-6
                      : 1e300;
  std::vector<std::vector<Vec2>>& rings = scratch.clipped;
  std::vector<std::vector<Vec2>>& shape = scratch.shape;
  for (int p : prisms) {
    const Prism& pr = scene.prisms()[static_cast<std::size_t>(p)];
    if (pr.top < leg.floor) continue;  // below every leg 1
    const double base = std::max(pr.base, leg.floor);
    // The stretch of the wall (u range) where the prism is in reach but within kClipM of the
    // plane: its vertices and edge crossings in that slab.
    double u0 = 1e300, u1 = -1e300;
    const auto in_slab = [&](const Vec2& v) {
      const double d = (v - wall.a).dot(wall.normal);
      return d > reach && d <= kClipM;
    };
    for (const auto& ring : pr.rings) {
      for (std::size_t k = 0, n = ring.size(); k < n; ++k) {
        const Vec2& a = ring[k];
        const Vec2& b = ring[(k + 1) % n];
        const double da = (a - wall.a).dot(wall.normal), db = (b - wall.a).dot(wall.normal);
        const auto add = [&](const Vec2& v) {
          const double u = (v - wall.a).dot(edge_scaled);
          u0 = std::min(u0, u), u1 = std::max(u1, u);
        };
        if (in_slab(a)) add(a);
        for (double c : {reach, kClipM}) {
          if ((da - c) * (db - c) < 0) add(a + (b - a) * ((da - c) / (da - db)));
        }
      }
    }
    if (u0 <= u1) {
      const double bottom = (base - low_) * per_m_ - 0.5 - kMargin;
      const double top = (pr.top - low_) * per_m_ - 0.5 + kMargin;
      raster.mark_uncertain((u0 - drift) * nu_ - 0.5 - kMargin, (u1 + drift) * nu_ - 0.5 + kMargin,
                            leg.descends ? bottom : -1e300, leg.descends ? 1e300 : top);
    }
    // The part more than kClipM in front: a prism again (rings clipped).
    if (rings.size() < pr.rings.size()) rings.resize(pr.rings.size());
    std::size_t n_rings = 0;
    for (const auto& ring : pr.rings) {
      clip_ring(ring, wall.a, wall.normal, kClipM, rings[n_rings]);
      if (rings[n_rings].size() >= 3) ++n_rings;
    }
    if (n_rings == 0) continue;
    if (pr.convex) {
      // Convex, and so is its part in front of the clip line: its shadow is the hull of its
      // corners' projections, one fill with no seams (convex_ring.hpp).
      empty_rings(shape, 1);
      shape[0] = convex_prism_shadow(rings[0], base, pr.top, project, scratch.corners);
      raster.fill({shape.data(), 1});
      continue;
    }
    empty_rings(shape, n_rings);
    for (std::size_t r = 0; r < n_rings; ++r) {
      for (const Vec2& v : rings[r]) shape[r].push_back(project(v, pr.top));
    }
    raster.fill({shape.data(), n_rings});  // the roof (with its courtyards)
    empty_rings(shape, 1);
    shape[0].resize(4);
    const auto on_clip_line = [&](const Vec2& v) {
      return std::abs((v - wall.a).dot(wall.normal) - kClipM) < 1e-9;
    };
    for (std::size_t r = 0; r < n_rings; ++r) {
      const std::vector<Vec2>& ring = rings[r];
      for (std::size_t k = 0, n = ring.size(); k < n; ++k) {
        const Vec2& a = ring[k];
        const Vec2& b = ring[(k + 1) % n];
        const Vec2 normal(b.y() - a.y(), a.x() - b.x());  // outward (scene.hpp), unnormalised
        if (!((light.head<2>() - a).dot(normal) > 0)) continue;  // faces away from the light
        shape[0][0] = project(a, base);
        shape[0][1] = project(b, base);
        shape[0][2] = project(b, pr.top);
        shape[0][3] = project(a, pr.top);
        // An edge along the clip line may be an artefact of clipping a non-convex ring (the
        // doubled bridge between two pieces), not a face: its quad is only Uncertain.
        raster.fill({shape.data(), 1}, on_clip_line(a) && on_clip_line(b) ? DirectState::Uncertain
                                                                          : DirectState::Blocked);
      }
    }
  }
}

}  // namespace canyon::raytrace::detail
