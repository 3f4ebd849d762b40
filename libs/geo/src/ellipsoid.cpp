#include "canyon/geo/ellipsoid.hpp"

#include <cmath>

namespace canyon::geo {

Ecef to_ecef(const Geodetic& p) {
  using namespace wgs84;
  const double sin_lat = std::sin(p.lat_rad);
  const double cos_lat = std::cos(p.lat_rad);
  const double n = kSemiMajorAxis / std::sqrt(1.0 - kEccentricitySq * sin_lat * sin_lat);
  return {(n + p.height_m) * cos_lat * std::cos(p.lon_rad),
          (n + p.height_m) * cos_lat * std::sin(p.lon_rad),
          (n * (1.0 - kEccentricitySq) + p.height_m) * sin_lat};
}

Geodetic to_geodetic(const Ecef& r) {
  using namespace wgs84;
  const double p = std::hypot(r.x(), r.y());
  Geodetic out;
  out.lon_rad = (p > 0.0) ? std::atan2(r.y(), r.x()) : 0.0;
  if (p < 1e-9) {  // on the polar axis
    out.lat_rad = r.z() >= 0 ? kPi / 2 : -kPi / 2;
    out.height_m = std::abs(r.z()) - kSemiMinorAxis;
    return out;
  }
  // Iterate on latitude; height from the formula that stays well conditioned near the poles.
  double lat = std::atan2(r.z(), p * (1.0 - kEccentricitySq));
  for (int i = 0; i < 10; ++i) {
    const double s = std::sin(lat);
    const double n = kSemiMajorAxis / std::sqrt(1.0 - kEccentricitySq * s * s);
    const double h = p / std::cos(lat) - n;
    const double next = std::atan2(r.z(), p * (1.0 - kEccentricitySq * n / (n + h)));
    const bool done = std::abs(next - lat) < 1e-14;
    lat = next;
    if (done) break;
  }
  const double s = std::sin(lat);
  const double c = std::cos(lat);
  const double n = kSemiMajorAxis / std::sqrt(1.0 - kEccentricitySq * s * s);
  out.lat_rad = lat;
  out.height_m = p * c + r.z() * s - kSemiMajorAxis * kSemiMajorAxis / n;
  return out;
}

}  // namespace canyon::geo
