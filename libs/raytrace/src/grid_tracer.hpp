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
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include "canyon/raytrace/engine.hpp"
#include "face_shadow.hpp"

namespace canyon::raytrace::detail {

// A prism that may block leg 2 of a wall's reflections, and the box of the wall's face (u
// along the wall, h height) outside which it cannot.
struct ShadowBox {
  int prism;
  double u0, u1, h0, h1;
};

// Leg 2 (reflection point -> satellite) of one wall's reflections towards one satellite, for
// every reflection point on the face at height `low` or above: the prisms it can hit (each with
// its shadow box on the face) and, once the leg has had enough lookups, its face raster. None of
// it depends on the receivers' layer beyond `low`: a list made for a lower `low` is a superset
// (the sweep towards the satellite is longer, its floor lower) and the raster covers more of the
// face, so it serves every layer at or above its `low` with the same, exact, answers.
struct Leg2Work {
  double low = 0;
  bool ready = false;  // prisms and boxes made (on first use)
  std::vector<int> prisms;
  std::vector<ShadowBox> boxes;
  int tests = 0;  // lookups before the raster is made
  std::optional<FaceShadow> face;
  std::size_t counted_bytes = 0;  // what a SatelliteMemo holding it has counted for it
};

// One satellite's leg-2 work kept across the calls of one epoch (the bands of a sloping layer),
// by wall index, up to `budget_bytes` of lists and rasters (work past it is redone by the calls
// that need it: the memo only saves time, so a full one costs no answer).
struct SatelliteMemo {
  std::unordered_map<int, std::unique_ptr<Leg2Work>> leg2;
  std::size_t bytes = 0, budget_bytes = 0;
};

// Fills slice `s` of `out` (every cell: class, extra path, wall) for satellite `sat`.
// `out.inside` must already be set. Thread-safe for distinct `s`. `memo` (may be null): the
// satellite's work from earlier calls at lower or equal layers, reused and added to.
void trace_satellite(const Scene& scene, const GridLayer& grid, const Vec3& sat, std::size_t s,
                     GridResult& out, SatelliteMemo* memo = nullptr);

}  // namespace canyon::raytrace::detail
