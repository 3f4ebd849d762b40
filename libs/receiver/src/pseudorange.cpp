#include "canyon/receiver/pseudorange.hpp"

#include <cmath>

namespace canyon::receiver {

std::vector<SimulatedPseudorange> simulate_pseudoranges(const std::vector<SignalObservation>& obs,
                                                        const MultipathEnvelope& envelope,
                                                        const PseudorangeOptions& options) {
  std::vector<SimulatedPseudorange> out(obs.size());
  const double mask = options.mask_deg * geo::kDegToRad;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const SignalObservation& o = obs[i];
    SimulatedPseudorange& p = out[i];
    switch (o.cls) {
      case PathClass::LOS:
        p.error_m = 0;
        break;
      case PathClass::MULTIPATH:
        p.error_m = envelope.error_m(o.extra_path_m);
        break;
      case PathClass::NLOS:
        p.error_m = o.extra_path_m;
        break;
      case PathClass::BLOCKED:
        p.reason = "blocked";
        continue;
    }
    if (o.elevation_rad < mask) {
      p.reason = "below mask";
      continue;
    }
    if (o.cls == PathClass::NLOS && options.exclude_nlos) {
      p.reason = "nlos excluded";
      continue;
    }
    p.used = true;
    const double s = std::sin(o.elevation_rad);
    p.weight = options.elevation_weights ? s * s : 1.0;
  }
  return out;
}

}  // namespace canyon::receiver
