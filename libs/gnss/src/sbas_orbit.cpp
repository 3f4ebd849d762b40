// SBAS GEO broadcast orbit: second-order polynomial in ECEF (RTCA DO-229, message type 9).
#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {

SatelliteState evaluate(const SbasEphemeris& eph, geo::GpsTime t) {
  const double dt = t - eph.t0;
  SatelliteState out;
  out.position = eph.position + eph.velocity * dt + 0.5 * eph.acceleration * dt * dt;
  out.velocity = eph.velocity + eph.acceleration * dt;
  out.clock_s = eph.af0 + eph.af1 * dt;
  return out;
}

}  // namespace canyon::gnss
