#include "canyon/gnss/atmosphere.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/gnss/orbit.hpp"

namespace canyon::gnss {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double klobuchar_delay_m(const KlobucharCoefficients& k, double lat_rad, double lon_rad,
                         double azimuth_rad, double elevation_rad, geo::GpsTime t) {
  // IS-GPS-200 works in semicircles.
  const double phi_u = lat_rad / kPi, lambda_u = lon_rad / kPi;
  const double e = elevation_rad / kPi;
  const double psi = 0.0137 / (e + 0.11) - 0.022;  // Earth-centred angle to the pierce point
  const double phi_i = std::clamp(phi_u + psi * std::cos(azimuth_rad), -0.416, 0.416);
  const double lambda_i = lambda_u + psi * std::sin(azimuth_rad) / std::cos(phi_i * kPi);
  const double phi_m = phi_i + 0.064 * std::cos((lambda_i - 1.617) * kPi);  // geomagnetic
  double local = 4.32e4 * lambda_i + t.seconds_of_week();
  local = std::fmod(local, 86400.0);
  if (local < 0) local += 86400.0;
  const double f = 1.0 + 16.0 * std::pow(0.53 - e, 3);  // obliquity
  double amp = 0, per = 0, pm = 1;
  for (int n = 0; n < 4; ++n, pm *= phi_m) {
    amp += k.alpha[n] * pm;
    per += k.beta[n] * pm;
  }
  amp = std::max(amp, 0.0);
  per = std::max(per, 72000.0);
  const double x = 2 * kPi * (local - 50400.0) / per;
  const double night = 5.0e-9;
  const double delay_s =
      std::abs(x) < 1.57 ? f * (night + amp * (1 - x * x / 2 + x * x * x * x / 24)) : f * night;
  return delay_s * kSpeedOfLight;
}

double tropospheric_delay_m(double lat_rad, double height_m, double elevation_rad) {
  const double h = std::clamp(height_m, -500.0, 9000.0);
  const double pressure = 1013.25 * std::pow(1 - 2.2557e-5 * h, 5.2568);  // hPa
  const double temperature = 288.15 - 6.5e-3 * h;                         // K
  const double humidity = 0.7;
  // Water vapour partial pressure [hPa] from the saturation pressure (Magnus form).
  const double tc = temperature - 273.15;
  const double e_w = humidity * 6.1078 * std::exp(17.27 * tc / (tc + 237.3));
  const double g = 1 - 0.00266 * std::cos(2 * lat_rad) - 0.00028 * h / 1000.0;
  const double zhd = 0.0022768 * pressure / g;
  const double zwd = 0.002277 * (1255.0 / temperature + 0.05) * e_w;
  const double s = std::sin(std::max(elevation_rad, 0.0));
  const double mapping = 1.001 / std::sqrt(0.002001 + s * s);
  return (zhd + zwd) * mapping;
}

double glonass_g1_hz(int k) {
  return 1602.0e6 + 0.5625e6 * k;
}
double glonass_g2_hz(int k) {
  return 1246.0e6 + 0.4375e6 * k;
}

}  // namespace canyon::gnss
