#pragma once
// Second-order specular reflections: satellite -> wall B -> wall A -> receiver, found by the
// image method (the receiver mirrored in A's plane, that image mirrored in B's; the path is as
// long as the straight line from the satellite to the second image). For the signals of
// satellites whose direct path and every single reflection are blocked: in a street canyon the
// opposite facades can pass a signal on twice, with an excess path of twice the street's width
// and more (Issue 37: the signals the TST recording tracks where the model had no path).
//
// Every pair of walls that can host the path is tried (A facing the receiver, B facing the
// satellite, both within the reach the path's rise allows, B in the sector the receiver's
// image sees through A: found through the scene's index), shortest first; the first whose three
// legs are clear is the answer, the same as trying every pair (DoubleReflection tests). Left
// out (stated): third and higher orders, reflections off roofs and the ground, and diffuse
// scattering.

#include <cmath>

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

struct DoubleReflection {
  int near_wall =
      -1;             // index into Scene::walls(): the last bounce, the wall seen from the receiver
  int far_wall = -1;  // the first bounce, the wall the satellite's signal meets first
  Vec3 near_point{0, 0, 0}, far_point{0, 0, 0};
  double extra_path_m = NAN;  // the path's length minus the direct path's
  bool valid() const { return near_wall >= 0; }
};

// The shortest double reflection from `satellite` to `receiver` (scene frame) with all three
// legs clear of the scene's prisms and terrain; invalid when there is none.
DoubleReflection shortest_double_reflection(const Scene& scene, const Vec3& receiver,
                                            const Vec3& satellite);

}  // namespace canyon::raytrace
