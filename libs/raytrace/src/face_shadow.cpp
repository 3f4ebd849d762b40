#include "face_shadow.hpp"

#include <algorithm>
#include <cmath>

#include "scanline_raster.hpp"

namespace canyon::raytrace::detail {
namespace {

constexpr double kCellM = 0.5;           // target cell size on the face
constexpr int kMaxU = 128, kMaxH = 256;  // cells along and up the face, at most
// Half a cell, plus room for the rounding of the projection (1e-6 cell is ~1e-7 m here).
constexpr double kMargin = 0.5 + 1e-6;

}  // namespace

FaceShadow::FaceShadow(const Scene& scene, const Wall& wall, const Vec3& sat, double low,
                       std::span<const int> prisms)
    : low_(low) {
  const Vec2 edge = wall.b - wall.a;
  const double length = edge.norm();
  const double height = std::max(wall.top - low, 1e-3);
  nu_ = std::clamp(static_cast<int>(std::ceil(length / kCellM)), 1, kMaxU);
  nh_ = std::clamp(static_cast<int>(std::ceil(height / kCellM)), 1, kMaxH);
  per_m_ = nh_ / height;
  state_.assign(static_cast<std::size_t>(nu_) * static_cast<std::size_t>(nh_),
                DirectState::Visible);
  Rasteriser raster(state_, nu_, nh_, kMargin);
  const Vec2 edge_scaled = edge / edge.squaredNorm();
  const double ds = (sat.head<2>() - wall.a).dot(wall.normal);
  // Central projection from S onto the wall's plane of a point in front of it, in raster units
  // (cell (i, j) centred at (i, j)): S + (Y - S) t with t = ds / (ds - d_Y).
  const auto project = [&](const Vec2& y, double h) {
    const double t = ds / (ds - (y - wall.a).dot(wall.normal));
    const Vec2 q = sat.head<2>() + (y - sat.head<2>()) * t;
    const double z = sat.z() + (h - sat.z()) * t;
    return Vec2((q - wall.a).dot(edge_scaled) * nu_ - 0.5, (z - low_) * per_m_ - 0.5);
  };
  std::vector<std::vector<Vec2>> shape;
  for (int p : prisms) {
    const Prism& pr = scene.prisms()[static_cast<std::size_t>(p)];
    shape.assign(pr.rings.size(), {});
    for (std::size_t r = 0; r < pr.rings.size(); ++r) {
      for (const Vec2& v : pr.rings[r]) shape[r].push_back(project(v, pr.top));
    }
    raster.fill(shape);  // the roof (with its courtyards)
    shape.assign(1, std::vector<Vec2>(4));
    for (const auto& ring : pr.rings) {
      for (std::size_t k = 0, n = ring.size(); k < n; ++k) {
        const Vec2& a = ring[k];
        const Vec2& b = ring[(k + 1) % n];
        const Vec2 normal(b.y() - a.y(), a.x() - b.x());       // outward (scene.hpp), unnormalised
        if (!((sat.head<2>() - a).dot(normal) > 0)) continue;  // faces away from S
        shape[0][0] = project(a, pr.base);
        shape[0][1] = project(b, pr.base);
        shape[0][2] = project(b, pr.top);
        shape[0][3] = project(a, pr.top);
        raster.fill(shape);
      }
    }
  }
}

}  // namespace canyon::raytrace::detail
