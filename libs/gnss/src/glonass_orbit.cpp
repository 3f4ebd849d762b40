// GLONASS broadcast orbit: numerical integration of the satellite's equations of motion in the
// rotating PZ-90 frame (GLONASS ICD 2008, Appendix A.3.1.2) with 4th-order Runge-Kutta.
#include <cmath>

#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {
namespace {

constexpr double kMu = 3.986004418e14;   // PZ-90.02 GM of the GLONASS ICD 2008 [m^3/s^2]
constexpr double kAe = 6378136.0;        // PZ-90 semi-major axis [m]
constexpr double kJ2 = 1082625.75e-9;    // second zonal harmonic
constexpr double kOmegaE = 7.292115e-5;  // [rad/s]
// 30 s steps keep the RK4 truncation error below a millimetre over the 15-30 min arcs used.
constexpr double kMaxStep = 30.0;

using State = Eigen::Matrix<double, 6, 1>;

State derivative(const State& s, const Eigen::Vector3d& accel) {
  const double x = s[0], y = s[1], z = s[2];
  const double r2 = x * x + y * y + z * z;
  const double r = std::sqrt(r2);
  const double mu_r3 = kMu / (r2 * r);
  const double j2 = 1.5 * kJ2 * kMu * kAe * kAe / (r2 * r2 * r);
  const double z2 = 5.0 * z * z / r2;
  const double w2 = kOmegaE * kOmegaE;
  State d;
  d[0] = s[3];
  d[1] = s[4];
  d[2] = s[5];
  d[3] = -mu_r3 * x - j2 * x * (1.0 - z2) + w2 * x + 2.0 * kOmegaE * s[4] + accel.x();
  d[4] = -mu_r3 * y - j2 * y * (1.0 - z2) + w2 * y - 2.0 * kOmegaE * s[3] + accel.y();
  d[5] = -mu_r3 * z - j2 * z * (3.0 - z2) + accel.z();
  return d;
}

}  // namespace

SatelliteState evaluate(const GlonassEphemeris& eph, geo::GpsTime t) {
  State s;
  s << eph.position, eph.velocity;
  double remaining = t - eph.tb;
  while (std::abs(remaining) > 1e-9) {
    const double h =
        std::abs(remaining) > kMaxStep ? std::copysign(kMaxStep, remaining) : remaining;
    const State k1 = derivative(s, eph.acceleration);
    const State k2 = derivative(s + 0.5 * h * k1, eph.acceleration);
    const State k3 = derivative(s + 0.5 * h * k2, eph.acceleration);
    const State k4 = derivative(s + h * k3, eph.acceleration);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    remaining -= h;
  }
  SatelliteState out;
  out.position = s.head<3>();
  out.velocity = s.tail<3>();
  // GLONASS clock: t_sys = t_sv + TauN - GammaN (t - tb); offset = -TauN + GammaN (t - tb).
  // The relativistic effect is already in the broadcast clock for GLONASS.
  out.clock_s = eph.minus_tau_n + eph.gamma_n * (t - eph.tb);
  return out;
}

}  // namespace canyon::gnss
