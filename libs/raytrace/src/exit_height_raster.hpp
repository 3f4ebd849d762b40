#pragma once
// Direct-path visibility of a layer whose cells stand at their own heights (a flight level over
// sloping ground, GridLayer::heights) from one satellite, in one pass for the whole layer.
//
// The segment from a receiver R (height z_R) to the satellite S continues below R down to the
// point Q where it meets the layer's lowest plane z0 (Q: the central projection of R from S onto
// z0). Every receiver on the line from Q to S has the same prisms along it, and R's direct path
// is blocked exactly when one of them has a point on the line at height z_R or above (the line
// rises towards S, so that point is between R and S; prisms are closed). The highest point a
// prism has on the line is where the line last leaves it: on its roof or on one of its walls
// facing S. So one function of Q, the exit height H(Q) (the greatest height at which the line
// from Q to S crosses a roof or a wall facing S; none: -inf), decides every receiver: blocked
// when H(Q) >= z_R. On a planar layer every Q is its R and H >= z0 is the plane shadow of
// shadow_raster.hpp.
//
// H is rasterised once per satellite on the plane z0, in squares of the layer's spacing around
// the receivers' Q. Each roof and each wall facing S is projected from S onto z0 (the part above
// z0) and filled by scanlines with a margin of half a square plus rounding (scanline_raster.hpp),
// so a square that a face's fill does not leave Uncertain is wholly inside its projection. Over
// a square a face's H takes its extremes at the square's corners (a roof: its height; a wall: the
// height where the line from S through Q meets the wall's plane, a linear-fractional function
// of Q with a denominator of one sign). Per square, `lo` is the largest lower bound among the
// faces covering it wholly and `hi` the largest upper bound among those touching it. A receiver
// whose Q lies in a square is Blocked when z_R <= lo - margin, Visible when z_R > hi + margin
// (or no face touches the square), and Uncertain otherwise, for the exact segment test: the
// answers that are not Uncertain are the exact test's.

#include <vector>

#include "canyon/raytrace/engine.hpp"
#include "shadow_raster.hpp"

namespace canyon::raytrace::detail {

// One state per cell of `grid` (index j * nx + i), each cell at grid.height(i, j). All
// Uncertain when the satellite is not well above every roof and receiver.
void direct_states_at_heights(const Scene& scene, const GridLayer& grid, const Vec3& satellite,
                              std::vector<DirectState>& state);

}  // namespace canyon::raytrace::detail
