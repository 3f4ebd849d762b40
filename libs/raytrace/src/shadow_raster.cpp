#include "shadow_raster.hpp"

#include <algorithm>
#include <cmath>

#include "central_projection.hpp"
#include "hot_path.hpp"
#include "scanline_raster.hpp"
#include "shadow_reach.hpp"

namespace canyon::raytrace::detail {
namespace {

constexpr double kMarginM = 1e-5;

}  // namespace

std::vector<DirectState> direct_shadow_raster(const Scene& scene, const GridLayer& grid,
                                              const Vec3& sat) {
  std::vector<DirectState> state;
  direct_shadow_raster(scene, grid, sat, state);
  return state;
}

CANYON_HOT void direct_shadow_raster(const Scene& scene, const GridLayer& grid, const Vec3& sat,
                                     std::vector<DirectState>& state) {
  const double z = grid.z;
  // The satellite must be far above every roof for the central projection (always true for a
  // satellite above the horizon: kilometres at 1 deg of elevation).
  if (!(sat.z() - std::max(z, scene.max_top()) > 1e3)) {
    state.assign(grid.size(), DirectState::Uncertain);
    return;
  }
  state.assign(grid.size(), DirectState::Visible);
  Rasteriser raster(state, grid.nx, grid.ny, kMarginM / grid.spacing);
  // Central projection from S onto the plane z of a point at height h, in grid units.
  const auto project = [&](const Vec2& x, double h) {
    const Vec2 r = project_onto_level(x, h, sat, z);
    return Vec2((r.x() - grid.x0) / grid.spacing, (r.y() - grid.y0) / grid.spacing);
  };
  const ShadowReach reach(grid, sat, scene.max_top());
  std::vector<std::vector<Vec2>> shape;
  for (const Prism& p : scene.prisms()) {
    // Entirely below the layer. (A roof at z still touches receivers on its outline.)
    if (p.top < z) continue;
    if (!reach.may_reach(p.min, p.max, p.top)) continue;
    shape.assign(p.rings.size(), {});
    for (std::size_t r = 0; r < p.rings.size(); ++r) {
      for (const Vec2& v : p.rings[r]) shape[r].push_back(project(v, p.top));
    }
    raster.fill(shape);  // the roof (with its courtyards)
  }
  shape.assign(1, std::vector<Vec2>(4));
  for (const auto* walls : {&scene.walls(), &scene.terrain_walls()})
    for (const Wall& w : *walls) {
      if (w.top < z) continue;
      if (!reach.may_reach(w.a, w.b, w.top, 0)) continue;
      if (!((sat.head<2>() - w.a).dot(w.normal) > 0)) continue;  // faces away (or edge-on)
      const double low = std::max(w.base, z);
      shape[0][0] = project(w.a, low);
      shape[0][1] = project(w.b, low);
      shape[0][2] = project(w.b, w.top);
      shape[0][3] = project(w.a, w.top);
      raster.fill(shape);
    }
}

}  // namespace canyon::raytrace::detail
