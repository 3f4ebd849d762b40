#pragma once
// SP3 precise orbit reader (versions a-d): satellite positions (and clocks where given) at the
// file's epochs, in the file's time system converted to GPST; and the interpolation of a
// satellite's samples to any instant between them (an orbit source, see NavigationSet).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/orbit.hpp"
#include "canyon/gnss/satellite.hpp"

namespace canyon::gnss {

struct Sp3Sample {
  geo::GpsTime time;
  geo::Ecef position;             // [m], centre of mass, the file's frame (IGSxx)
  std::optional<double> clock_s;  // absent when the file flags it as bad (999999.999999)
  bool predicted = false;         // SP3-c/d orbit prediction flag ('P' in column 80)
};

struct Sp3File {
  std::string path;
  char version = 'c';
  std::string coordinate_frame;     // e.g. "IGS05"
  std::string time_system = "GPS";  // the header's (%c line), converted to GPST when read
  double interval_s = 0;            // the nominal epoch interval (median spacing)
  std::vector<geo::GpsTime> epochs;
  // Per satellite, in time order (the reader refuses epochs out of order and a satellite twice
  // in one epoch); positions flagged missing are left out (see `missing`).
  std::map<SatelliteId, std::vector<Sp3Sample>> samples;
  // The positions flagged missing (0.000000 for X, Y and Z), skipped: satellite and epoch.
  std::vector<std::pair<SatelliteId, geo::GpsTime>> missing;
};

Sp3File read_sp3(const std::string& path);

// One satellite's samples of one SP3 file, in time order (Sp3File::samples).
struct Sp3Track {
  SatelliteId sat;
  std::string file;
  double interval_s = 0;
  std::vector<Sp3Sample> samples;
};

// Positions are interpolated by a Lagrange polynomial through the kSp3Window samples around t
// (degree 9: the IGS-recommended order for 15-min orbits; interpolation error ~1 mm at mid-
// interval, see docs/forecast.md), clocks linearly between the two samples bracketing t.
inline constexpr int kSp3Window = 10;

// Why the track cannot give a position at t (outside its samples, too few samples, or a gap:
// the samples bracketing t more than 2 intervals apart, or the window spanning more than 12),
// or nothing when it can.
std::optional<std::string> sp3_gap(const Sp3Track& track, geo::GpsTime t);
// Whether the window used at t holds a predicted sample (an ultra-rapid file's second half);
// false for a track too short to interpolate.
bool sp3_predicted(const Sp3Track& track, geo::GpsTime t);
// The age NavigationSet::Selection reports for the track at t: t minus the sample at or before
// it; for a predicted window, t minus the track's last observed sample (its first sample if
// none is). t within the track.
double sp3_age_s(const Sp3Track& track, geo::GpsTime t, bool predicted);
// The interpolated position (and velocity, by a 1 s central difference) at t; clock_s is NaN
// unless both samples bracketing t have one. Call only where sp3_gap is empty.
SatelliteState interpolate(const Sp3Track& track, geo::GpsTime t);

}  // namespace canyon::gnss
