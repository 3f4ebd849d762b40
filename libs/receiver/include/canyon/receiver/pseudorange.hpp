#pragma once
// Simulated pseudorange errors from signal classes (the paper's eqs. 2-3):
//   LOS: 0; MULTIPATH: the correlator envelope at the reflection's extra path;
//   NLOS: the extra path itself (only the reflection is tracked); BLOCKED: not received.

#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/envelope.hpp"

namespace canyon::receiver {

enum class PathClass { LOS, MULTIPATH, NLOS, BLOCKED };

struct SignalObservation {
  geo::Ecef satellite;  // position the received signal left from (receive-instant ECEF)
  int system = 0;       // constellation key (e.g. the RINEX letter): one clock bias each
  PathClass cls = PathClass::LOS;
  double extra_path_m = 0;  // reflection minus direct length (MULTIPATH, NLOS)
  double elevation_rad = 0;
};

struct PseudorangeOptions {
  double mask_deg = 10.0;
  // Drop NLOS signals, as a receiver with a C/N0 mask does for weak reflection-only signals.
  bool exclude_nlos = false;
  bool elevation_weights = false;  // weight sin^2(el); else 1
};

struct SimulatedPseudorange {
  double error_m = 0;  // epsilon: pseudorange minus geometric range
  bool used = false;
  double weight = 0;
  const char* reason = "";  // why not used: "blocked", "below mask", "nlos excluded"
};

std::vector<SimulatedPseudorange> simulate_pseudoranges(const std::vector<SignalObservation>& obs,
                                                        const MultipathEnvelope& envelope,
                                                        const PseudorangeOptions& options);

}  // namespace canyon::receiver
