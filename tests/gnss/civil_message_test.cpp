// The civil navigation messages (RINEX 4 GPS/QZSS CNAV and CNV2, BeiDou CNV1-3): their records
// land in the right fields, and their drifting semi-major axis and mean motion follow the
// closed form of a circular equatorial orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "canyon/gnss/orbit.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

// A circular (e = 0), equatorial (i = 0) orbit with no harmonic corrections: the radius is
// exactly A(t) = A0 + ADOT tk and the ECEF longitude exactly
// M0 + (n0 + dn + dn_dot tk / 2) tk + omega - OMEGA_e (tk + toe_sow) (IS-GPS-200 Table 30-II
// with E = M, nu = M, and the node term of the legacy equations).
KeplerEphemeris circular_equatorial(double a_dot, double delta_n_dot) {
  KeplerEphemeris e;
  e.sat = SatelliteId{System::GPS, 3};
  e.toe_sow = 345600.0;
  e.toe = geo::GpsTime::from_week_seconds(2400, e.toe_sow);
  e.toc = e.toe;
  e.sqrt_a = std::sqrt(26'559'800.0);
  e.m0 = 0.3;
  e.delta_n = 4.5e-9;
  e.omega = 0.2;
  e.a_dot = a_dot;
  e.delta_n_dot = delta_n_dot;
  return e;
}

double wrap(double angle) {
  return std::remainder(angle, 2.0 * std::numbers::pi);
}

}  // namespace

// Tolerances: double-precision evaluation of a 26,560 km orbit keeps the radius to ~1e-8 m and
// the angle to ~1e-14 rad per term; 1e-6 m and 1e-12 rad (26 um along track) leave margin for
// the Kepler iteration's 1e-15 stop and the accumulated node angle (~25 rad).
TEST(CivilMessage, DriftingAxisAndMeanMotionFollowTheClosedForm) {
  const double a_dot = 3.25, delta_n_dot = -2.0e-13;
  const KeplerEphemeris e = circular_equatorial(a_dot, delta_n_dot);
  const OrbitConstants k = orbit_constants(System::GPS);
  const double a0 = e.sqrt_a * e.sqrt_a;
  for (double tk : {-5400.0, -1800.0, 0.0, 600.0, 3600.0, 5400.0}) {
    const SatelliteState s = evaluate(e, e.toe + tk);
    EXPECT_NEAR(s.position.norm(), a0 + a_dot * tk, 1e-6) << "tk " << tk;
    EXPECT_NEAR(s.position.z(), 0.0, 1e-6);
    const double n = std::sqrt(k.mu / (a0 * a0 * a0)) + e.delta_n + 0.5 * delta_n_dot * tk;
    const double expected = e.m0 + n * tk + e.omega - k.omega_e * (tk + e.toe_sow);
    EXPECT_NEAR(wrap(std::atan2(s.position.y(), s.position.x()) - expected), 0.0, 1e-12)
        << "tk " << tk;
  }
  // The terms matter: 1.5 h after toe, ADOT alone moves the satellite 17.6 km outwards and the
  // mean-motion drift 0.5 * 2e-13 * 5400^2 rad = 2.9e-6 rad (77 m) along track.
  const KeplerEphemeris legacy = circular_equatorial(0.0, 0.0);
  const double gap =
      (evaluate(e, e.toe + 5400.0).position - evaluate(legacy, e.toe + 5400.0).position).norm();
  EXPECT_GT(gap, 17'000.0);
}

// One record of each civil layout, written from the RINEX 4.00 tables, lands in its fields.
TEST(CivilMessage, RinexFourRecordsLandInTheirFields) {
  const test::ScratchDir dir;
  auto line = [](double a, double b, double c, double d) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "    %19.12e%19.12e%19.12e%19.12e", a, b, c, d);
    return std::string(buf) + "\n";
  };
  std::string text =
      "     4.00           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE\n"
      "                                                            END OF HEADER\n";
  // GPS CNAV, toc 2026-04-27 12:00:00 GPST (Monday: 129600 s of week).
  text += "> EPH G05 CNAV\n";
  text += "G05 2026 04 27 12 00 00 1.000000000000e-04 2.000000000000e-12 0.000000000000e+00\n";
  text += line(1.5, 20.0, 4.0e-9, 0.5);      // ADOT, Crs, Delta n0, M0
  text += line(1e-6, 0.01, 2e-6, 5153.6);    // Cuc, e, Cus, sqrt(A)
  text += line(125000.0, 1e-7, 1.0, -1e-7);  // t_op, Cic, OMEGA0, Cis
  text += line(0.96, 200.0, 0.7, -8e-9);     // i0, Crc, omega, OMEGA DOT
  text += line(1e-10, 3e-14, 0.0, 0.0);      // IDOT, Delta n0 dot, URAI_NED0, URAI_NED1
  text += line(0.0, 0.0, -1.1e-8, 0.0);      // URAI_ED, health, TGD, URAI_NED2
  text += line(0.0, 0.0, 0.0, 0.0);          // ISC_L1CA, ISC_L2C, ISC_L5I5, ISC_L5Q5
  text += "     1.260000000000e+05 2.400000000000e+03\n";  // t_tm, WN_op
  // BeiDou CNV3 of a MEO, toc 2026-04-27 12:00:00 BDT; toe 129600 s of the BDT week.
  text += "> EPH C25 CNV3\n";
  text += "C25 2026 04 27 12 00 00 1.000000000000e-04 0.000000000000e+00 0.000000000000e+00\n";
  text += line(-0.5, 20.0, 4.0e-9, 0.5);
  text += line(1e-6, 0.001, 2e-6, 5282.6);
  text += line(129600.0, 1e-7, 1.0, -1e-7);  // toe, Cic, OMEGA0, Cis
  text += line(0.96, 200.0, 0.7, -8e-9);
  text += line(1e-10, -1e-14, 3.0, 129000.0);  // IDOT, Delta n0 dot, SatType, t_op
  text += line(0.0, 0.0, 0.0, 0.0);            // SISAI_oe, SISAI_ocb, SISAI_oc1, SISAI_oc2
  text += line(0.0, 1.0, 0.0, 2.0e-9);         // SISMAI, health, B2b integrity flags, TGD_B2bI
  text += "     1.290000000000e+05\n";         // t_tm
  const RinexNavFile f = read_rinex_nav(dir.write("civil.rnx", text));
  ASSERT_EQ(f.records.size(), 2u);
  EXPECT_EQ(f.used.at("EPH G CNAV"), 1);
  EXPECT_EQ(f.used.at("EPH C CNV3"), 1);

  const auto& g = std::get<KeplerEphemeris>(f.records[0]);
  EXPECT_DOUBLE_EQ(g.a_dot, 1.5);
  EXPECT_DOUBLE_EQ(g.delta_n, 4.0e-9);
  EXPECT_DOUBLE_EQ(g.delta_n_dot, 3e-14);
  EXPECT_DOUBLE_EQ(g.sqrt_a, 5153.6);
  EXPECT_EQ(g.toe, g.toc);  // CNAV: one reference time per data set; t_op is not toe
  EXPECT_DOUBLE_EQ(g.toe_sow, 129600.0);
  EXPECT_DOUBLE_EQ(g.tgd, -1.1e-8);
  EXPECT_TRUE(g.healthy);
  EXPECT_DOUBLE_EQ(g.validity_s, 5400.0);

  const auto& c = std::get<KeplerEphemeris>(f.records[1]);
  EXPECT_DOUBLE_EQ(c.a_dot, -0.5);
  EXPECT_DOUBLE_EQ(c.delta_n_dot, -1e-14);
  EXPECT_DOUBLE_EQ(c.toe_sow, 129600.0);
  EXPECT_DOUBLE_EQ(c.toe - c.toc, 0.0);  // toe and toc both 12:00 BDT
  EXPECT_EQ(c.health, 1);
  EXPECT_FALSE(c.healthy);
  EXPECT_DOUBLE_EQ(c.tgd, 2.0e-9);

  // Bad values name the file and the line of the field.
  std::string bad = text;
  bad.replace(bad.find(" 1.500000000000e+00"), 19, " 9.500000000000e+00");
  try {
    read_rinex_nav(dir.write("bad.rnx", bad));
    ADD_FAILURE() << "ADOT 9.5 m/s accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.rnx:5: record for G05: ADOT"), std::string::npos)
        << e.what();
  }
}
