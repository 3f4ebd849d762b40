#pragma once
// Direct-path visibility of a whole grid layer from one satellite, without a segment test per
// cell: each prism's exact shadow on the layer's plane is rasterised.
//
// Seen from the satellite S (a point, at its real distance), the receivers R on the plane z whose
// segment R -> S meets a closed prism are the prism's central projection from S onto that
// plane: the projection of the part of the prism above z, which is the union of the projections
// of its faces that face S (its roof, and the walls whose outward normal points towards S).
// Each is a polygon (a projected wall is a convex quadrilateral), filled by scanlines at the
// cells' centres. A cell whose centre is within a margin of any of those polygons' edges is
// left Uncertain, to be decided by the exact segment test: the margin (1e-5 m, widened along
// edges that cross a row at a shallow angle) covers the rounding of the projection and of the
// crossings, so Visible and Blocked are what the exact test would say.
#include <cstdint>
#include <vector>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace::detail {

enum class DirectState : std::uint8_t { Visible = 0, Uncertain = 1, Blocked = 2 };

// One state per cell of `grid` (index j * nx + i). All Uncertain when the satellite is not
// well above every roof (then the projection is not defined everywhere).
std::vector<DirectState> direct_shadow_raster(const Scene& scene, const GridLayer& grid,
                                              const Vec3& satellite);
// The same into `state` (its storage reused).
//
// (Below: also for exit_height_raster.cpp.) The prisms (ascending) that can cast a shadow from
// `satellite` within 1 m of the rectangle of `grid`'s cell centres on its plane z (a thread's
// list, valid until its next call).
const std::vector<int>& prisms_in_sweep(const Scene& scene, const GridLayer& grid,
                                        const Vec3& satellite);
void direct_shadow_raster(const Scene& scene, const GridLayer& grid, const Vec3& satellite,
                          std::vector<DirectState>& state);

}  // namespace canyon::raytrace::detail
