#pragma once
// GPS almanacs (YUMA and SEM formats, as published by the US Coast Guard NAVCEN) and their
// propagation. Almanac orbits are Keplerian without harmonic corrections: kilometre-level
// accuracy for days to weeks, enough to predict the sky for map planning days ahead.
//
// The almanac week is transmitted modulo 1024 (10 bits). The full week is resolved against a
// reference time given by the caller: the candidate closest to it is taken.

#include <string>
#include <vector>

#include "canyon/gnss/ephemeris.hpp"

namespace canyon::gnss {

struct Almanac {
  SatelliteId sat;
  int health = 0;
  int week10 = 0;      // as in the file (modulo 1024)
  int week = 0;        // full GPS week, resolved against the reference time
  double toa_sow = 0;  // time of applicability [s of week]
  double e = 0;
  double i0 = 0;            // inclination [rad]
  double omega_dot = 0;     // rate of right ascension [rad/s]
  double sqrt_a = 0;        // [m^1/2]
  double omega0 = 0;        // longitude of the ascending node at the weekly epoch [rad]
  double omega = 0;         // argument of perigee [rad]
  double m0 = 0;            // mean anomaly at toa [rad]
  double af0 = 0, af1 = 0;  // clock [s], [s/s]
  int line = 0;

  geo::GpsTime toa() const { return geo::GpsTime::from_week_seconds(week, toa_sow); }
};

// Almanacs are usable this long either side of toa. Error grows to tens of km after months.
inline constexpr double kAlmanacValidity = 90.0 * 86400.0;

// Full week from a 10-bit week, nearest to `reference`.
int resolve_week10(int week10, geo::GpsTime reference);

// The almanac as a Keplerian record (no harmonic terms, toe = toc = toa), so that one orbit
// model serves both.
KeplerEphemeris to_kepler(const Almanac& almanac);

std::vector<Almanac> read_yuma(const std::string& path, geo::GpsTime reference);
std::vector<Almanac> read_sem(const std::string& path, geo::GpsTime reference);

}  // namespace canyon::gnss
