#include "canyon/gnss/signal_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

// Light time is a fixed point (range = c * tau), and the Earth-rotation correction equals the
// analytic Sagnac term w_e / c * (x_s y_r - y_s x_r) to first order (residual ~ (w tau)^2 r).
TEST(SignalGeometry, LightTimeAndSagnac) {
  NavigationSet nav;
  const auto t = geo::parse_iso8601("2026-04-27T12:00:00Z");
  load_nav_file(nav, test::shared("gnss/brdc1170.26n"), t);
  nav.finalize();
  const geo::Ecef rx = geo::to_ecef(geo::Geodetic::from_degrees(40.7736, -73.9566, 30));
  const geo::EnuFrame frame(geo::Geodetic::from_degrees(40.7736, -73.9566, 30));
  int checked = 0;
  for (const auto& sat : nav.satellites()) {
    const auto chosen = nav.select(sat, t);
    if (!chosen) continue;
    const Ephemeris& rec = *chosen->record;
    const OrbitFunction orbit = [&rec](geo::GpsTime x) { return evaluate(rec, x); };
    const SignalPath p = signal_path(orbit, rx, t);
    if (geo::look_angles(frame, p.satellite_in_receive_frame).elevation_rad < 0) continue;
    // Above the horizon a GPS signal travels 20,200 km (zenith) to ~26,400 km (horizon, apogee).
    EXPECT_NEAR(p.range_m, kSpeedOfLight * p.light_time_s, 1e-4);
    EXPECT_GT(p.light_time_s, 0.064);
    EXPECT_LT(p.light_time_s, 0.090);
    const geo::Ecef s = p.at_transmit.position;
    const double no_rotation = (s - rx).norm();
    const double sagnac = 7.2921151467e-5 / kSpeedOfLight * (s.x() * rx.y() - s.y() * rx.x());
    EXPECT_NEAR(p.range_m - no_rotation, sagnac, 2e-3);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

// A satellite listed by compute_sky with an observer is above the mask, and its elevation agrees
// with the plain look angle to the un-corrected position within the light-time motion (< 0.01 deg).
TEST(SignalGeometry, SkyHonoursMaskAndLightTime) {
  NavigationSet nav;
  const auto t = geo::parse_iso8601("2026-04-27T12:00:00Z");
  load_nav_file(nav, test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"), t);
  nav.finalize();
  SkyQuery q;
  q.time = t;
  q.observer = geo::Geodetic::from_degrees(22.31, 114.22, 10);
  q.mask_deg = 10;
  const Sky sky = compute_sky(nav, q);
  ASSERT_GT(sky.satellites.size(), 20u);
  const geo::EnuFrame frame(*q.observer);
  for (const auto& s : sky.satellites) {
    ASSERT_TRUE(s.look);
    EXPECT_GE(s.look->elevation_rad * geo::kRadToDeg, 10.0);
    const auto plain = geo::look_angles(frame, s.state.position);
    EXPECT_NEAR(plain.elevation_rad, s.look->elevation_rad, 0.01 * geo::kDegToRad)
        << s.sat.to_string();
  }
  // Without an observer every satellite with a usable orbit is listed.
  SkyQuery all;
  all.time = t;
  EXPECT_GT(compute_sky(nav, all).satellites.size(), sky.satellites.size());
}
