#pragma once
// The sky-view factor of a point: the share of the sky hemisphere the scene leaves open, the
// plain geometric proxy for GNSS degradation that physical predictions are compared with
// (`canyon validate` reports both against the measured errors).
//
// Defined as in urban climatology (Johnson & Watson 1984; Oke 1988): the cosine-weighted view
// of the sky, i.e. the fraction of the radiation a horizontal surface at the point would get
// from a uniform sky,
//   SVF = (1/pi) * integral over the open sky of sin(e) cos(e) de dphi      (e: elevation),
// which for a horizon at elevation h(phi) is 1 - mean over phi of sin^2 h. Every prism of the
// scene counts (buildings, raised structures, terrain blocks): along each azimuth a prism
// closes the elevations between its base seen from where the ray leaves it and its top seen
// from where the ray enters it, so a deck overhead closes the sky above its underside's edge
// and leaves the street below it open. The azimuth integral is a midpoint sum over `azimuths`
// directions; the elevation integral is exact for each.

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

// SVF in [0, 1] at `receiver` (scene frame). `azimuths`: directions of the midpoint sum
// (1440: 0.25 degree). A horizon without jumps (long walls) is summed to ~1e-8; where a
// building's vertical edge makes the horizon jump, a sample takes the whole jump or none of it:
// up to 1 / (2 azimuths) of the sky per jump from the horizon to the zenith (6e-4 at worst at
// the points of tests/raytrace/sky_view_test.cpp).
double sky_view_factor(const Scene& scene, const Vec3& receiver, int azimuths = 1440);

}  // namespace canyon::raytrace
