#pragma once
// Broadcast and standard models of the signal delays a single-frequency receiver corrects:
//   - ionosphere: the Klobuchar model with the GPS broadcast coefficients (IS-GPS-200,
//     20.3.3.5.2.5), the group delay on L1 scaled to other carriers by (f_L1 / f)^2;
//   - troposphere: Saastamoinen's zenith delays (hydrostatic and wet, J. Saastamoinen 1972) in
//     a standard atmosphere (1013.25 hPa, 15 C at sea level, 6.5 K/km lapse, 70 % relative
//     humidity: the defaults of common single-frequency processing) mapped to the elevation by
//     the mapping function of RTCA DO-229 (1.001 / sqrt(0.002001 + sin^2 el)).
// Pure functions: thread-safe.

#include <array>
#include <optional>

#include "canyon/geo/time.hpp"

namespace canyon::gnss {

struct KlobucharCoefficients {
  std::array<double, 4> alpha{};  // [s, s/semicircle, s/semicircle^2, s/semicircle^3]
  std::array<double, 4> beta{};   // [s, s/semicircle, ...]
};

// L1 group delay [m] at a receiver at (lat, lon) [rad] towards (azimuth, elevation) [rad] at
// GPS time t.
double klobuchar_delay_m(const KlobucharCoefficients& k, double lat_rad, double lon_rad,
                         double azimuth_rad, double elevation_rad, geo::GpsTime t);

// Slant tropospheric delay [m] at ellipsoidal/orthometric height `height_m` (the difference is
// a few cm of delay) and latitude `lat_rad`, towards `elevation_rad`.
double tropospheric_delay_m(double lat_rad, double height_m, double elevation_rad);

// Carrier frequencies [Hz] used for the iono-free combination and the iono scaling.
inline constexpr double kFreqL1 = 1575.42e6, kFreqL2 = 1227.60e6, kFreqL5 = 1176.45e6;
inline constexpr double kFreqE5b = 1207.14e6, kFreqB1I = 1561.098e6, kFreqB2I = 1207.14e6;
inline constexpr double kFreqB3I = 1268.52e6, kFreqE6 = 1278.75e6;
// GLONASS FDMA: channel k.
double glonass_g1_hz(int k);
double glonass_g2_hz(int k);

}  // namespace canyon::gnss
