#include "canyon/gnss/almanac.hpp"

#include <cmath>
#include <cstdlib>

namespace canyon::gnss {

int resolve_week10(int week10, geo::GpsTime reference) {
  const int ref = reference.week();
  int best = week10;
  for (int k = 0; k < 8; ++k) {
    const int candidate = week10 + 1024 * k;
    if (std::abs(candidate - ref) < std::abs(best - ref)) best = candidate;
  }
  return best;
}

KeplerEphemeris to_kepler(const Almanac& a) {
  KeplerEphemeris k;
  k.sat = a.sat;
  k.toe = a.toa();
  k.toc = a.toa();
  k.toe_sow = a.toa_sow;
  k.af0 = a.af0;
  k.af1 = a.af1;
  k.e = a.e;
  k.sqrt_a = a.sqrt_a;
  k.m0 = a.m0;
  k.omega0 = a.omega0;
  k.omega = a.omega;
  k.omega_dot = a.omega_dot;
  k.i0 = a.i0;
  k.health = a.health;
  k.healthy = a.health == 0;
  k.validity_s = kAlmanacValidity;
  k.line = a.line;
  return k;
}

}  // namespace canyon::gnss
