#pragma once
// Satellite position and clock from a broadcast record. Pure functions of immutable inputs:
// thread-safe.
//
// Position: ECEF (WGS 84 / PZ-90, treated as identical at the decimetre level) at the instant t,
// with no light-time correction (the IGS/SP3 convention). Clock: the satellite clock offset from
// its system time at t [s], including the relativistic eccentricity term for Keplerian orbits
// (dtr = F e sqrt(A) sin E); group delays (TGD/BGD) are signal-specific and not applied.

#include <Eigen/Core>

#include "canyon/gnss/ephemeris.hpp"

namespace canyon::gnss {

inline constexpr double kSpeedOfLight = 299792458.0;

struct SatelliteState {
  Eigen::Vector3d position{0, 0, 0};  // ECEF [m]
  Eigen::Vector3d velocity{0, 0, 0};  // ECEF [m/s] (in the rotating frame)
  double clock_s = 0;
};

// Earth-model constants each ICD prescribes for its own broadcast orbits.
struct OrbitConstants {
  double mu;       // gravitational parameter [m^3/s^2]
  double omega_e;  // Earth rotation rate [rad/s]
};
OrbitConstants orbit_constants(System system);

// BeiDou GEO satellites (C01-C05, C59-C63) use a different broadcast frame transformation.
bool is_beidou_geo(const SatelliteId& sat);

SatelliteState evaluate(const KeplerEphemeris& eph, geo::GpsTime t);
SatelliteState evaluate(const GlonassEphemeris& eph, geo::GpsTime t);
SatelliteState evaluate(const SbasEphemeris& eph, geo::GpsTime t);
SatelliteState evaluate(const Ephemeris& eph, geo::GpsTime t);

}  // namespace canyon::gnss
