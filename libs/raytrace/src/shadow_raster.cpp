#include "shadow_raster.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "central_projection.hpp"
#include "convex_ring.hpp"
#include "geometry2d.hpp"
#include "hot_path.hpp"
#include "scanline_raster.hpp"
#include "shadow_reach.hpp"

namespace canyon::raytrace::detail {
namespace {

constexpr double kMarginM = 1e-5;
// A prism whose shadow stays farther than this (metres) from the layer's rectangle blocks none
// of its receivers; its fill could only have left some cells Uncertain (the rows of its
// vertices), which the exact test then decides, so leaving it out changes no answer.
constexpr double kSweepCushionM = 1.0;

}  // namespace

// The prisms (ascending) that can cast a shadow within kSweepCushionM of the layer's rectangle
// G. The segment from a receiver Y at z to the satellite S is at height h
// above Y + (h - z) / (S.z - z) (S - Y) (horizontally), so every point of it up to the tallest
// roof lies over the hull of G and of G scaled towards S by f = (max_top - z) / (S.z - z): a
// prism whose footprint misses that hull (a strip from the layer towards the satellite) blocks
// no receiver's direct path. On a small layer (a band block of a sloping one) within a halo of
// kilometres, that leaves out most of the scene: a tower 500 m away shadows the block only from
// a narrow range of azimuths. Scene::prisms_touching widens boxes, so rounding only adds.
const std::vector<int>& prisms_in_sweep(const Scene& scene, const GridLayer& grid,
                                        const Vec3& sat) {
  thread_local std::vector<int> list;
  thread_local std::vector<Vec2> points;
  const double z = grid.z;
  const double c = kSweepCushionM;
  const Vec2 lo(grid.x0 - c, grid.y0 - c);
  const Vec2 hi(grid.x0 + (grid.nx - 1) * grid.spacing + c,
                grid.y0 + (grid.ny - 1) * grid.spacing + c);
  const double f = std::max(0.0, (scene.max_top() - z) / (sat.z() - z)) * (1 + 1e-9) + 1e-12;
  const Vec2 s = sat.head<2>();
  points.clear();
  for (const Vec2& corner : {lo, hi, Vec2(lo.x(), hi.y()), Vec2(hi.x(), lo.y())}) {
    points.push_back(corner);
    points.push_back(corner + (s - corner) * f);
  }
  list.clear();
  scene.prisms_touching(points, z - 1e-6, scene.max_top() + 1e-6, list);
  // Ascending, by a bitmap over the scene's prisms rather than a sort: over hilly ground the
  // list holds tens of thousands of terrain blocks (the sort was 3 % of Kwun Tong's run), and
  // a pass over one bit per prism costs less. (Each prism is listed once.)
  thread_local std::vector<std::uint64_t> bits;
  bits.assign((scene.prisms().size() + 63) / 64, 0);
  for (int k : list) bits[static_cast<std::size_t>(k) >> 6] |= std::uint64_t{1} << (k & 63);
  list.clear();
  for (std::size_t w = 0; w < bits.size(); ++w) {
    for (std::uint64_t b = bits[w]; b != 0; b &= b - 1) {
      list.push_back(static_cast<int>(w * 64 + static_cast<std::size_t>(std::countr_zero(b))));
    }
  }
  return list;
}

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
  const std::vector<int>& near = prisms_in_sweep(scene, grid, sat);
  std::vector<std::vector<Vec2>> shape;
  std::vector<Vec2> corners;
  const int buildings = scene.building_prisms();
  // (States only rise, so the order of the fills does not matter.)
  for (int k : near) {
    const Prism& p = scene.prisms()[static_cast<std::size_t>(k)];
    // Entirely below the layer. (A roof at z still touches receivers on its outline.)
    if (p.top < z) continue;
    if (!reach.may_reach(p.min, p.max, p.top)) continue;
    if (p.convex) {
      // A convex prism (every terrain block, a box, and each convex footprint: 23 % of the
      // Manhattan model's): the projection of its part above z is the convex hull of its
      // corners' projections (the footprint's at max(base, z) and the roof's), filled once
      // instead of the roof and each wall facing S (a hilly city's direct rasters are mostly
      // terrain blocks' long shadows).
      shape.assign(1,
                   convex_prism_shadow(p.rings[0], std::max(p.base, z), p.top, project, corners));
      raster.fill(shape);
      continue;
    }
    shape.assign(p.rings.size(), {});
    for (std::size_t r = 0; r < p.rings.size(); ++r) {
      for (const Vec2& v : p.rings[r]) shape[r].push_back(project(v, p.top));
    }
    raster.fill(shape);  // the roof (with its courtyards)
  }
  shape.assign(1, std::vector<Vec2>(4));
  for (int k : near) {
    if (k >= buildings) break;  // `near` ascends: the terrain blocks (filled whole above) follow
    if (scene.prisms()[static_cast<std::size_t>(k)].convex) continue;  // filled whole above
    for (const Wall& w : scene.walls_of(k)) {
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
}

}  // namespace canyon::raytrace::detail
