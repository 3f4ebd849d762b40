// The residual chain of `canyon validate --obs` on a synthetic recording: pseudoranges made
// from canyon's own broadcast orbits (the shared HKSC navigation of 2020-06-03) at a known
// antenna, with a known receiver clock, the broadcast group delays, Saastamoinen's troposphere,
// the Klobuchar ionosphere scaled per carrier, and injected errors, written as RINEX 3.04 with
// 3 decimals. Read back, the chain must return the injected errors to a millimetre (the
// writing rounds each pseudorange by up to 0.5 mm, and the iono-free combination amplifies
// that by ~3) and the clock to a millimetre: every sign, the light time at the clock-shifted
// reception instant, the Earth rotation and each group delay enter with their own magnitude
// (a sign error in any of them is metres: TGD ~ 1-5 m, the clock shift ~ 0.2 m of range rate).
#include "obs_residuals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "canyon/geo/local_frame.hpp"
#include "canyon/gnss/atmosphere.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_obs.hpp"
#include "canyon/gnss/signal_geometry.hpp"
#include "obs_summary.hpp"
#include "rinex_text.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

struct Injected {
  std::map<std::string, double> error_m;  // per satellite, at every epoch
};

}  // namespace

TEST(ObsResiduals, SyntheticRecordingGivesBackTheInjectedErrors) {
  const std::string dir = "validation/hongkong_tst_2020/";
  NavigationSet nav;
  const geo::GpsTime t0 = geo::parse_iso8601("2020-06-03T03:10:00 GPST");
  for (const char* f : {"hksc155c.20n", "hksc155d.20n", "hksc155c.20b", "hksc155d.20b"})
    load_nav_file(nav, test::shared(dir + f), t0);
  nav.finalize();
  ASSERT_TRUE(nav.gps_klobuchar());
  const KlobucharCoefficients klob = *nav.gps_klobuchar();
  const geo::Geodetic truth_geo = geo::Geodetic::from_degrees(22.2999154, 114.1777075, 4.9);
  const geo::Ecef truth = geo::to_ecef(truth_geo);
  const geo::EnuFrame frame(truth_geo);
  const double clock_s = 2.5e-4;  // 75 km: the reception instant is 0.25 ms before the tag
  const double c = kSpeedOfLight;

  std::string text =
      test::rinex_header_line("     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE");
  text += test::rinex_header_line("G    4 C1C S1C C2L S2L", "SYS / # / OBS TYPES");
  text += test::rinex_header_line("C    2 C2I S2I", "SYS / # / OBS TYPES");
  text += test::rinex_header_line("  2020     6     3     3    10    0.0000000     GPS",
                                  "TIME OF FIRST OBS");
  text += test::rinex_header_line("", "END OF HEADER");
  Injected inj;
  int count = 0;
  for (int k = 0; k < 3; ++k) {
    const geo::GpsTime tag = t0 + 30.0 * k;
    std::vector<std::string> lines;
    for (const auto& sat : nav.satellites()) {
      if (sat.system != System::GPS && sat.system != System::BeiDou) continue;
      const auto sel = nav.select(sat, tag);
      if (!sel) continue;
      const SignalPath path = signal_path([&](geo::GpsTime t) { return sel->evaluate(t); }, truth,
                                          tag - clock_s, orbit_constants(sat.system).omega_e);
      const geo::AzEl look = geo::look_angles(frame, path.satellite_in_receive_frame);
      if (look.elevation_rad < 15 * geo::kDegToRad) continue;
      const auto& eph = std::get<KeplerEphemeris>(*sel->record);
      const std::string id = sat.to_string();
      if (!inj.error_m.count(id)) {  // 2 of every 5 satellites: an NLOS-like extra range
        const int n = static_cast<int>(inj.error_m.size());
        inj.error_m[id] = n % 5 == 1 ? 31.25 : n % 5 == 3 ? 7.5 : 0.0;
      }
      const double tropo =
          tropospheric_delay_m(truth_geo.lat_rad, truth_geo.height_m, look.elevation_rad);
      const double iono_l1 = klobuchar_delay_m(klob, truth_geo.lat_rad, truth_geo.lon_rad,
                                               look.azimuth_rad, look.elevation_rad, tag - clock_s);
      const double base =
          path.range_m + c * clock_s - c * path.at_transmit.clock_s + tropo + inj.error_m[id];
      std::string line = id;
      if (sat.system == System::GPS) {
        const double g2 = (kFreqL1 / kFreqL2) * (kFreqL1 / kFreqL2);
        line += test::rinex_obs_field(base + c * eph.tgd + iono_l1) + test::rinex_obs_field(45);
        line += test::rinex_obs_field(base + c * g2 * eph.tgd + g2 * iono_l1) +
                test::rinex_obs_field(40);
      } else {
        const double s = (kFreqL1 / kFreqB1I) * (kFreqL1 / kFreqB1I);
        line += test::rinex_obs_field(base + c * eph.tgd + s * iono_l1) + test::rinex_obs_field(44);
      }
      lines.push_back(line);
    }
    char head[64];
    std::snprintf(head, sizeof head, "> 2020 06 03 03 %02d %10.7f  0%3zu\n", 10 + k / 2,
                  (30.0 * k) - 60.0 * (k / 2), lines.size());
    text += head;
    for (const auto& l : lines) text += l + "\n";
    count += static_cast<int>(lines.size());
  }
  ASSERT_GT(count, 30);
  test::ScratchDir scratch;
  const std::string path = scratch.write("synthetic.obs", text);
  RinexObsReader reader(path);
  receiver::ReceiverSettings rs;
  rs.mask_deg = 15;
  const validate::ResidualOptions options;
  ObsEpoch e;
  int checked = 0, dual = 0, broadcast = 0;
  while (reader.next(e)) {
    const validate::EpochResiduals r =
        validate::epoch_residuals(e, reader.header(), truth, nav, rs, options);
    ASSERT_EQ(r.clock_m.count('G'), 1u);
    ASSERT_EQ(r.clock_m.count('C'), 1u);
    EXPECT_NEAR(r.clock_m.at('G'), c * clock_s, 2.1e-3);  // one signal's iono-free rounding
    EXPECT_NEAR(r.clock_m.at('C'), c * clock_s, 0.5e-3);
    for (const auto& s : r.signals) {
      if (s.el_deg < 15.5) continue;  // the writer's cut used the elevation at the true instant
      ASSERT_TRUE(s.tracked) << s.sat.to_string();
      // Rounding to 0.5 mm per pseudorange; the clock is one signal's value, so a residual
      // carries two signals' rounding: 1 mm single-frequency, and through the iono-free
      // coefficients 2.546 and 1.546, 2 x 0.5 x (2.546 + 1.546) = 4.1 mm.
      const double tol = s.iono == validate::IonoSource::DualFrequency ? 4.1e-3 : 1.0e-3;
      EXPECT_NEAR(s.residual_m, inj.error_m.at(s.sat.to_string()), tol) << s.sat.to_string();
      (s.iono == validate::IonoSource::DualFrequency ? dual : broadcast) += 1;
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_GT(dual, 10);       // GPS: L1 + L2C, iono-free
  EXPECT_GT(broadcast, 10);  // BeiDou B1I only: Klobuchar at B1I
}

// The Mann-Whitney AUC against its definition on a small case: pairs (3 > 1, 3 > 2, 2 = 2).
TEST(ObsResiduals, CodeComponentsOfRinexAttributes) {
  using gnss::System;
  // RINEX 3.05 Table 4-5 ff.: the attribute letter names the component a code measures.
  EXPECT_EQ(validate::code_component(System::Galileo, "C1C"), validate::CodeComponent::Pilot);
  EXPECT_EQ(validate::code_component(System::Galileo, "S1B"), validate::CodeComponent::Data);
  EXPECT_EQ(validate::code_component(System::Galileo, "C1X"), validate::CodeComponent::Both);
  EXPECT_EQ(validate::code_component(System::Galileo, "C7Q"), validate::CodeComponent::Pilot);
  EXPECT_EQ(validate::code_component(System::Galileo, "C5I"), validate::CodeComponent::Data);
  EXPECT_EQ(validate::code_component(System::GPS, "C1C"), validate::CodeComponent::Single);  // C/A
  EXPECT_EQ(validate::code_component(System::GPS, "C1L"), validate::CodeComponent::Pilot);   // L1C pilot
  EXPECT_EQ(validate::code_component(System::GPS, "C5X"), validate::CodeComponent::Both);
  EXPECT_EQ(validate::code_component(System::QZSS, "C5Q"), validate::CodeComponent::Pilot);
  EXPECT_EQ(validate::code_component(System::GLONASS, "C1C"), validate::CodeComponent::Single);
  EXPECT_EQ(validate::code_component(System::BeiDou, "C2I"), validate::CodeComponent::Single);  // B1I
  EXPECT_EQ(validate::code_component(System::BeiDou, "C1P"), validate::CodeComponent::Pilot);   // B1C
  EXPECT_EQ(validate::code_component(System::BeiDou, "C7Z"), validate::CodeComponent::Both);
  EXPECT_EQ(validate::code_component(System::Galileo, "C1"), validate::CodeComponent::Single);  // not a 3.x code
}

TEST(ObsSummary, AucCountsPairsAndHalfTies) {
  EXPECT_DOUBLE_EQ(validate::auc({3, 2}, {1, 2}), (1 + 1 + 1 + 0.5) / 4.0);
  EXPECT_DOUBLE_EQ(validate::auc({5, 6}, {1, 2, 3}), 1.0);
  EXPECT_TRUE(std::isnan(validate::auc({}, {1})));
}

// Visibility: a confusion table and its balanced accuracy from hand-counted rows.
TEST(ObsSummary, VisibilityBalancedAccuracy) {
  std::vector<validate::SatelliteRow> rows;
  using raytrace::SignalClass;
  const auto add = [&](SignalClass cls, bool tracked, int n) {
    for (int k = 0; k < n; ++k) {
      validate::SatelliteRow r;
      r.cls = cls;
      r.tracked = tracked;
      r.cn0_dbhz = tracked ? (cls == SignalClass::LOS ? 45 : 25) : NAN;
      rows.push_back(r);
    }
  };
  add(SignalClass::LOS, true, 6), add(SignalClass::NLOS, false, 2);
  add(SignalClass::BLOCKED, false, 3), add(SignalClass::BLOCKED, true, 1);
  add(SignalClass::NLOS, true, 2);
  const auto s = validate::obs_summary(rows, {}, 10)["satellites"]["all"];
  EXPECT_EQ(s["visibility"]["pred_path_tracked"], 8);
  EXPECT_EQ(s["visibility"]["pred_path_not_tracked"], 2);
  EXPECT_EQ(s["visibility"]["pred_blocked_tracked"], 1);
  EXPECT_EQ(s["visibility"]["pred_blocked_not_tracked"], 3);
  // Of the 9 tracked signals 8 have a predicted path; of the 5 untracked 3 are predicted blocked.
  EXPECT_DOUBLE_EQ(s["visibility"]["true_positive_rate"].get<double>(), 8.0 / 9.0);
  EXPECT_DOUBLE_EQ(s["visibility"]["true_negative_rate"].get<double>(), 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s["visibility"]["balanced_accuracy"].get<double>(), 0.5 * (8.0 / 9 + 3.0 / 5));
  EXPECT_DOUBLE_EQ(s["cn0_auc_los_vs_nlos"].get<double>(), 1.0);
  EXPECT_EQ(s["classes"]["nlos"]["tracked"], 2);
}

// A blocked or NLOS ray whose diffracted path the model tracks is its own class and counts as a
// predicted path; without it a blocked ray is blocked and an NLOS ray NLOS.
TEST(ObsSummary, DiffractedRowsArePredictedPaths) {
  using raytrace::SignalClass;
  validate::SatelliteRow blocked, over_roof, nlos, nlos_over_roof;
  blocked.cls = over_roof.cls = SignalClass::BLOCKED;
  nlos.cls = nlos_over_roof.cls = SignalClass::NLOS;
  over_roof.diffracted = nlos_over_roof.diffracted = true;
  EXPECT_EQ(validate::predicted_class(blocked), validate::PredictedClass::BLOCKED);
  EXPECT_EQ(validate::predicted_class(over_roof), validate::PredictedClass::DIFFRACTED);
  EXPECT_EQ(validate::predicted_class(nlos), validate::PredictedClass::NLOS);
  EXPECT_EQ(validate::predicted_class(nlos_over_roof), validate::PredictedClass::DIFFRACTED);
  EXPECT_STREQ(validate::class_name(validate::PredictedClass::DIFFRACTED), "diffracted");
  over_roof.tracked = true;
  blocked.tracked = false;
  const auto s = validate::obs_summary({blocked, over_roof}, {}, 10)["satellites"]["all"];
  EXPECT_EQ(s["visibility"]["pred_path_tracked"], 1);
  EXPECT_EQ(s["visibility"]["pred_blocked_not_tracked"], 1);
  EXPECT_DOUBLE_EQ(s["visibility"]["balanced_accuracy"].get<double>(), 1.0);
  EXPECT_EQ(s["classes"]["diffracted"]["rows"], 1);
  EXPECT_EQ(s["classes"]["blocked"]["rows"], 1);
}
