#pragma once
// The shadow cast on one wall's face by prisms in front of it, seen from a satellite or from its
// mirror image (private to libs/raytrace): where on the face a reflection point's leg (P -> S,
// or R -> P) is certainly clear, certainly blocked, or must get the exact test.
//
// A leg from P towards S meets prism X exactly when P is in X's central projection from S onto
// the wall's plane: the union of the projections of the faces of X that face S (its roof and
// its walls facing S), polygons again since the projection maps lines to lines. The same holds
// for a leg from P down to R with the mirrored satellite S' as the light and X cut at R's
// layer. They are rasterised on a grid over the face (u along the wall, h height) with a margin
// of half a cell (scanline_raster.hpp), so a cell that is not Uncertain is wholly in or wholly
// out of every shadow. The legs start 1 mm off P, so only the part of a prism more than 2 mm in
// front of the plane is rasterised (a prism crossing the plane is clipped there); a leg can reach
// the thin part nearer the plane only from face points close to where it touches the face, and
// those get Uncertain: a band over that stretch of the wall (heights from which a leg can pass the
// part: below its top for a rising leg, above its bottom for a descending one), widened by how
// far along the wall a leg drifts before it is 2 mm out. So the raster's answer is the exact
// test's.

#include <cstddef>
#include <span>
#include <vector>

#include "canyon/raytrace/scene.hpp"
#include "shadow_raster.hpp"

namespace canyon::raytrace::detail {

// Which leg of a reflection a face raster answers for. Leg 2 (P -> S) rises from the face
// towards the satellite, its light. Leg 1 (R -> P) runs from the face down to a receiver on the
// layer at `floor`: R, P and the mirrored satellite S' are on one line, so P is the central
// projection from S' of every point of the leg, and S' is its light; nothing below the layer is
// on it.
struct FaceLeg {
  Vec3 light;
  bool descends = false;  // leg 1
  double floor = -1e300;  // leg 1: the layer's height
};

class FaceShadow {
 public:
  // The face of `wall` between heights `low` and its top; `prisms` seen from the leg's light,
  // which must be far above every roof. `reach`: no leg comes nearer the plane than this
  // (kBehindM when the incidence is known to be steep enough, else 0): parts of prisms nearer
  // than that are out of reach.
  FaceShadow(const Scene& scene, const Wall& wall, const FaceLeg& leg, double low,
             std::span<const int> prisms, double reach);

  // Storage held (bytes), for callers that keep rasters under a memory budget.
  std::size_t bytes() const { return state_.capacity() * sizeof(DirectState); }

  // State of the point at fraction u along the wall (0 at a, 1 at b) and height h on the face.
  DirectState at(double u, double h) const {
    int i = static_cast<int>(u * nu_), j = static_cast<int>((h - low_) * per_m_);
    i = i < 0 ? 0 : (i >= nu_ ? nu_ - 1 : i);
    j = j < 0 ? 0 : (j >= nh_ ? nh_ - 1 : j);
    return state_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nu_) +
                  static_cast<std::size_t>(i)];
  }

 private:
  void rasterise(const Scene& scene, const Wall& wall, const FaceLeg& leg,
                 std::span<const int> prisms, double reach);

  int nu_ = 1, nh_ = 1;
  double low_ = 0, per_m_ = 1;  // rows per metre of height
  std::vector<DirectState> state_;
};

}  // namespace canyon::raytrace::detail
