#include "canyon/gnss/sky.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/gnss/signal_geometry.hpp"

namespace canyon::gnss {

Sky compute_sky(const NavigationSet& nav, const SkyQuery& query) {
  Sky sky;
  std::optional<geo::EnuFrame> frame;
  if (query.observer) frame.emplace(*query.observer);
  for (const SatelliteId& sat : nav.satellites()) {
    const auto chosen = nav.select(sat, query.time);
    if (!chosen) {
      if (query.explain_unavailable) {
        sky.unavailable.emplace_back(sat, nav.unavailable_reason(sat, query.time));
      }
      continue;
    }
    SkySatellite entry;
    entry.sat = sat;
    entry.source = chosen->source;
    entry.age_s = chosen->age_s;
    entry.state = chosen->evaluate(query.time);
    if (frame) {
      const NavigationSet::Selection& orbit = *chosen;
      const auto path =
          signal_path([&orbit](geo::GpsTime t) { return orbit.evaluate(t); }, frame->origin_ecef(),
                      query.time, orbit_constants(sat.system).omega_e);
      entry.look = geo::look_angles(*frame, path.satellite_in_receive_frame);
      entry.apparent_position = path.satellite_in_receive_frame;
      if (entry.look->elevation_rad * geo::kRadToDeg < query.mask_deg) continue;
    }
    sky.satellites.push_back(entry);
  }
  return sky;
}

double visible_fraction(double orbit_radius_m, double mask_deg) {
  constexpr double kEarthRadius = 6371e3;  // mean radius: the cap is a design figure
  const double m = mask_deg * geo::kDegToRad;
  const double psi =
      std::acos(std::clamp(kEarthRadius * std::cos(m) / orbit_radius_m, -1.0, 1.0)) - m;
  return psi > 0 ? 0.5 * (1.0 - std::cos(psi)) : 0.0;
}

}  // namespace canyon::gnss
