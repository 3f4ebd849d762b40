#include "canyon/gnss/signal_geometry.hpp"

#include <cmath>

namespace canyon::gnss {

geo::Ecef earth_rotation(const geo::Ecef& p, double seconds, double omega_e) {
  const double theta = omega_e * seconds;
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z()};
}

SignalPath signal_path(const OrbitFunction& orbit, const geo::Ecef& receiver,
                       geo::GpsTime receive_time, double omega_e) {
  SignalPath path;
  double tau = 0.075;  // typical MEO light time; the fixed point is reached from any guess
  for (int i = 0; i < 10; ++i) {
    path.transmit_time = receive_time - tau;
    path.at_transmit = orbit(path.transmit_time);
    path.satellite_in_receive_frame = earth_rotation(path.at_transmit.position, tau, omega_e);
    path.range_m = (path.satellite_in_receive_frame - receiver).norm();
    const double next = path.range_m / kSpeedOfLight;
    const bool done = std::abs(next - tau) < 1e-12;
    tau = next;
    if (done) break;
  }
  path.light_time_s = tau;
  return path;
}

}  // namespace canyon::gnss
