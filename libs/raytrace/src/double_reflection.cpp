#include "canyon/raytrace/double_reflection.hpp"

#include <algorithm>
#include <vector>

#include "wall_image.hpp"

namespace canyon::raytrace {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A wall's plane as the image method needs it: foot a, unit outward normal n, and the
// position along the face (0 at a, 1 at b) of a point.
double in_front(const Wall& w, const Vec3& p) {
  return (p.head<2>() - w.a).dot(w.normal);
}
double along(const Wall& w, const Vec3& p) {
  const Vec2 e = w.b - w.a;
  return (p.head<2>() - w.a).dot(e) / e.squaredNorm();
}
bool on_face(const Wall& w, const Vec3& p) {
  const double u = along(w, p);
  return u >= 0 && u <= 1 && p.z() >= w.base && p.z() <= w.top;
}
Vec3 mirrored(const Wall& w, const Vec3& p, double d) {
  Vec3 m = p;
  m.head<2>() -= 2.0 * d * w.normal;
  return m;
}

struct Candidate {
  double extra;
  int near_wall, far_wall;
  Vec3 near_point, far_point;
};

}  // namespace

DoubleReflection shortest_double_reflection(const Scene& scene, const Vec3& r, const Vec3& s) {
  DoubleReflection out;
  const std::vector<Wall>& walls = scene.walls();
  // The path rises towards the satellite at its elevation on every leg (vertical walls keep the
  // slope), so it meets a wall no farther along the ground than (top - z_R) / tan(el): a wall
  // whose nearest point is farther from the receiver than that cannot be either bounce (the
  // straight distance is at most the path's length along the ground).
  const Vec3 to_s = s - r;
  const double ground = to_s.head<2>().norm();
  if (!(to_s.z() > 0) || !(ground > 0) || walls.empty()) return out;
  // The legs' slope is the last leg's, towards the satellite from the far bounce, which is
  // within a few kilometres of the receiver: its elevation differs from the receiver's by
  // < 1e-3 rad at 2e7 m. 0.1 % more ground per metre of rise covers that at every elevation
  // above 2 degrees, and only widens the bounds below.
  const double cot_el = ground / to_s.z() * 1.001;
  const Vec2 r2 = r.head<2>();
  const auto distance = [&](const Wall& w) {
    const Vec2 e = w.b - w.a;
    const double t = std::clamp((r2 - w.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    return (w.a + t * e - r2).norm();
  };
  const auto reach = [&](double top) { return (top - r.z()) * cot_el + 1e-6; };
  // One pass over the walls within reach: those the satellite is in front of can be the first
  // bounce (far_ok), those the receiver is in front of the last (nears, with their distance).
  struct Near {
    int wall;
    double dr, distance;
  };
  thread_local std::vector<unsigned char> far_ok;
  thread_local std::vector<Near> nears;
  far_ok.assign(walls.size(), 0);
  nears.clear();
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Wall& w = walls[i];
    if (!(w.top > w.base) || !(w.top > r.z())) continue;
    const double d = distance(w);
    if (d > reach(w.top)) continue;
    far_ok[i] = in_front(w, s) > 0;
    const double dr = in_front(w, r);
    if (dr > 0) nears.push_back({static_cast<int>(i), dr, d});
  }
  const double direct = to_s.norm();
  thread_local std::vector<Candidate> found;
  thread_local std::vector<int> prisms;
  found.clear();
  for (const Near& n : nears) {
    const std::size_t i = static_cast<std::size_t>(n.wall);
    const Wall& a = walls[i];
    const double dr = n.dr, d_a = n.distance;
    const Vec3 image = mirrored(a, r, dr);
    // The second leg leaves A's face away from the receiver's image, within the wedge the image
    // sees through A, and runs at most the reach left after the first leg; so the first
    // bounce is within max(|I - a|, |I - b|) + left of the image I, in that wedge: a sector
    // the polygon below circumscribes (the window, and points on the rays of 8 equal parts of
    // its angle at the sector's radius over the cosine of half a part). The scene's index finds
    // the prisms touching it.
    const double left = reach(scene.max_top()) - d_a;
    if (!(left > 0)) continue;
    const Vec2 i2 = image.head<2>(), ia = a.a - i2, ib = a.b - i2;
    const double radius = std::max(ia.norm(), ib.norm()) + left;
    const double t0 = std::atan2(ia.y(), ia.x());
    double sweep = std::atan2(ib.y(), ib.x()) - t0;
    if (sweep > kPi) sweep -= 2 * kPi;
    if (sweep < -kPi) sweep += 2 * kPi;  // the image is behind A: the wedge is under 180 deg
    constexpr int kParts = 8;
    const double outer = radius / std::cos(std::abs(sweep) / (2 * kParts)) * (1 + 1e-9) + 1e-6;
    thread_local std::vector<Vec2> sector;
    sector.assign({a.a, a.b});
    for (int p = 0; p <= kParts; ++p) {
      const double t = t0 + sweep * p / kParts;
      sector.push_back(i2 + outer * Vec2(std::cos(t), std::sin(t)));
    }
    // And it is as high as the path is long along the ground times tan(el), so at least
    // z_R + tan(el) (x - R).u for any unit u (here the wedge's middle): lower prisms cannot
    // hold it.
    const Vec2 mid = (ia.normalized() + ib.normalized()).normalized();
    const Scene::Floor rising{r2, mid / cot_el, r.z() - 1e-6};
    prisms.clear();
    scene.prisms_touching(sector, r.z() + d_a / cot_el - 1e-6, scene.max_top() + 1e-6, prisms,
                          rising);
    for (int k : prisms) {
      if (k >= scene.building_prisms()) continue;  // terrain blocks do not reflect
      for (const Wall& b : scene.walls_of(k)) {
        const std::size_t f = static_cast<std::size_t>(&b - walls.data());
        if (f == i || !far_ok[f]) continue;
        // The receiver's image in A must be in front of B, and the satellite too, so that the
        // line from the satellite to the second image crosses B's plane between them.
        const double d1 = in_front(b, image);
        if (!(d1 > 0)) continue;
        const double ds = in_front(b, s);
        const Vec3 image2 = mirrored(b, image, d1);
        const Vec3 far_point = s + (image2 - s) * (ds / (ds + d1));
        if (!on_face(b, far_point)) continue;
        // From there on to the first image: it crosses A's plane where the signal meets A.
        const double dp = in_front(a, far_point);
        if (!(dp > 0)) continue;
        const Vec3 near_point = far_point + (image - far_point) * (dp / (dp + dr));
        if (!on_face(a, near_point) || !(in_front(b, near_point) > 0)) continue;
        // |S - I2| - |S - R|, without the cancellation of two 2e7 m lengths.
        const double l2 = (s - image2).norm();
        const double extra = (image2 - r).dot(image2 + r - 2.0 * s) / (l2 + direct);
        found.push_back({extra, static_cast<int>(i), static_cast<int>(f), near_point, far_point});
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const Candidate& x, const Candidate& y) {
    return x.extra < y.extra ||
           (x.extra == y.extra &&
            (x.near_wall < y.near_wall || (x.near_wall == y.near_wall && x.far_wall < y.far_wall)));
  });
  for (const Candidate& c : found) {
    // Each leg shortened at its bounce points, as the single reflection's (wall_image.hpp):
    // a leg that starts on a face must not count that face as an obstruction.
    if (scene.segment_blocked(r, detail::leg1_end(r, c.near_point)) >= 0) continue;
    if (scene.segment_blocked(detail::leg2_start(c.near_point, c.far_point),
                              detail::leg1_end(c.near_point, c.far_point)) >= 0)
      continue;
    if (scene.segment_blocked(detail::leg2_start(c.far_point, s), s) >= 0) continue;
    out.near_wall = c.near_wall, out.far_wall = c.far_wall;
    out.near_point = c.near_point, out.far_point = c.far_point;
    out.extra_path_m = c.extra;
    break;
  }
  return out;
}

}  // namespace canyon::raytrace
