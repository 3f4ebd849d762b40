#pragma once
// The fast engine's whole-layer evaluation for one satellite (private to libs/raytrace).
//
// Direct path: the satellite's shadow raster (shadow_raster.hpp), exact test only on its edges.
// Reflections: each wall facing the satellite is visited only over the cells of its reflection
// region (wall_image.hpp), where the exact image-method test gives the candidate's point and
// extra path; a cell's candidates are tried in order of increasing extra path, the first with
// both legs clear is the answer. Instead of walking the scene index per leg, the legs get the
// exact segment test against short prism lists, built once per wall (leg 2, reflection point
// -> satellite: the prisms under the sweep of the face towards the satellite, each with the box
// of the face its shadow can fall on) and once per wall and tile of cells (leg 1, receiver ->
// reflection point: the prisms in the hull of the tile and the wall). A wall with many tests
// of a leg gets that leg's shadows rasterised on its face (face_shadow.hpp: seen from the
// satellite for leg 2, from the mirrored satellite for leg 1), which answers most of them
// without a test. Every list is a superset of what its legs can hit and the rasters are exact
// outside their margins, so the answers are those of the exact per-pair test.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace::detail {

// Fills slice `s` of `out` (every cell: class, extra path, wall) for satellite `sat`.
// `out.inside` must already be set. Thread-safe for distinct `s`.
void trace_satellite(const Scene& scene, const GridLayer& grid, const Vec3& sat, std::size_t s,
                     GridResult& out);

}  // namespace canyon::raytrace::detail
