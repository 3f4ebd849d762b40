// Receiver profiles, the C/N0 model, the chi-square threshold and RAIM, against exact values:
// the profile file as written, the model's closed form, tabulated chi-square quantiles, and a
// constructed geometry where one satellite carries a known bias.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "canyon/receiver/linear_fixer.hpp"
#include "canyon/receiver/raim.hpp"
#include "canyon/receiver/receiver_profile.hpp"

using namespace canyon;
using namespace canyon::receiver;

TEST(ReceiverProfiles, BuiltInSetAsWrittenInTheDataFile) {
  const auto& all = builtin_profiles();
  ASSERT_EQ(all.size(), 3u);
  const auto& paper = find_profile(all, "paper");
  EXPECT_EQ(paper.correlator.correlator, Correlator::Strobe);
  EXPECT_DOUBLE_EQ(paper.correlator.spacing_chips, 0.2);
  EXPECT_DOUBLE_EQ(paper.correlator.attenuation_db, 6);
  EXPECT_EQ(paper.signals, SignalTreatment::UseAll);
  EXPECT_DOUBLE_EQ(paper.error_floor_m, 0);
  const auto& ublox = find_profile(all, "ublox-m8t");
  EXPECT_EQ(ublox.signals, SignalTreatment::Raim);
  EXPECT_DOUBLE_EQ(ublox.error_floor_m, 2.5);
  EXPECT_DOUBLE_EQ(ublox.mask_deg, 5);
  const auto& phone = find_profile(all, "smartphone");
  EXPECT_EQ(phone.signals, SignalTreatment::Cn0Mask);
  EXPECT_DOUBLE_EQ(phone.cn0.mask_dbhz, 28);
  EXPECT_DOUBLE_EQ(phone.correlator.bandwidth_mhz, 2);
  try {
    find_profile(all, "nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: paper, smartphone, ublox-m8t"), std::string::npos)
        << e.what();
  }
}

TEST(ReceiverProfiles, BadFilesNameTheLineProfileAndKey) {
  const auto message = [](const std::string& text) {
    try {
      read_profiles(text, "p.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[a]\ncorrelator = \"el\"\nspacing = 0.1\n"),
            "p.toml:3: profile 'a': spacing: unknown key");
  EXPECT_EQ(message("[a]\nsignals = \"all\"\n"),
            "p.toml:2: profile 'a': signals: unknown signal treatment 'all' (expected use_all, cn0 "
            "or raim)");
  EXPECT_NE(message("[a]\nmask_deg = 95\n").find("p.toml:2: profile 'a': mask_deg: must be in"),
            std::string::npos);
  EXPECT_NE(message("[a\n").find("p.toml:1:"), std::string::npos);
}

TEST(ReceiverProfiles, Cn0ModelClosedForm) {
  Cn0Model m{40, 10, 25};
  // Zenith at the reference range: the zenith value.
  EXPECT_NEAR(signal_cn0_dbhz(m, M_PI / 2, 20.2e6, false, 6), 40, 1e-12);
  // 30 deg: pattern loss 10 (1 - 0.5) = 5 dB; twice the range: 6.02 dB; NLOS: 6 dB more.
  EXPECT_NEAR(signal_cn0_dbhz(m, M_PI / 6, 40.4e6, false, 6), 40 - 5 - 20 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(signal_cn0_dbhz(m, M_PI / 6, 40.4e6, true, 6), 40 - 5 - 20 * std::log10(2.0) - 6,
              1e-9);
  EXPECT_DOUBLE_EQ(with_error_floor(3, 4), 5);
  EXPECT_DOUBLE_EQ(with_error_floor(7, 0), 7);
}

TEST(ReceiverProfiles, ChiSquareThresholdMatchesTables) {
  // Upper 0.1 % points of chi-square (standard tables).
  const std::pair<int, double> table[] = {{1, 10.828}, {2, 13.816},  {3, 16.266},  {4, 18.467},
                                          {5, 20.515}, {10, 29.588}, {20, 45.315}, {30, 59.703}};
  // Tables give 3 decimals.
  for (const auto& [dof, x] : table) EXPECT_NEAR(chi2_threshold(1e-3, dof), x, 6e-4) << dof;
  EXPECT_NEAR(chi2_threshold(0.05, 1), 3.841, 6e-4);
  EXPECT_NEAR(chi2_threshold(0.05, 10), 18.307, 6e-4);
}

namespace {

// `n` satellites spread in azimuth at elevations alternating 20/60 deg, one constellation.
LinearFixer fixer(int n) {
  std::vector<Eigen::Vector3d> los;
  std::vector<int> sys;
  for (int i = 0; i < n; ++i) {
    const double az = 2 * M_PI * i / n, el = (i % 2 ? 60 : 20) * M_PI / 180;
    los.emplace_back(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    sys.push_back(0);
  }
  return LinearFixer(los, sys, ClockMode::Estimated);
}

}  // namespace

TEST(Raim, ExcludesTheBiasedSatelliteAndOnlyIt) {
  const LinearFixer f = fixer(9);
  std::vector<double> w(9, 1.0), e(9, 0.0);
  e[3] = 80;  // an NLOS signal's extra path
  std::vector<std::uint8_t> all(9, 1);
  const LinearFix plain = f.solve(all.data(), w.data(), e.data());
  ASSERT_TRUE(plain.ok);
  EXPECT_GT(plain.error_3d_m, 10);  // use_all: the bias moves the fix
  std::vector<std::uint8_t> used(9, 1);
  const RaimFix r = raim_fix(f, used.data(), w.data(), e.data(), {3.0, 1e-3});
  ASSERT_TRUE(r.fix.ok);
  EXPECT_EQ(r.excluded, 1);
  EXPECT_EQ(used[3], 0);
  EXPECT_NEAR(r.fix.error_3d_m, 0, 1e-9);  // the others are exact
  EXPECT_FALSE(r.alarm);
}

TEST(Raim, KeepsHealthySignalsAndRaisesAnAlarmWithoutRedundancy) {
  const LinearFixer f = fixer(9);
  std::vector<double> w(9, 1.0), e(9);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1.0);  // well inside sigma = 3 m
  for (auto& x : e) x = noise(rng);
  std::vector<std::uint8_t> used(9, 1);
  EXPECT_EQ(raim_fix(f, used.data(), w.data(), e.data(), {3.0, 1e-3}).excluded, 0);
  // 5 satellites, 4 unknowns: one redundant measurement detects the bias but cannot name it.
  std::vector<Eigen::Vector3d> los;
  const double az[5] = {10, 95, 170, 230, 300}, el[5] = {15, 35, 50, 25, 70};
  for (int i = 0; i < 5; ++i) {
    const double a = az[i] * M_PI / 180, elev = el[i] * M_PI / 180;
    los.emplace_back(std::cos(elev) * std::sin(a), std::cos(elev) * std::cos(a), std::sin(elev));
  }
  const LinearFixer f5(los, std::vector<int>(5, 0), ClockMode::Estimated);
  std::vector<double> w5(5, 1.0), e5(5, 0.0);
  e5[2] = 500;
  std::vector<std::uint8_t> used5(5, 1);
  const RaimFix r = raim_fix(f5, used5.data(), w5.data(), e5.data(), {3.0, 1e-3});
  EXPECT_TRUE(r.alarm);
  EXPECT_EQ(r.excluded, 0);
}
