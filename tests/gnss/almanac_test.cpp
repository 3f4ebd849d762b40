// GPS almanacs: parsing, 10-bit week resolution, and physical orbits; a cross-check against
// broadcast ephemeris.
#include "canyon/gnss/almanac.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

constexpr double kMuGps = 3.986005e14;
constexpr double kOmegaE = 7.2921151467e-5;

// Orbit elements recomputed from the propagated ECEF state, independently of the almanac
// fields: inertial velocity v_i = v_ecef + w x r, inclination from the angular momentum,
// semi-major axis from vis-viva, period from Kepler's third law.
struct Physical {
  double radius_km, inclination_deg, period_h;
};
Physical physical(const SatelliteState& s) {
  const Eigen::Vector3d w(0, 0, kOmegaE);
  const Eigen::Vector3d v = s.velocity + w.cross(s.position);
  const Eigen::Vector3d h = s.position.cross(v);
  const double r = s.position.norm();
  const double a = 1.0 / (2.0 / r - v.squaredNorm() / kMuGps);
  return {r / 1e3, std::acos(h.z() / h.norm()) * geo::kRadToDeg,
          2 * geo::kPi * std::sqrt(a * a * a / kMuGps) / 3600.0};
}

void expect_physical(const std::vector<Almanac>& almanacs) {
  for (const auto& a : almanacs) {
    const KeplerEphemeris k = to_kepler(a);
    for (double dt = -86400; dt <= 86400; dt += 21600) {
      const Physical p = physical(evaluate(k, a.toa() + dt));
      // GPS: a = 26,560 km with e < 0.03 -> r within +-800 km; i = 55 +- 5 deg (old planes
      // drifted); period 11 h 58 min (half a sidereal day) +- 1 %.
      EXPECT_NEAR(p.radius_km, 26560, 800) << a.sat.to_string();
      EXPECT_NEAR(p.inclination_deg, 55, 5) << a.sat.to_string();
      EXPECT_NEAR(p.period_h, 11.967, 0.12) << a.sat.to_string();
    }
  }
}

}  // namespace

TEST(Almanac, YumaWeekRolloverAndContent) {
  const auto ref = geo::parse_iso8601("2021-10-18T00:00:00Z");
  const auto almanacs = read_yuma(test::shared("gnss/almanac.yuma.week0132.147456.txt"), ref);
  ASSERT_EQ(almanacs.size(), 31u);
  for (const auto& a : almanacs) {
    EXPECT_EQ(a.week10, 132);
    EXPECT_EQ(a.week, 2180);  // 132 + 2 * 1024
    EXPECT_DOUBLE_EQ(a.toa_sow, 147456.0);
  }
  const auto prn11 = std::find_if(almanacs.begin(), almanacs.end(),
                                  [](const Almanac& a) { return a.sat.prn == 11; });
  ASSERT_NE(prn11, almanacs.end());
  EXPECT_NE(prn11->health, 0);
  // A reference in 2001 resolves the same 10-bit week to 132 + 1024.
  EXPECT_EQ(read_yuma(test::shared("gnss/almanac.yuma.week0132.147456.txt"),
                      geo::parse_iso8601("2001-06-01T00:00:00Z"))
                .front()
                .week,
            1156);
  expect_physical(almanacs);
}

TEST(Almanac, SemWeekRolloverAndContent) {
  const std::string path = test::shared("gnss/almanac.sem.week0387.589824.txt");
  const auto almanacs = read_sem(path, geo::parse_iso8601("2007-01-01T00:00:00Z"));
  ASSERT_EQ(almanacs.size(), 30u);
  EXPECT_EQ(almanacs.front().week, 387 + 1024);
  EXPECT_EQ(read_sem(path, geo::parse_iso8601("2026-04-27T00:00:00Z")).front().week, 387 + 2048);
  EXPECT_DOUBLE_EQ(almanacs.front().toa_sow, 589824.0);
  // SEM angles are semicircles: PRN 1 inclination = (0.30 + 0.014946) semicircles = 56.69 deg.
  EXPECT_NEAR(almanacs.front().i0 * geo::kRadToDeg, (0.30 + 0.14945983886719E-01) * 180, 1e-9);
  expect_physical(almanacs);
}

TEST(Almanac, FormatDetectedFromContent) {
  EXPECT_EQ(detect_nav_format(test::shared("gnss/almanac.yuma.week0132.147456.txt")),
            NavFormat::Yuma);
  EXPECT_EQ(detect_nav_format(test::shared("gnss/almanac.sem.week0387.589824.txt")),
            NavFormat::Sem);
  EXPECT_EQ(detect_nav_format(test::shared("gnss/brdc1820.10n")), NavFormat::RinexNav);
  EXPECT_EQ(detect_nav_format(test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz")),
            NavFormat::RinexNav);
  EXPECT_EQ(detect_nav_format(test::shared("gnss/igs15904.sp3")), NavFormat::Sp3);
}

// Almanac vs broadcast. None of the shared almanacs (2007, 2021) has a broadcast file within
// months of its epoch, so the cross-check runs where the epoch allows it: an almanac built
// from each broadcast record of 2026-04-27 (the fields an almanac carries: no harmonic terms,
// no delta-n or IDOT) propagated across the day, against the full broadcast model. This
// isolates what the almanac model leaves out; the figures are printed and bounded.
TEST(Almanac, CrossCheckAgainstBroadcast) {
  const RinexNavFile nav = read_rinex_nav(test::shared("gnss/brdc1170.26n"));
  std::vector<double> at_toe, at_2h, at_12h;
  for (const auto& r : nav.records) {
    const auto& k = std::get<KeplerEphemeris>(r);
    if (!k.healthy || k.toe_sow != std::floor(k.toe_sow / 7200) * 7200) continue;
    Almanac a;
    a.sat = k.sat;
    a.week = k.toe.week();
    a.toa_sow = k.toe.seconds_of_week();
    a.e = k.e;
    a.i0 = k.i0;
    a.omega_dot = k.omega_dot;
    a.sqrt_a = k.sqrt_a;
    a.omega0 = k.omega0;
    a.omega = k.omega;
    a.m0 = k.m0;
    const KeplerEphemeris alm = to_kepler(a);
    auto diff = [&](double dt) {
      return (evaluate(alm, k.toe + dt).position - evaluate(k, k.toe + dt).position).norm();
    };
    at_toe.push_back(diff(0));
    at_2h.push_back(std::max(diff(-7200), diff(7200)));
    at_12h.push_back(std::max(diff(-43200), diff(43200)));
  }
  ASSERT_GT(at_toe.size(), 100u);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double m0 = median(at_toe), m2 = median(at_2h), m12 = median(at_12h);
  std::printf(
      "almanac-model vs broadcast (median over %zu records): %.2f km at toe, %.2f km "
      "at +-2 h, %.2f km at +-12 h\n",
      at_toe.size(), m0 / 1e3, m2 / 1e3, m12 / 1e3);
  // Harmonic terms are a few hundred metres (Crs/Crc ~ 100-300 m, Cus/Cuc ~ 1e-5 rad = 260 m);
  // delta-n over hours adds kilometres.
  EXPECT_GT(m0, 50.0);
  EXPECT_LT(m0, 2000.0);
  EXPECT_LT(m2, 10000.0);
  EXPECT_LT(m12, 100000.0);
  EXPECT_GT(m12, m0);
}
