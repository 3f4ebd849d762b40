#pragma once
// Weighted least-squares position fix (Gauss-Newton, Eigen) from simulated pseudoranges
// rho_i = |S_i - truth| + eps_i. States: position, plus (clock-estimated mode) a receiver clock
// bias and one inter-system bias per extra constellation; the synchronized mode (the paper's
// eqs. 5-7) solves position only. Positioning error = fix - truth. Too few satellites or a
// singular geometry is "no fix", never a 0 m error.

#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/pseudorange.hpp"

namespace canyon::receiver {

enum class ClockMode { Estimated, Synchronized };
const char* to_string(ClockMode m);

struct FixMeasurement {
  geo::Ecef satellite;
  int system = 0;
  double error_m = 0;  // pseudorange minus geometric range from the truth
  double weight = 1;
};

struct FixOptions {
  ClockMode clock = ClockMode::Estimated;
  int max_iterations = 10;
  double convergence_m = 1e-4;
};

struct Fix {
  bool ok = false;
  std::string reason;  // when !ok: "3 satellites for 4 unknowns", "singular geometry"
  geo::Ecef position{0, 0, 0};
  Eigen::Vector3d error_enu{0, 0, 0};  // fix - truth in the local ENU frame at the truth
  double error_h_m = 0, error_3d_m = 0;
  double hdop = 0, pdop = 0;
  double clock_m = 0;  // estimated receiver clock (first system), metres
  int n_used = 0, iterations = 0;
};

Fix solve_fix(const geo::Ecef& truth, const std::vector<FixMeasurement>& measurements,
              const FixOptions& options = {});

// Convenience: the used ones of simulate_pseudoranges() as fix measurements.
std::vector<FixMeasurement> used_measurements(const std::vector<SignalObservation>& obs,
                                              const std::vector<SimulatedPseudorange>& sim);

}  // namespace canyon::receiver
