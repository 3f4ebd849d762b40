// Receiver settings and profiles, the C/N0 model, the chi-square threshold and RAIM, against
// exact values: the profile file as written, one field table covering every setting (and the
// fingerprint over all of them), the model's closed form, tabulated chi-square quantiles, and a
// constructed geometry where one satellite carries a known bias.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "canyon/core/digest.hpp"
#include "canyon/core/error.hpp"
#include "canyon/receiver/linear_fixer.hpp"
#include "canyon/receiver/link_budget.hpp"
#include "canyon/receiver/raim.hpp"
#include "canyon/receiver/receiver_settings.hpp"

using namespace canyon;
using namespace canyon::receiver;

TEST(ReceiverProfiles, BuiltInSetAsWrittenInTheDataFile) {
  const auto& all = builtin_profiles();
  ASSERT_EQ(all.size(), 6u);
  // The F9P: L1-band signals of each system, no NavIC or SBAS ranging, every signal used, its
  // data sheet's -167 dBm tracking sensitivity against the M8T's -160 dBm.
  const auto& f9p = find_profile(all, "ublox-f9p").settings;
  EXPECT_TRUE(f9p.per_signal);
  EXPECT_FALSE(f9p.uses_system('I'));
  EXPECT_FALSE(f9p.uses_system('S'));
  // BeiDou: the MEO/IGSO satellites, not the GEOs (C01-C05, C59-C63).
  EXPECT_TRUE(f9p.uses_system('C'));
  EXPECT_FALSE(f9p.uses_satellite('C', 1) || f9p.uses_satellite('C', 5) ||
               f9p.uses_satellite('C', 59) || f9p.uses_satellite('C', 63));
  EXPECT_TRUE(f9p.uses_satellite('C', 6) && f9p.uses_satellite('C', 58));
  EXPECT_TRUE(f9p.uses_satellite('G', 1));
  EXPECT_TRUE(find_profile(all, "ublox-m8t").settings.uses_satellite('C', 1));
  EXPECT_EQ(f9p.signals, SignalTreatment::UseAll);
  EXPECT_DOUBLE_EQ(f9p.mask_deg, 10);
  EXPECT_DOUBLE_EQ(f9p.tracking_threshold_dbhz, 6.8);
  // Galileo E1 reported on its pilot (E1-C, RINEX 1C): the pilot's share of the power.
  EXPECT_EQ(f9p.cn0_component, Cn0Component::Pilot);
  EXPECT_EQ(find_profile(all, "ublox-m8t").settings.cn0_component, Cn0Component::Total);
  const auto& paper = find_profile(all, "paper").settings;
  EXPECT_EQ(paper.correlator, Correlator::Strobe);
  EXPECT_DOUBLE_EQ(paper.spacing_chips, 0.2);
  EXPECT_DOUBLE_EQ(paper.attenuation_db, 6);
  EXPECT_EQ(paper.signals, SignalTreatment::UseAll);
  EXPECT_DOUBLE_EQ(paper.error_floor_m, 0);
  const auto& ublox = find_profile(all, "ublox-m8t").settings;
  EXPECT_EQ(ublox.signals, SignalTreatment::Raim);
  EXPECT_DOUBLE_EQ(ublox.error_floor_m, 2.5);
  EXPECT_DOUBLE_EQ(ublox.mask_deg, 5);
  const auto& phone = find_profile(all, "smartphone").settings;
  EXPECT_EQ(phone.signals, SignalTreatment::Cn0Mask);
  EXPECT_DOUBLE_EQ(phone.cn0_mask_dbhz, 28);
  EXPECT_DOUBLE_EQ(phone.bandwidth_mhz, 2);
  // The physical profiles: each system on its own signal, link-budget C/N0, Fresnel walls.
  for (const char* name : {"ublox-m8t", "smartphone-l1l5", "survey-grade"}) {
    const auto& s = find_profile(all, name).settings;
    EXPECT_TRUE(s.per_signal) << name;
    EXPECT_EQ(s.cn0_model, Cn0Source::LinkBudget) << name;
    EXPECT_EQ(s.reflection_model, ReflectionModel::Fresnel) << name;
    EXPECT_GT(s.tracking_threshold_dbhz, 0) << name;
  }
  const auto& l1l5 = find_profile(all, "smartphone-l1l5").settings;
  EXPECT_TRUE(l1l5.dual_frequency);
  EXPECT_EQ(builtin_antennas()[static_cast<std::size_t>(l1l5.antenna)].name, "phone");
  EXPECT_FALSE(find_profile(all, "ublox-m8t").settings.dual_frequency);
  // Constellations as the receivers' specifications list them: the Pixel class and the M8 have
  // no NavIC, the phone no SBAS ranging; the paper's receiver uses every satellite in view.
  EXPECT_FALSE(l1l5.uses_system('I'));
  EXPECT_FALSE(l1l5.uses_system('S'));
  EXPECT_TRUE(l1l5.uses_system('J') && l1l5.uses_system('C') && l1l5.uses_system('R'));
  EXPECT_FALSE(find_profile(all, "ublox-m8t").settings.uses_system('I'));
  EXPECT_TRUE(find_profile(all, "ublox-m8t").settings.uses_system('S'));
  EXPECT_TRUE(paper.uses_system('I') && paper.uses_system('S'));
  // The paper profile is the defaults (what a job without a profile gets).
  Sha256 a, b;
  add_to_digest(a, paper);
  add_to_digest(b, ReceiverSettings{});
  EXPECT_EQ(a.hex(), b.hex());
  try {
    find_profile(all, "nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "known: paper, smartphone, smartphone-l1l5, survey-grade, ublox-f9p, ublox-m8t"),
              std::string::npos)
        << e.what();
  }
}

TEST(ReceiverProfiles, BadFilesNameTheLineProfileAndKey) {
  const auto message = [](const std::string& text) {
    try {
      read_profiles(text, "p.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[a]\ncorrelator = \"el\"\nspacing = 0.1\n")
                .rfind("p.toml:3: profile 'a': spacing: unknown key", 0),
            0u);
  EXPECT_EQ(message("[a]\nsignals = \"all\"\n"),
            "p.toml:2: profile 'a': signals: 'all': expected one of use_all, cn0, raim");
  EXPECT_EQ(message("[a]\nmask_deg = 95\n"),
            "p.toml:2: profile 'a': mask_deg: must be in [0, 89], not 95");
  EXPECT_EQ(message("[a]\nmask_deg = nan\n"),
            "p.toml:2: profile 'a': mask_deg: must be in [0, 89], not nan");
  EXPECT_EQ(message("[a]\nexclude_nlos = 1\n"),
            "p.toml:2: profile 'a': exclude_nlos: expected true or false");
  EXPECT_NE(message("[a\n").find("p.toml:1:"), std::string::npos);
}

namespace {
// Counts an aggregate's members: the largest N for which T{x1, ..., xN} compiles.
struct AnyValue {
  template <class T>
  operator T() const;
};
template <class T, class... A>
constexpr std::size_t member_count(A... a) {
  if constexpr (requires { T{a..., AnyValue{}}; })
    return member_count<T>(a..., AnyValue{});
  else
    return sizeof...(A);
}

std::string digest(const ReceiverSettings& s) {
  Sha256 d;
  add_to_digest(d, s);
  return d.hex();
}

// Another accepted value of the field than the one `s` has.
double other_value(const SettingField& f, const ReceiverSettings& s) {
  const double v = f.get(s);
  switch (f.kind) {
    case SettingField::Kind::Number:
      return v < f.hi ? std::min(f.hi, v + 0.5 * (f.hi - v)) : 0.5 * (f.lo + f.hi);
    case SettingField::Kind::Choice:
      return v + 1 < static_cast<double>(f.choices.size()) ? v + 1 : 0;
    case SettingField::Kind::Switch:
      return v != 0 ? 0 : 1;
  }
  return v;
}
}  // namespace

TEST(ReceiverSettings, OneFieldPerMemberAndEachChangesTheFingerprint) {
  // A member added to ReceiverSettings without a field fails here: the fingerprint (and every
  // parser) would not see it.
  EXPECT_EQ(member_count<ReceiverSettings>(), receiver_fields().size());
  std::set<std::string> keys, flags;
  const ReceiverSettings base;
  const std::string d0 = digest(base);
  for (const auto& f : receiver_fields()) {
    EXPECT_TRUE(keys.insert(f.key).second) << f.key;
    if (!f.flag.empty()) {
      EXPECT_TRUE(flags.insert(f.flag).second) << f.flag;
    }
    ReceiverSettings changed = base;
    f.set(changed, other_value(f, base));
    EXPECT_NE(f.get(changed), f.get(base)) << f.key;
    EXPECT_NE(digest(changed), d0) << f.key << " does not change the fingerprint";
    // Only this field changed: every other field reads as before.
    for (const auto& g : receiver_fields()) {
      if (g.key != f.key) {
        EXPECT_EQ(g.get(changed), g.get(base)) << f.key << " moved " << g.key;
      }
    }
  }
}

TEST(ReceiverSettings, EverySourceParsesAndChecksTheSameWay) {
  // The same value from TOML (a profile), from command-line text and as a setting value.
  for (const auto& f : receiver_fields()) {
    if (f.kind != SettingField::Kind::Number) continue;
    ReceiverSettings from_toml =
        read_profiles("[p]\n" + f.key + " = " + f.value_text(ReceiverSettings{}) + "\n", "p.toml")
            .front()
            .settings;
    ReceiverSettings from_text;
    apply_settings(from_text, {{f.key, f.value_text(ReceiverSettings{}), 0, true}}, "cli",
                   [](const std::string& k) { return k; });
    EXPECT_EQ(f.get(from_toml), f.get(from_text)) << f.key;
    // Just above the range: refused by both.
    const double above = f.hi + std::max(1.0, std::abs(f.hi));
    EXPECT_THROW(apply_settings(from_text, {{f.key, above, 0, false}}, "x",
                                [](const std::string& k) { return k; }),
                 InputError)
        << f.key;
    EXPECT_THROW(apply_settings(from_text, {{f.key, std::to_string(above), 0, true}}, "x",
                                [](const std::string& k) { return k; }),
                 InputError)
        << f.key;
  }
  // Overrides apply over the profile's values.
  const ReceiverSettings s = resolve_settings("ublox-m8t", nullptr, {{"mask_deg", 12.0, 3, false}},
                                              "job.toml", [](const std::string& k) { return k; });
  EXPECT_DOUBLE_EQ(s.mask_deg, 12);
  EXPECT_EQ(s.signals, SignalTreatment::Raim);
  EXPECT_THROW(
      resolve_settings("nope", nullptr, {}, "job.toml", [](const std::string& k) { return k; }),
      std::invalid_argument);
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

// double_reflection came after stores were made and the map refuses it: at its default it is
// not in the fingerprint (every older store's units stay reusable), set it is.
TEST(ReceiverSettings, FieldsAddedLaterLeaveOldFingerprintsAlone) {
  const ReceiverSettings base;
  Sha256 without;
  for (const auto& f : receiver_fields()) {
    if (f.key != "double_reflection") without.update_field(f.key).update_double(f.get(base));
  }
  EXPECT_EQ(digest(base), without.hex());
  ReceiverSettings on = base;
  on.double_reflection = true;
  EXPECT_NE(digest(on), digest(base));
}
