// The broadcast ionosphere and the standard troposphere against closed forms of their own
// definitions (IS-GPS-200 20.3.3.5.2.5; Saastamoinen 1972).
#include "canyon/gnss/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "canyon/gnss/orbit.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

// With alpha = beta = 0 the model is its night-time constant, 5 ns times the obliquity factor
// F = 1 + 16 (0.53 - E)^3 (E in semicircles): at the zenith F = 1.000432.
TEST(Klobuchar, NightConstantTimesObliquity) {
  const KlobucharCoefficients k{};
  const geo::GpsTime t = geo::GpsTime::from_week_seconds(2108, 270000);
  const double zenith = klobuchar_delay_m(k, 0.4, 2.0, 1.0, kPi / 2, t);
  EXPECT_NEAR(zenith, 5e-9 * (1 + 16 * std::pow(0.03, 3)) * kSpeedOfLight, 1e-9);
  const double e = 10.0 / 180.0;  // 10 degrees in semicircles
  const double low = klobuchar_delay_m(k, 0.4, 2.0, 1.0, 10 * kPi / 180, t);
  EXPECT_NEAR(low, 5e-9 * (1 + 16 * std::pow(0.53 - e, 3)) * kSpeedOfLight, 1e-9);
}

// A constant amplitude A: at 14:00 local time at the pierce point (x = 0) the delay is
// F (5 ns + A); six hours later |x| > 1.57 (period 72,000 s) and it is night again.
TEST(Klobuchar, PeakAtFourteenHoursLocalTime) {
  KlobucharCoefficients k{};
  k.alpha = {2e-8, 0, 0, 0};
  k.beta = {72000, 0, 0, 0};
  // At the zenith over (0, 0) with azimuth 0 the pierce point is at longitude 0: local = t.
  const geo::GpsTime noon = geo::GpsTime::from_week_seconds(2108, 86400 * 3 + 50400);
  const double f = 1 + 16 * std::pow(0.03, 3);
  EXPECT_NEAR(klobuchar_delay_m(k, 0, 0, 0, kPi / 2, noon), f * (5e-9 + 2e-8) * kSpeedOfLight,
              1e-6);
  EXPECT_NEAR(klobuchar_delay_m(k, 0, 0, 0, kPi / 2, noon + 6 * 3600.0), f * 5e-9 * kSpeedOfLight,
              1e-9);
}

// Saastamoinen at sea level, 45 deg latitude, standard atmosphere: hydrostatic 0.0022768 x
// 1013.25 hPa = 2.3070 m, wet 0.002277 (1255 / 288.15 + 0.05) e with e = 0.7 x 17.04 hPa
// (saturation at 15 C) = 0.1197 m; the mapping is 1.001 / sqrt(0.002001 + sin^2 el) (DO-229).
TEST(Troposphere, ZenithAndThirtyDegrees) {
  const double zenith = tropospheric_delay_m(kPi / 4, 0, kPi / 2);
  const double expected = (2.30700 + 0.1197) * 1.001 / std::sqrt(1.002001);
  EXPECT_NEAR(zenith, expected, 2e-3);  // the vapour pressure's Magnus constants: ~1 mm
  EXPECT_NEAR(tropospheric_delay_m(kPi / 4, 0, kPi / 6) / zenith,
              std::sqrt(1.002001) / std::sqrt(0.252001), 1e-9);
  // 1,000 m higher the hydrostatic delay falls by ~11 % (pressure 898.7 hPa).
  EXPECT_NEAR(tropospheric_delay_m(kPi / 4, 1000, kPi / 2) / zenith, 0.885, 0.01);
}
