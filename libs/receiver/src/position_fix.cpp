#include "canyon/receiver/position_fix.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "canyon/geo/local_frame.hpp"

namespace canyon::receiver {

const char* to_string(ClockMode m) {
  return m == ClockMode::Estimated ? "estimated" : "synchronized";
}

std::vector<FixMeasurement> used_measurements(const std::vector<SignalObservation>& obs,
                                              const std::vector<SimulatedPseudorange>& sim) {
  std::vector<FixMeasurement> out;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!sim[i].used) continue;
    out.push_back({obs[i].satellite, obs[i].system, sim[i].error_m, sim[i].weight});
  }
  return out;
}

Fix solve_fix(const geo::Ecef& truth, const std::vector<FixMeasurement>& m, const FixOptions& o) {
  Fix fix;
  fix.n_used = static_cast<int>(m.size());
  // Constellations present: the first gets the clock, each further one an inter-system bias.
  std::vector<int> systems;
  for (const auto& x : m) {
    if (std::find(systems.begin(), systems.end(), x.system) == systems.end())
      systems.push_back(x.system);
  }
  const bool clock = o.clock == ClockMode::Estimated;
  const int n_states = 3 + (clock ? static_cast<int>(systems.size()) : 0);
  if (fix.n_used < n_states) {
    fix.reason =
        std::to_string(fix.n_used) + " satellites for " + std::to_string(n_states) + " unknowns";
    return fix;
  }
  const int n = fix.n_used;
  Eigen::VectorXd rho(n), w(n);
  for (int i = 0; i < n; ++i) {
    rho[i] = (m[static_cast<std::size_t>(i)].satellite - truth).norm() +
             m[static_cast<std::size_t>(i)].error_m;
    w[i] = m[static_cast<std::size_t>(i)].weight;
  }
  auto column_of = [&](int system) {
    return 3 +
           static_cast<int>(std::find(systems.begin(), systems.end(), system) - systems.begin());
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_states);
  x.head<3>() = truth;  // the truth is the natural start: the errors are metres, ranges 20,000 km
  Eigen::MatrixXd h(n, n_states);
  Eigen::VectorXd residual(n);
  for (fix.iterations = 1; fix.iterations <= o.max_iterations; ++fix.iterations) {
    h.setZero();
    for (int i = 0; i < n; ++i) {
      const auto& mi = m[static_cast<std::size_t>(i)];
      const Eigen::Vector3d los = mi.satellite - x.head<3>();
      const double range = los.norm();
      h.block<1, 3>(i, 0) = -los.transpose() / range;
      double predicted = range;
      if (clock) {
        const int c = column_of(mi.system);
        h(i, c) = 1.0;
        predicted += x[c];
      }
      residual[i] = rho[i] - predicted;
    }
    const Eigen::MatrixXd normal = h.transpose() * w.asDiagonal() * h;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) {
      fix.reason = "singular geometry";
      return fix;
    }
    const Eigen::VectorXd dx = ldlt.solve(h.transpose() * w.asDiagonal() * residual);
    x += dx;
    if (dx.head<3>().norm() < o.convergence_m) break;
  }
  fix.iterations = std::min(fix.iterations, o.max_iterations);
  fix.ok = true;
  fix.position = x.head<3>();
  if (clock) fix.clock_m = x[3];
  const geo::EnuFrame frame(geo::to_geodetic(truth));
  fix.error_enu = frame.rotate_to_enu(fix.position - truth);
  fix.error_h_m = fix.error_enu.head<2>().norm();
  fix.error_3d_m = fix.error_enu.norm();
  // DOPs from the unweighted geometry in ENU at the truth.
  Eigen::MatrixXd g = h;
  for (int i = 0; i < n; ++i) {
    g.block<1, 3>(i, 0) = frame.rotate_to_enu(h.block<1, 3>(i, 0).transpose()).transpose();
  }
  const Eigen::MatrixXd q = (g.transpose() * g).inverse();
  fix.hdop = std::sqrt(q(0, 0) + q(1, 1));
  fix.pdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2));
  return fix;
}

}  // namespace canyon::receiver
