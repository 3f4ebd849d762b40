#include "canyon/raytrace/diffraction.hpp"

#include <algorithm>
#include <vector>

namespace canyon::raytrace {
namespace {

// A roof edge in the vertical plane of the path: distance t along the ground from the
// receiver, height h above the receiver.
struct Edge {
  double t, h;
};

// Entry and exit of the half-line o + t u (t > 0) through a prism's footprint, or false.
bool footprint_crossing(const Prism& prism, const Vec2& o, const Vec2& u, double& t_in,
                        double& t_out) {
  t_in = 1e300;
  t_out = -1e300;
  for (const auto& ring : prism.rings) {
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Vec2& a = ring[k];
      const Vec2 e = ring[(k + 1) % ring.size()] - a;
      const double denom = u.x() * e.y() - u.y() * e.x();
      if (std::abs(denom) < 1e-12) continue;  // parallel: its end points are other edges'
      const Vec2 w = a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
      const double s = (w.x() * u.y() - w.y() * u.x()) / denom;
      if (s < 0 || s > 1 || t <= 0) continue;
      t_in = std::min(t_in, t);
      t_out = std::max(t_out, t);
    }
  }
  return t_in <= t_out;
}

// The edge of `edges` with the largest v * sqrt(lambda) over the path from `a` towards `b`
// (b = nullptr: from a along `dir` to infinity), among edges strictly between them; -1 if
// none rises above the path.
int main_edge(const std::vector<Edge>& edges, const Edge& a, const Edge* b, const Vec2& dir,
              double& v_best) {
  int best = -1;
  v_best = 0;
  Vec2 d = dir;
  double length = 0;
  if (b) {
    d = Vec2(b->t - a.t, b->h - a.h);
    length = d.norm();
    if (length <= 0) return -1;
    d /= length;
  }
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    if (e.t <= a.t || (b && e.t >= b->t)) continue;
    const Vec2 w(e.t - a.t, e.h - a.h);
    const double d1 = w.dot(d);
    const double clearance = d.x() * w.y() - d.y() * w.x();  // above the path: > 0
    if (d1 <= 0 || clearance <= 0) continue;
    const double v = b ? clearance * std::sqrt(2.0 * length / (d1 * std::max(length - d1, 1e-9)))
                       : clearance * std::sqrt(2.0 / d1);
    if (v > v_best) v_best = v, best = static_cast<int>(k);
  }
  return best;
}

}  // namespace

DiffractionPath roof_diffraction(const Scene& scene, const Vec3& receiver, const Vec3& satellite) {
  DiffractionPath out;
  const Vec3 to = satellite - receiver;
  const double horizontal = std::hypot(to.x(), to.y());
  if (to.z() <= 0 || horizontal <= 0) return out;
  const Vec2 u(to.x() / horizontal, to.y() / horizontal);
  const double tan_el = to.z() / horizontal;
  const Vec2 dir = Vec2(horizontal, to.z()).normalized();  // (along the ground, up)
  // An edge can rise above the ray only where the ray is still below the tallest roof.
  const double reach = std::min((scene.max_top() - receiver.z()) / tan_el, 20000.0);
  if (reach <= 0) return out;
  const Vec2 o = receiver.head<2>();
  thread_local std::vector<int> candidates;
  candidates.clear();
  scene.prisms_touching({o, o + reach * u}, receiver.z(), scene.max_top(), candidates);
  thread_local std::vector<Edge> edges;
  edges.clear();
  for (int i : candidates) {
    const Prism& p = scene.prisms()[static_cast<std::size_t>(i)];
    double t_in = 0, t_out = 0;
    if (!footprint_crossing(p, o, u, t_in, t_out)) continue;
    // A structure the path passes under (a deck above the ray all the way across) is not an
    // edge it goes over.
    if (p.base > receiver.z() + t_out * tan_el) continue;
    edges.push_back({t_in, p.top - receiver.z()});
  }
  const Edge origin{0, 0};
  double v_main = 0;
  const int m = main_edge(edges, origin, nullptr, dir, v_main);
  if (m < 0) return out;
  const Edge main = edges[static_cast<std::size_t>(m)];
  double v_left = 0, v_right = 0;
  const int l = main_edge(edges, origin, &main, dir, v_left);
  const int r = main_edge(edges, main, nullptr, dir, v_right);
  out.v_sqrt_m[0] = static_cast<float>(v_main);
  if (l >= 0) out.v_sqrt_m[1] = static_cast<float>(v_left);
  if (r >= 0) out.v_sqrt_m[2] = static_cast<float>(v_right);
  // The path over the chosen edges, in order, then on to the satellite parallel to the direct
  // path: its length beyond the last edge equals the direct path's beyond that edge's foot.
  std::vector<Edge> path{origin};
  if (l >= 0) path.push_back(edges[static_cast<std::size_t>(l)]);
  path.push_back(main);
  if (r >= 0) path.push_back(edges[static_cast<std::size_t>(r)]);
  double length = 0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    length += std::hypot(path[k].t - path[k - 1].t, path[k].h - path[k - 1].h);
  }
  const Edge& last = path.back();
  out.excess_m = static_cast<float>(length - (last.t * dir.x() + last.h * dir.y()));
  return out;
}

}  // namespace canyon::raytrace
