#pragma once
// The satellites at an instant, optionally as seen from a place (azimuth/elevation above a mask).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/navigation_set.hpp"

namespace canyon::gnss {

struct SkyQuery {
  geo::GpsTime time;
  std::optional<geo::Geodetic> observer;
  double mask_deg = 0.0;  // with an observer: list satellites with elevation >= mask
  // Fill Sky::unavailable with a reason per satellite (string work a per-epoch map run skips).
  bool explain_unavailable = true;
};

struct SkySatellite {
  SatelliteId sat;
  OrbitSource source = OrbitSource::Broadcast;
  double age_s = 0;               // query time minus the record's reference epoch
  SatelliteState state;           // at the query time, no light time (IGS convention)
  std::optional<geo::AzEl> look;  // from the light-time and Earth-rotation corrected position
  // With an observer: that corrected position (where the received signal left the satellite,
  // in the ECEF frame of the reception instant), the one to trace rays towards.
  std::optional<geo::Ecef> apparent_position;
};

struct Sky {
  std::vector<SkySatellite> satellites;  // sorted G, R, E, C, J, I, S then number
  std::vector<std::pair<SatelliteId, std::string>> unavailable;  // in the inputs, none usable
};

Sky compute_sky(const NavigationSet& nav, const SkyQuery& query);

// The fraction of a constellation's satellites above elevation `mask_deg` from a point on the
// Earth, for satellites spread uniformly over a sphere of radius `orbit_radius_m` (a MEO
// constellation's design; GEO and IGSO are regional and are not): the spherical cap of
// Earth-central half-angle psi = acos(R cos(mask) / r) - mask, (1 - cos psi) / 2. GPS at 10 deg:
// 0.30, i.e. ~9 of 31 in view.
double visible_fraction(double orbit_radius_m, double mask_deg);

}  // namespace canyon::gnss
