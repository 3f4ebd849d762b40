#include "canyon/raytrace/sky_view.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"

namespace canyon::raytrace {
namespace {

// A closed stretch of sin^2(elevation): sin^2 is monotone over [0, 90 deg], so unions of
// elevation intervals are unions of these, and the cosine-weighted sky between elevations e0
// and e1 is (sin^2 e1 - sin^2 e0) / 2 of the half an azimuth's hemisphere holds.
struct Closed {
  double q0, q1;
};

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double sky_view_factor(const Scene& scene, const Vec3& receiver, int azimuths) {
  const int n = std::max(azimuths, 8);
  const Vec2 r = receiver.head<2>();
  const double z = receiver.z();
  const double step = 2.0 * geo::kPi / n;
  // Sample k looks along phi_k = -pi + (k + 1/2) step. A vertex at angle theta sits at
  // t = (theta + pi) / step - 1/2 in sample units; an edge covers the samples k with
  // t_lower <= k < t_upper, counted from each vertex's own ceil(t), so that two edges meeting at
  // a vertex never both count, or both miss, a ray through it (the crossing parity stays right).
  std::vector<Vec2> dir(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double phi = -geo::kPi + (k + 0.5) * step;
    dir[static_cast<std::size_t>(k)] = Vec2(std::cos(phi), std::sin(phi));
  }
  std::vector<std::vector<Closed>> closed(static_cast<std::size_t>(n));
  std::vector<std::pair<int, double>> hits;  // (sample, distance) of one prism's crossings
  for (const Prism& p : scene.prisms()) {
    const double top = p.top - z, base = p.base - z;
    if (!(top > 0)) continue;  // closes nothing above the horizon
    hits.clear();
    for (const auto& ring : p.rings) {
      const std::size_t m = ring.size();
      for (std::size_t i = 0; i < m; ++i) {
        const Vec2 a = ring[i] - r, b = ring[(i + 1) % m] - r;
        const double ta = (std::atan2(a.y(), a.x()) + geo::kPi) / step - 0.5;
        const double tb = (std::atan2(b.y(), b.x()) + geo::kPi) / step - 0.5;
        double dt = tb - ta;
        if (dt > 0.5 * n) dt -= n;
        if (dt < -0.5 * n) dt += n;
        if (dt == 0) continue;  // along a ray (or degenerate): crosses none
        const bool a_lower = dt > 0;
        const double t_lo = a_lower ? ta : tb, t_hi = a_lower ? tb : ta;
        const long k0 = static_cast<long>(std::ceil(t_lo));
        long k1 = static_cast<long>(std::ceil(t_hi));
        if (t_hi < t_lo) k1 += n;  // the edge spans the seam at -pi
        const Vec2 e = b - a;
        for (long k = k0; k < k1; ++k) {
          const int kk = static_cast<int>(((k % n) + n) % n);
          const Vec2& u = dir[static_cast<std::size_t>(kk)];
          const double den = cross(u, e);
          if (den == 0) continue;
          const double s = cross(a, e) / den;  // r + s u is on the edge's line
          if (s > 0 && std::isfinite(s)) hits.emplace_back(kk, s);
        }
      }
    }
    std::sort(hits.begin(), hits.end());
    for (std::size_t g = 0; g < hits.size();) {
      std::size_t end = g;
      while (end < hits.size() && hits[end].first == hits[g].first) ++end;
      // An odd count: the receiver is inside the footprint (under a deck, or in a courtyard's
      // ring), so the first stretch starts at it.
      auto& list = closed[static_cast<std::size_t>(hits[g].first)];
      const auto close = [&](double d_in, double d_out) {
        // Elevations from the base seen where the ray leaves to the top seen where it enters.
        const double q1 = d_in > 0 ? top * top / (top * top + d_in * d_in) : 1.0;
        const double q0 = base > 0 ? base * base / (base * base + d_out * d_out) : 0.0;
        if (q1 > q0) list.push_back({q0, q1});
      };
      std::size_t i = g;
      if ((end - g) % 2 == 1) close(0.0, hits[i++].second);
      for (; i + 1 < end; i += 2) close(hits[i].second, hits[i + 1].second);
      g = end;
    }
  }
  double open = 0;
  for (auto& list : closed) {
    std::sort(list.begin(), list.end(),
              [](const Closed& a, const Closed& b) { return a.q0 < b.q0; });
    double shut = 0, lo = 0, hi = -1;
    for (const Closed& c : list) {
      if (c.q0 > hi) {
        if (hi > lo) shut += hi - lo;
        lo = c.q0, hi = c.q1;
      } else {
        hi = std::max(hi, c.q1);
      }
    }
    if (hi > lo) shut += hi - lo;
    open += 1.0 - std::min(shut, 1.0);
  }
  return open / n;
}

}  // namespace canyon::raytrace
