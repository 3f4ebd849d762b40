#pragma once
// Diffraction over roof edges for a blocked direct path: the path over the building edges in
// the vertical plane through the receiver and the satellite, by the Deygout construction of
// ITU-R P.526-15 (section 4.5.1): the edge with the largest Fresnel-Kirchhoff parameter v is the
// main edge; the sub-paths receiver -> main edge and main edge -> satellite each contribute
// their own largest-v edge (at most three edges in all).
//
// The satellite is at infinity: each edge's v is
//   v = h * sqrt(2 / (lambda * d1))        (d2 -> infinity),
// with h the edge's clearance above the ray perpendicular to it and d1 the distance along it.
// v scales as 1 / sqrt(lambda) for every edge, so the choice of edges does not depend on the
// signal: the geometry is traced once and each signal's loss follows from `v_sqrt_m`.
//
// Left out (stated): diffraction around vertical building corners (lateral paths), paths
// under raised structures (bridge decks), and edges the direct path clears by less than the
// first Fresnel zone (a LOS signal keeps its full power here).

#include <array>
#include <cmath>

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

struct DiffractionPath {
  // v * sqrt(lambda) of each diffracting edge (sqrt of metres); NaN for unused entries.
  std::array<float, 3> v_sqrt_m{NAN, NAN, NAN};
  // Geometric length of the path over the edges minus the direct path's, metres.
  float excess_m = NAN;
  int edges() const {
    return (std::isnan(v_sqrt_m[0]) ? 0 : 1) + (std::isnan(v_sqrt_m[1]) ? 0 : 1) +
           (std::isnan(v_sqrt_m[2]) ? 0 : 1);
  }
  bool valid() const { return !std::isnan(excess_m); }
};

// The roof-edge diffraction path from `receiver` towards `satellite` (scene frame); invalid
// when no building prism blocks the direct path (or the satellite is at or below the horizon).
DiffractionPath roof_diffraction(const Scene& scene, const Vec3& receiver, const Vec3& satellite);

}  // namespace canyon::raytrace
