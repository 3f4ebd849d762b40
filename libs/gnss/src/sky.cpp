#include "canyon/gnss/sky.hpp"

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
    entry.state = evaluate(*chosen->record, query.time);
    if (frame) {
      const Ephemeris& record = *chosen->record;
      const auto path =
          signal_path([&record](geo::GpsTime t) { return evaluate(record, t); },
                      frame->origin_ecef(), query.time, orbit_constants(sat.system).omega_e);
      entry.look = geo::look_angles(*frame, path.satellite_in_receive_frame);
      entry.apparent_position = path.satellite_in_receive_frame;
      if (entry.look->elevation_rad * geo::kRadToDeg < query.mask_deg) continue;
    }
    sky.satellites.push_back(entry);
  }
  return sky;
}

}  // namespace canyon::gnss
