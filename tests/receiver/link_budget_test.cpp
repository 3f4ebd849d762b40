// The link budget and the reflection model against closed forms: Fresnel coefficients at normal
// and grazing incidence, a perfect conductor, the Brewster angle; the noise density of a 290 K
// load; the orbit geometry; and what the per-cell prediction does with them (a reflection's
// loss, the tracking threshold, C/N0 weights).
#include "canyon/receiver/link_budget.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "canyon/predict/epoch_model.hpp"
#include "canyon/receiver/receiver_model.hpp"

using namespace canyon;
using namespace canyon::receiver;

namespace {

// One GPS satellite of a 26,560 km orbit at the given azimuth and elevation (degrees).
void add_gps_satellite(predict::EpochSatellites& sats, double az_deg, double el_deg) {
  const double r = 26559.7e3;
  const double az = az_deg * M_PI / 180, el = el_deg * M_PI / 180;
  sats.los_enu.emplace_back(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
  sats.systems.push_back('G');
  sats.prns.push_back(static_cast<int>(sats.prns.size()) + 1);
  sats.elevation_rad.push_back(el);
  sats.range_m.push_back(range_at_elevation(r, el));
}

// The link budget per signal with the phone antenna and Fresnel reflections.
ReceiverSettings phone_fresnel() {
  ReceiverSettings s;
  s.per_signal = true;
  s.cn0_model = Cn0Source::LinkBudget;
  s.antenna = 2;  // phone
  s.reflection_model = ReflectionModel::Fresnel;
  return s;
}

}  // namespace

TEST(LinkBudget, FresnelClosedForms) {
  // Lossless dielectric, eps = 4 (n = 2): normal incidence reflects (n-1)^2/(n+1)^2 = 1/9 of the
  // power, all of it converted to LHCP.
  const CircularReflection normal = circular_reflection({4.0, 0.0}, 1.0);
  EXPECT_NEAR(normal.co, 0.0, 1e-12);
  EXPECT_NEAR(normal.cross, 1.0 / 9.0, 1e-12);
  // Grazing: everything reflected, polarisation kept.
  const CircularReflection grazing = circular_reflection({4.0, 0.0}, 0.0);
  EXPECT_NEAR(grazing.co, 1.0, 1e-12);
  EXPECT_NEAR(grazing.cross, 0.0, 1e-12);
  // Brewster (tan of the grazing angle = 1/n): the parallel component vanishes, so co and
  // cross polar parts are equal, |G_h|^2 / 4 each, with G_h = (sin g - sqrt(eps - cos^2 g)) /
  // (sin g + sqrt(eps - cos^2 g)) = -(n^2 - 1)/(n^2 + 1) = -0.6.
  const double sin_b = 1.0 / std::sqrt(5.0);
  const CircularReflection b = circular_reflection({4.0, 0.0}, sin_b);
  EXPECT_NEAR(b.co, b.cross, 1e-12);
  EXPECT_NEAR(b.co, 0.36 / 4, 1e-12);
  // Metal (sigma = 1e7 S/m, |eps| ~ 1e8) keeps all the power but ~2 / (sqrt|eps| sin g) of the
  // parallel part: < 1e-3 for sin g >= 0.3; normal incidence flips it to LHCP.
  const auto metal = relative_permittivity(materials().back(), 1575.42);
  for (double s : {0.3, 0.7, 1.0}) {
    const CircularReflection m = circular_reflection(metal, s);
    EXPECT_NEAR(m.co + m.cross, 1.0, 1e-3) << s;
  }
  EXPECT_NEAR(circular_reflection(metal, 1.0).cross, 1.0, 1e-3);
  // Concrete at L1 (ITU-R P.2040-3: eps' = 5.24, sigma = 0.0462 f^0.7822): eps'' = 17.98 sigma / f.
  const auto eps = relative_permittivity(materials().front(), 1575.42);
  EXPECT_NEAR(eps.real(), 5.24, 1e-12);
  EXPECT_NEAR(eps.imag(), -17.98 * 0.0462 * std::pow(1.57542, 0.7822) / 1.57542, 1e-9);
}

TEST(LinkBudget, NoiseAndGeometry) {
  // k * 290 K = -203.98 dBW/Hz (-174 dBm/Hz).
  EXPECT_NEAR(noise_density_dbw_hz(290.0, 0.0), -203.98, 0.01);
  // A 3.01 dB noise figure doubles 290 K of antenna temperature.
  EXPECT_NEAR(noise_density_dbw_hz(290.0, 10 * std::log10(2.0)), -203.98 + 3.01, 0.01);
  // Zenith range is orbit radius minus the Earth's radius; range and radius invert each other.
  const double r = 26559.7e3;
  EXPECT_NEAR(range_at_elevation(r, M_PI / 2), r - 6371e3, 1e-6);
  for (double el_deg : {5.0, 30.0, 60.0}) {
    const double el = el_deg * M_PI / 180;
    EXPECT_NEAR(orbit_radius(range_at_elevation(r, el), el), r, 1e-3);
  }
}

TEST(LinkBudget, DirectCn0AtZenith) {
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.per_signal = true;
  s.antenna = 2;  // phone
  ASSERT_EQ(builtin_antennas()[2].name, "phone");
  const ReceiverModel rx(s);
  // GPS L1 C/A at zenith: -158.5 dBW at 5 deg (range 25,235 km on a 26,560 km orbit), so
  // +20 log10(25,235 / 20,189) = +1.94 dB at zenith; phone -4.5 dBic; N0 of 130 K + 170 K
  // (2 dB noise figure) = -203.83 dBW/Hz; 1.5 dB implementation loss: 41.27 dB-Hz.
  const double r = 26559.7e3;
  const double zenith = range_at_elevation(r, M_PI / 2);
  const double ref = range_at_elevation(r, 5 * M_PI / 180);
  const double n0 = 10 * std::log10(1.380649e-23 * (130 + 290 * (std::pow(10, 0.2) - 1)));
  const double expected = -158.5 + 20 * std::log10(ref / zenith) - 4.5 - n0 - 1.5;
  EXPECT_NEAR(rx.direct_cn0_dbhz('G', Signal::L1CA, M_PI / 2, zenith), expected, 1e-9);
  EXPECT_NEAR(expected, 41.27, 0.01);
  // BeiDou B1I is specified 4.5 dB weaker.
  EXPECT_LT(rx.direct_cn0_dbhz('C', Signal::B1I, M_PI / 2, zenith),
            rx.direct_cn0_dbhz('G', Signal::L1CA, M_PI / 2, zenith) - 4.0);
}

TEST(LinkBudget, PilotComponentCountsItsIcdShare) {
  // A receiver reporting the pilot channel sees the pilot's share of the ICD power: half of
  // Galileo E1 (E1-B/E1-C, OS SIS ICD) and of E5a, three quarters of B1C (data : pilot = 1 : 3),
  // and all of a single-component signal (L1 C/A, B1I, L1OF).
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.per_signal = true;
  s.dual_frequency = true;
  const ReceiverModel total(s);
  s.cn0_component = Cn0Component::Pilot;
  const ReceiverModel pilot(s);
  const double el = 40 * M_PI / 180, range = range_at_elevation(29600e3, el);
  const auto drop = [&](char sys, Signal sig) {
    return total.direct_cn0_dbhz(sys, sig, el, range) - pilot.direct_cn0_dbhz(sys, sig, el, range);
  };
  EXPECT_NEAR(drop('E', Signal::E1), 10 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(drop('E', Signal::L5), 10 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(drop('G', Signal::L5), 10 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(drop('C', Signal::B1C), 10 * std::log10(4.0 / 3.0), 1e-12);
  EXPECT_EQ(drop('G', Signal::L1CA), 0.0);
  EXPECT_EQ(drop('C', Signal::B1I), 0.0);
  EXPECT_EQ(drop('R', Signal::G1), 0.0);
}

// One satellite due east at 30 deg reflected off a wall facing it (normal (1, 0): incidence
// angle from the normal 30 deg, sin grazing = cos 30 deg), as an NLOS signal; four LOS
// satellites for a fix.
TEST(LinkBudget, ReflectionLossAndTrackingThresholdInTheFix) {
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.reflection_model = ReflectionModel::Fresnel;
  s.antenna = 2;  // phone: equal RHCP and LHCP gains
  s.mask_deg = 5;
  s.max_pdop = 0;
  s.clock_mode = ClockMode::Synchronized;
  predict::EpochSatellites sats;
  const auto add = [&](double az_deg, double el_deg) { add_gps_satellite(sats, az_deg, el_deg); };
  add(90, 30);  // the reflected one
  for (double az : {0.0, 120.0, 240.0}) add(az, 50);
  add(0, 85);
  std::vector<raytrace::Wall> walls(1);
  walls[0].normal = {1.0, 0.0};
  std::vector<raytrace::SignalClass> cls(5, raytrace::SignalClass::LOS);
  cls[0] = raytrace::SignalClass::NLOS;
  std::vector<float> extra(5, NAN);
  extra[0] = 12.0f;
  std::vector<std::int32_t> wall(5, -1);
  wall[0] = 0;
  const predict::CellRays rays{cls.data(), extra.data(), wall.data(), 1, &walls};

  const double sin_g = std::cos(30 * M_PI / 180);
  const CircularReflection refl =
      circular_reflection(relative_permittivity(materials().front(), 1575.42), sin_g);
  const double loss = -10 * std::log10(refl.co + refl.cross);  // phone: LHCP gain = RHCP gain

  std::vector<predict::SatelliteOutcome> out(5);
  predict::EpochModel::Scratch scratch;
  const ReceiverModel rx(s);
  const predict::EpochModel m(rx, sats);
  predict::CellPrediction p = m.predict(rays, scratch, out.data());
  EXPECT_NEAR(out[0].reflection_loss_db, loss, 0.01);
  const double direct = rx.direct_cn0_dbhz('G', Signal::L1CA, 30 * M_PI / 180, sats.range_m[0]);
  EXPECT_NEAR(out[0].cn0_dbhz, direct - loss, 0.01);
  EXPECT_TRUE(out[0].used);
  EXPECT_EQ(p.n_used, 5);
  EXPECT_GT(p.error_h_m, 1.0);  // 12 m of NLOS error in the fix

  // A tracking threshold just above the reflection's C/N0 loses it (and only it).
  s.tracking_threshold_dbhz = out[0].cn0_dbhz + 0.1;
  const ReceiverModel rx2(s);
  const predict::EpochModel m2(rx2, sats);
  p = m2.predict(rays, scratch, out.data());
  EXPECT_FALSE(out[0].used);
  EXPECT_STREQ(out[0].reason, "below tracking threshold");
  EXPECT_EQ(p.n_used, 4);
  EXPECT_NEAR(p.error_h_m, 0.0, 1e-9);

  // C/N0 weights: the weak reflection weighs less than a strong direct signal.
  s.tracking_threshold_dbhz = 0;
  s.cn0_weights = true;
  s.sigma_ure_m = 1.0;
  const ReceiverModel rx3(s);
  const predict::EpochModel m3(rx3, sats);
  m3.predict(rays, scratch, out.data());
  EXPECT_LT(out[0].weight, out[4].weight);
  // And the fixed model ignores the wall: the settings' 6 dB.
  s.reflection_model = ReflectionModel::Fixed;
  const ReceiverModel rx4(s);
  const predict::EpochModel m4(rx4, sats);
  m4.predict(rays, scratch, out.data());
  EXPECT_NEAR(out[0].cn0_dbhz, direct - 6.0, 1e-9);
}

// The per-(satellite, wall) memo in the Scratch: cells predicted one after another with one
// Scratch (the map's way) give bit for bit the answers of a fresh Scratch per cell, over cells
// whose satellites switch walls, classes (NLOS, multipath, LOS) and back; also with C/N0
// weights and carrier-phase multipath (the phone profile's per-wall terms).
TEST(LinkBudget, ReusedScratchGivesTheFreshAnswers) {
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.reflection_model = ReflectionModel::Fresnel;
  s.antenna = 2;
  s.mask_deg = 5;
  s.max_pdop = 0;
  s.cn0_weights = true;
  s.multipath_phase = MultipathPhase::Carrier;
  predict::EpochSatellites sats;
  const int n = 7;
  for (int k = 0; k < n; ++k) add_gps_satellite(sats, 360.0 * k / n, 20 + 9 * k);
  std::vector<raytrace::Wall> walls(3);
  walls[0].normal = {1.0, 0.0};
  walls[1].normal = {0.0, -1.0};
  walls[2].normal = {std::sqrt(0.5), std::sqrt(0.5)};
  const ReceiverModel rx(s);
  const predict::EpochModel m(rx, sats);
  predict::EpochModel::Scratch reused;
  std::vector<predict::SatelliteOutcome> a(n), b(n);
  const raytrace::SignalClass classes[] = {
      raytrace::SignalClass::NLOS, raytrace::SignalClass::MULTIPATH, raytrace::SignalClass::LOS};
  int nlos_used = 0;
  for (int cell = 0; cell < 60; ++cell) {
    std::vector<raytrace::SignalClass> cls(n);
    std::vector<float> extra(n, NAN);
    std::vector<std::int32_t> wall(n, -1);
    for (int k = 0; k < n; ++k) {
      // Satellites 0-2 reflect every cell (NLOS or multipath), the rest now and then.
      const int pick = (cell * (k + 1) + k) % 5;
      cls[k] = k < 3 ? classes[pick % 2] : classes[std::min(pick, 2)];
      if (cls[k] != raytrace::SignalClass::LOS) {
        wall[k] = (cell / (k + 1) + k) % 3;  // runs of one wall, then another
        extra[k] = static_cast<float>(3.0 + 0.37 * cell + k);
      }
    }
    const predict::CellRays rays{cls.data(), extra.data(), wall.data(), 1, &walls};
    predict::EpochModel::Scratch fresh;
    const predict::CellPrediction p = m.predict(rays, reused, a.data());
    const predict::CellPrediction q = m.predict(rays, fresh, b.data());
    ASSERT_EQ(p.fix, q.fix) << cell;
    EXPECT_EQ(p.error_h_m, q.error_h_m) << cell;
    EXPECT_EQ(p.n_used, q.n_used) << cell;
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(a[k].used, b[k].used) << cell << " " << k;
      EXPECT_EQ(a[k].weight, b[k].weight) << cell << " " << k;
      EXPECT_EQ(a[k].cn0_dbhz, b[k].cn0_dbhz) << cell << " " << k;
      EXPECT_EQ(a[k].error_m, b[k].error_m) << cell << " " << k;
      if (cls[k] == raytrace::SignalClass::NLOS) {
        EXPECT_EQ(a[k].reflection_loss_db, b[k].reflection_loss_db) << cell << " " << k;
        nlos_used += a[k].used;
      }
    }
  }
  EXPECT_GT(nlos_used, 20);  // the NLOS branch (memoised C/N0 and weight) was exercised
}

// The per-pattern memo in the Scratch: cells whose rays are all LOS or BLOCKED, predicted one
// after another with one Scratch, get bit for bit the answer (and, when asked, each satellite's
// outcome) computed without the memo: the reference rays carry a code noise of zero, which the
// memo skips (noise is each cell's own) and which adds nothing to an error. 70 satellites of three
// systems, so patterns differ in either word of the key; patterns that differ in one satellite only
// (the first, the last), no-fix patterns, cells with a reflection between them, and two models
// (different masks) sharing the Scratch.
TEST(LinkBudget, BlockedPatternMemoGivesTheFreshAnswers) {
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.cn0_weights = true;
  s.mask_deg = 5;
  predict::EpochSatellites sats;
  const int n = 70;
  const char systems[] = {'G', 'E', 'C'};
  for (int k = 0; k < n; ++k) {
    add_gps_satellite(sats, std::fmod(137.5 * k, 360.0), 6 + (k * 79) % 80);
    sats.systems.back() = systems[k % 3];
  }
  const ReceiverModel rx(s);
  s.mask_deg = 40;  // the second model drops the satellites below 40 deg
  const ReceiverModel rx_high(s);
  const predict::EpochModel low(rx, sats), high(rx_high, sats);
  predict::EpochModel::Scratch reused, reference;
  std::vector<predict::SatelliteOutcome> mine(n), reference_outcomes(n);
  // Base patterns: all LOS; every third blocked; the same but satellite 0 open, or satellite 69
  // open (bit 5 of the key's second word); all but four blocked (no fix with three clocks).
  std::vector<std::vector<raytrace::SignalClass>> patterns(
      5, std::vector<raytrace::SignalClass>(n, raytrace::SignalClass::LOS));
  for (int k = 0; k < n; ++k) {
    if (k % 3 == 0)
      patterns[1][k] = patterns[2][k] = patterns[3][k] = raytrace::SignalClass::BLOCKED;
    if (k >= 4) patterns[4][k] = raytrace::SignalClass::BLOCKED;
  }
  patterns[2][0] = raytrace::SignalClass::LOS;
  patterns[3][69] = raytrace::SignalClass::LOS;
  std::vector<float> extra(n, NAN);
  const std::vector<double> no_noise(n, 0.0);
  int no_fix = 0;
  for (int cell = 0; cell < 300; ++cell) {
    std::vector<raytrace::SignalClass> cls = patterns[(cell * 7 + cell / 11) % 5];
    // Now and then a reflection (its cell is not remembered) between cells of a pattern.
    if (cell % 13 == 5) cls[10] = raytrace::SignalClass::MULTIPATH, extra[10] = 4.5f;
    const predict::EpochModel& m = (cell / 40) % 2 ? high : low;
    const predict::CellRays rays{cls.data(), extra.data(), nullptr, 1, nullptr};
    predict::CellRays unmemoised = rays;
    unmemoised.code_noise = no_noise.data();
    // Every third cell asks for the outcomes (the map's way with [integrity]).
    const bool ask = cell % 3 == 1;
    std::fill(mine.begin(), mine.end(), predict::SatelliteOutcome{});
    const predict::CellPrediction p = m.predict(rays, reused, ask ? mine.data() : nullptr);
    const predict::CellPrediction q = m.predict(unmemoised, reference, reference_outcomes.data());
    ASSERT_EQ(p.fix, q.fix) << cell;
    EXPECT_EQ(p.reason, q.reason) << cell;
    EXPECT_EQ(p.error_h_m, q.error_h_m) << cell;
    EXPECT_EQ(p.fix_error_h_m, q.fix_error_h_m) << cell;
    EXPECT_EQ(p.error_enu, q.error_enu) << cell;
    EXPECT_EQ(p.hdop, q.hdop) << cell;
    EXPECT_EQ(p.pdop, q.pdop) << cell;
    EXPECT_EQ(p.n_used, q.n_used) << cell;
    for (int k = 0; ask && k < n; ++k) {
      const predict::SatelliteOutcome &a = mine[k], &b = reference_outcomes[k];
      EXPECT_EQ(a.used, b.used) << cell << " " << k;
      EXPECT_EQ(a.tracked, b.tracked) << cell << " " << k;
      EXPECT_EQ(a.weight, b.weight) << cell << " " << k;
      EXPECT_EQ(a.error_m, b.error_m) << cell << " " << k;
      EXPECT_EQ(a.cn0_dbhz, b.cn0_dbhz) << cell << " " << k;
      EXPECT_STREQ(a.reason, b.reason) << cell << " " << k;
    }
    no_fix += !p.fix;
  }
  EXPECT_GT(no_fix, 20);  // the no-fix pattern (its reason remembered too) was exercised
  // The reference never went through the memo; the reused Scratch did, and holds the last
  // model's patterns only, at most the five.
  EXPECT_TRUE(reference.patterns.empty());
  EXPECT_GE(reused.patterns.size(), 4u);
  EXPECT_LE(reused.patterns.size(), 5u);
}

TEST(LinkBudget, AntennaPatternsAreData) {
  const auto& a = builtin_antennas();
  ASSERT_EQ(a.size(), 3u);
  for (const auto& p : a) {
    // Co-polar gain at zenith above the horizon's; LHCP never above RHCP.
    EXPECT_GT(p.rhcp(M_PI / 2), p.rhcp(0.0)) << p.name;
    for (double el = 0; el <= M_PI / 2; el += 0.1) EXPECT_LE(p.lhcp(el), p.rhcp(el)) << p.name;
  }
  EXPECT_EQ(ReceiverSettings{}.antenna, 1);
  EXPECT_EQ(a[1].name, "patch");
  EXPECT_THROW(read_antenna_patterns("[x]\nelevation_deg = [0, 90]\nrhcp_dbic = [1]\n"
                                     "lhcp_dbic = [1, 2]\n",
                                     "bad.toml"),
               std::runtime_error);
}

// Rayleigh roughness: smooth walls keep everything; 5 cm of relief at L1 and sin g = 0.5 keeps
// exp(-8 (pi 0.05 0.5 / 0.1903)^2)^2 = -11.84 dB of the power (computed here from the
// wavelength c / 1575.42 MHz); grazing incidence keeps it all. In the model the loss adds to the
// Fresnel loss in dB.
TEST(LinkBudget, RoughWallsLoseTheSpecularPart) {
  EXPECT_DOUBLE_EQ(roughness_power_factor(0.0, 0.7, 1575.42), 1.0);
  EXPECT_DOUBLE_EQ(roughness_power_factor(0.05, 0.0, 1575.42), 1.0);
  const double lambda = 299792458.0 / 1575.42e6;
  const double x = M_PI * 0.05 * 0.5 / lambda;
  EXPECT_NEAR(roughness_power_factor(0.05, 0.5, 1575.42), std::exp(-16 * x * x), 1e-15);
  EXPECT_NEAR(10 * std::log10(roughness_power_factor(0.05, 0.5, 1575.42)), -11.84, 0.01);
  ReceiverSettings s;
  s.reflection_model = ReflectionModel::Fresnel;
  s.antenna = 2;  // phone
  const ReceiverModel smooth(s);
  s.wall_roughness_m = 0.05;
  const ReceiverModel rough(s);
  const double el = 30 * M_PI / 180;
  EXPECT_NEAR(rough.reflection_loss_db(Signal::L1CA, el, 0.5) -
                  smooth.reflection_loss_db(Signal::L1CA, el, 0.5),
              -10 * std::log10(roughness_power_factor(0.05, 0.5, 1575.42)), 0.01);
}

// The knife-edge loss of ITU-R P.526 eq. (31) against the exact Fresnel-integral form
// J(v) = -20 log10(|(1 + j)/2 * integral_v^inf exp(-j pi t^2 / 2) dt|), integrated here by
// Simpson's rule (C and S from 0 to v, 20,000 steps: error < 1e-8). The approximation is
// stated to within about 1 dB: the test allows 0.6 dB (its largest deviation on [-0.7, 6] is
// 0.5 dB, near v = -0.3) and checks the grazing value (6.02 dB exactly, 6.03 approximated).
TEST(LinkBudget, KnifeEdgeLossAgainstFresnelIntegrals) {
  const auto fresnel = [](double v) {
    const int n = 20000;
    const double h = v / n;
    double c = 0, s = 0;
    for (int k = 0; k <= n; ++k) {
      const double t = k * h, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      c += w * std::cos(M_PI * t * t / 2);
      s += w * std::sin(M_PI * t * t / 2);
    }
    return std::pair<double, double>(c * h / 3, s * h / 3);
  };
  double worst = 0;
  for (double v = -0.7; v <= 6.0; v += 0.05) {
    const auto [c, s] = fresnel(v);
    const double amplitude = std::sqrt(0.5) * std::hypot(0.5 - c, 0.5 - s);
    const double exact = -20 * std::log10(amplitude);
    worst = std::max(worst, std::abs(knife_edge_loss_db(v) - exact));
    EXPECT_NEAR(knife_edge_loss_db(v), exact, 0.6) << v;
  }
  EXPECT_GT(worst, 0.05);  // it is an approximation: the comparison is not with itself
  EXPECT_NEAR(knife_edge_loss_db(0.0), 6.03, 0.01);
  EXPECT_DOUBLE_EQ(knife_edge_loss_db(-1.0), 0.0);
  // Deep shadow: the Fresnel integrals' asymptote 20 log10(pi sqrt(2) v) within 0.15 dB at
  // v = 10 (the approximation runs 0.1 dB below it there).
  EXPECT_NEAR(knife_edge_loss_db(10.0), 20 * std::log10(M_PI * std::sqrt(2.0) * 10.0), 0.15);
}

// A blocked satellite with a roof-edge path: tracked with receiver.diffraction when the
// diffracted signal clears the tracking threshold, at the direct C/N0 less the knife-edge loss,
// with the excess path as its error; lost when the edge is deep; and an NLOS satellite keeps
// its reflection when the reflection is the stronger of the two.
TEST(LinkBudget, DiffractedSignalsInTheFix) {
  ReceiverSettings s = phone_fresnel();
  s.mask_deg = 5;
  s.tracking_threshold_dbhz = 20;
  s.diffraction = true;
  predict::EpochSatellites sats;
  const auto add = [&](double az_deg, double el_deg) { add_gps_satellite(sats, az_deg, el_deg); };
  add(90, 30);  // blocked, with a roof-edge path
  add(90, 40);  // NLOS off the wall facing east, with a roof-edge path
  for (double az : {0.0, 120.0, 240.0}) add(az, 50);
  add(0, 85);
  const std::size_t n = sats.los_enu.size();
  std::vector<raytrace::Wall> walls(1);
  walls[0].normal = {1.0, 0.0};
  std::vector<raytrace::SignalClass> cls(n, raytrace::SignalClass::LOS);
  cls[0] = raytrace::SignalClass::BLOCKED;
  cls[1] = raytrace::SignalClass::NLOS;
  std::vector<float> extra(n, NAN);
  extra[1] = 15.0f;
  std::vector<std::int32_t> wall(n, -1);
  wall[1] = 0;
  std::vector<raytrace::DiffractionPath> paths(n);
  // v = 0.5 at L1: v sqrt(lambda) = 0.5 sqrt(0.1903); excess 3 cm.
  const double lambda = 299792458.0 / 1575.42e6;
  paths[0].v_sqrt_m[0] = static_cast<float>(0.5 * std::sqrt(lambda));
  paths[0].excess_m = 0.03f;
  paths[1] = paths[0];
  predict::CellRays rays{cls.data(), extra.data(), wall.data(), 1, &walls, paths.data()};

  const ReceiverModel rx(s);
  const predict::EpochModel m(rx, sats);
  predict::EpochModel::Scratch scratch;
  std::vector<predict::SatelliteOutcome> out(n);
  predict::CellPrediction p = m.predict(rays, scratch, out.data());
  const double j = knife_edge_loss_db(0.5);
  const double direct = rx.direct_cn0_dbhz('G', Signal::L1CA, 30 * M_PI / 180, sats.range_m[0]);
  EXPECT_TRUE(out[0].used);
  EXPECT_NEAR(out[0].cn0_dbhz, direct - j, 1e-3);
  EXPECT_NEAR(out[0].diffraction_loss_db, j, 1e-3);
  EXPECT_NEAR(out[0].error_m, 0.03, 1e-6);
  // Satellite 1 (NLOS): the wall reflects it at near-normal incidence (sin g = cos 40 deg), at
  // least 8 dB down for concrete: a grazing edge (v = 0, 6 dB) is the stronger path, so the
  // receiver tracks it, with the excess plus the reflection's multipath error at the relative
  // delay and power as its error; behind a deep edge (v = 3, 23 dB) the reflection wins.
  const double loss1 =
      rx.reflection_loss_db(Signal::L1CA, 40 * M_PI / 180, std::cos(40 * M_PI / 180));
  paths[1].v_sqrt_m[0] = 0.0f;
  ASSERT_LT(knife_edge_loss_db(0.0), loss1);
  p = m.predict(rays, scratch, out.data());
  EXPECT_NEAR(out[1].diffraction_loss_db, knife_edge_loss_db(0.0), 1e-3);
  EXPECT_NEAR(
      out[1].error_m,
      0.03 + rx.multipath_error_m(Signal::L1CA, 15.0 - 0.03, loss1 - knife_edge_loss_db(0.0)),
      1e-4);
  EXPECT_LT(out[1].error_m, 15.0);
  paths[1].v_sqrt_m[0] = static_cast<float>(3 * std::sqrt(lambda));
  ASSERT_GT(knife_edge_loss_db(3.0), loss1);
  p = m.predict(rays, scratch, out.data());
  EXPECT_TRUE(std::isnan(out[1].diffraction_loss_db));
  EXPECT_NEAR(out[1].error_m, 15.0, 1e-6);
  EXPECT_NEAR(out[1].reflection_loss_db, loss1, 1e-6);
  EXPECT_EQ(p.n_used, 6);

  // Without diffraction (setting off, or no paths given) the blocked satellite is lost.
  s.diffraction = false;
  const ReceiverModel rx_off(s);
  const predict::EpochModel m_off(rx_off, sats);
  p = m_off.predict(rays, scratch, out.data());
  EXPECT_FALSE(out[0].used);
  EXPECT_STREQ(out[0].reason, "blocked");
  EXPECT_EQ(p.n_used, 5);
  rays.diffraction = nullptr;
  p = m.predict(rays, scratch, out.data());
  EXPECT_FALSE(out[0].used);

  // A deep edge (v = 8: J = 31 dB) leaves the diffracted signal below the 20 dB-Hz threshold.
  rays.diffraction = paths.data();
  paths[0].v_sqrt_m[0] = static_cast<float>(8 * std::sqrt(lambda));
  ASSERT_LT(direct - knife_edge_loss_db(8), 20);
  p = m.predict(rays, scratch, out.data());
  EXPECT_FALSE(out[0].used);
  EXPECT_STREQ(out[0].reason, "blocked");
}

// The DLL thermal noise (Kaplan & Hegarty 2nd ed. eq. 5.87, BPSK): its variance is
// proportional to the loop bandwidth and to the spacing, and above ~35 dB-Hz (where the
// squaring term is below 1 %) falls as 1 / (C/N0): 10 dB more C/N0, sqrt(10) less noise.
// pseudorange_variance_m2 is that noise squared plus (sigma_ure / sin el)^2.
TEST(LinkBudget, DllNoiseScalesAsTheLoopTheory) {
  ReceiverSettings s;
  s.spacing_chips = 0.1;
  s.dll_bandwidth_hz = 1.0;
  s.coherent_ms = 20;
  s.sigma_ure_m = 0.5;
  const ReceiverModel rx(s);
  const double at45 = rx.dll_noise_m(Signal::L1CA, 45), at55 = rx.dll_noise_m(Signal::L1CA, 55);
  EXPECT_NEAR(at45 / at55, std::sqrt(10.0), 0.002 * std::sqrt(10.0));
  // At 45 dB-Hz: 293.05 m chips x sqrt(1 x 0.1 / (2 x 10^4.5)) = 0.368 m (squaring term 0.2 %).
  EXPECT_NEAR(at45, 293.052 * std::sqrt(0.1 / (2 * std::pow(10, 4.5))), 0.002 * at45);
  ReceiverSettings wide = s;
  wide.dll_bandwidth_hz = 2.0;
  EXPECT_NEAR(ReceiverModel(wide).dll_noise_m(Signal::L1CA, 30) / rx.dll_noise_m(Signal::L1CA, 30),
              std::sqrt(2.0), 1e-12);
  const double el = 30 * M_PI / 180;
  EXPECT_NEAR(rx.pseudorange_variance_m2(Signal::L1CA, 40, el),
              std::pow(rx.dll_noise_m(Signal::L1CA, 40), 2) + std::pow(0.5 / std::sin(el), 2),
              1e-12);
}

// Code noise in the per-cell prediction (CellRays::code_noise): each tracked signal's error is
// its draw times the DLL noise at its C/N0, and the fix error is the least-squares solution of
// those errors (checked against a dense QR solve, H = [-u, 1]).
TEST(LinkBudget, CodeNoiseEntersTheFixAsTheDrawTimesTheDllNoise) {
  ReceiverSettings s;
  s.cn0_model = Cn0Source::LinkBudget;
  s.antenna = 1;  // patch
  s.mask_deg = 5;
  s.max_pdop = 0;
  s.error_floor_m = 0;
  predict::EpochSatellites sats;
  const double az[] = {10, 75, 140, 200, 260, 320, 30};
  const double el[] = {20, 35, 60, 25, 45, 15, 80};
  for (int i = 0; i < 7; ++i) add_gps_satellite(sats, az[i], el[i]);
  std::vector<raytrace::SignalClass> cls(7, raytrace::SignalClass::LOS);
  std::vector<float> extra(7, NAN);
  const std::vector<double> noise = {0.3, -1.2, 0.7, 2.1, -0.4, -1.6, 0.9};
  const ReceiverModel rx(s);
  const predict::EpochModel m(rx, sats);
  predict::EpochModel::Scratch scratch;
  std::vector<predict::SatelliteOutcome> out(7);
  predict::CellRays rays{cls.data(), extra.data(), nullptr, 1, nullptr};
  EXPECT_LT(m.predict(rays, scratch).error_enu.norm(), 1e-12);  // all LOS, no noise: exact
  rays.code_noise = noise.data();
  const predict::CellPrediction p = m.predict(rays, scratch, out.data());
  ASSERT_TRUE(p.fix);
  Eigen::MatrixXd h(7, 4);
  Eigen::VectorXd e(7);
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(out[static_cast<std::size_t>(i)].used);
    e(i) = noise[static_cast<std::size_t>(i)] *
           rx.dll_noise_m(Signal::L1CA, out[static_cast<std::size_t>(i)].cn0_dbhz);
    EXPECT_NEAR(out[static_cast<std::size_t>(i)].error_m, e(i), 1e-12);
    h.block<1, 3>(i, 0) = -sats.los_enu[static_cast<std::size_t>(i)].transpose();
    h(i, 3) = 1;
  }
  const Eigen::VectorXd x = h.colPivHouseholderQr().solve(e);
  EXPECT_LT((p.error_enu - x.head<3>()).norm(), 1e-9);
  EXPECT_GT(p.error_enu.norm(), 0.05);  // the noise moved the fix
}

// Two bounces in turn (receiver.double_reflection): each splits the power between the two
// circular hands, so with an antenna that receives both hands alike the losses add up exactly;
// an ideal RHCP antenna gets back, after two bounces at normal incidence, what one bounce sends
// to the other hand twice over; the fixed model loses attenuation_db twice.
TEST(LinkBudget, DoubleReflectionLoss) {
  ReceiverSettings s = phone_fresnel();
  const ReceiverModel rx(s);
  for (double a : {0.05, 0.3, 0.7, 1.0}) {
    for (double b : {0.1, 0.5, 0.9}) {
      EXPECT_NEAR(rx.double_reflection_loss_db_at(Signal::L1CA, 1.0, a, b),
                  rx.reflection_loss_db_at(Signal::L1CA, 1.0, a) +
                      rx.reflection_loss_db_at(Signal::L1CA, 1.0, b),
                  1e-9)
          << a << " " << b;
    }
  }
  // At normal incidence a bounce turns every hand (co = 0): one bounce leaves an RHCP antenna
  // nothing, two give it the cross-polar power squared.
  EXPECT_GE(rx.reflection_loss_db_at(Signal::L1CA, 0.0, 1.0), 100.0);
  EXPECT_NEAR(rx.double_reflection_loss_db_at(Signal::L1CA, 0.0, 1.0, 1.0),
              2.0 * rx.reflection_loss_db_at(Signal::L1CA, 1.0, 1.0), 1e-9);
  s.reflection_model = ReflectionModel::Fixed;
  s.attenuation_db = 6.0;
  EXPECT_DOUBLE_EQ(ReceiverModel(s).double_reflection_loss_db_at(Signal::L1CA, 0.3, 0.2, 0.4),
                   12.0);
}

// An NLOS ray that came off two walls: its C/N0 is the direct one less both bounces' loss, the
// first at the satellite's grazing angle on the far wall, the second at the direction mirrored
// in it; its error is the double path's excess.
TEST(LinkBudget, DoubleReflectionInTheFix) {
  ReceiverSettings s = phone_fresnel();
  s.mask_deg = 5;
  s.tracking_threshold_dbhz = 10;
  s.double_reflection = true;
  predict::EpochSatellites sats;
  add_gps_satellite(sats, 90, 40);  // NLOS: the west-facing wall then the east-facing one
  for (double az : {0.0, 120.0, 240.0}) add_gps_satellite(sats, az, 50);
  add_gps_satellite(sats, 0, 85);
  const std::size_t n = sats.los_enu.size();
  std::vector<raytrace::Wall> walls(2);
  walls[0].normal = {1.0, 0.0};   // faces the satellite: its signal meets this one first
  walls[1].normal = {-1.0, 0.0};  // faces the receiver
  std::vector<raytrace::SignalClass> cls(n, raytrace::SignalClass::LOS);
  cls[0] = raytrace::SignalClass::NLOS;
  std::vector<float> extra(n, NAN);
  extra[0] = 60.0f;
  std::vector<std::int32_t> wall(n, -1), far(n, -1);
  wall[0] = 1;
  far[0] = 0;
  predict::CellRays rays{cls.data(), extra.data(), wall.data(), 1,
                         &walls,     nullptr,      nullptr,     far.data()};
  const ReceiverModel rx(s);
  const predict::EpochModel m(rx, sats);
  predict::EpochModel::Scratch scratch;
  std::vector<predict::SatelliteOutcome> out(n);
  m.predict(rays, scratch, out.data());
  const double el = 40 * M_PI / 180, g = std::cos(el);  // both bounces at sin g = cos 40 deg
  const double loss = rx.double_reflection_loss_db_at(Signal::L1CA, rx.cross_polar_ratio(el), g, g);
  const double direct = rx.direct_cn0_dbhz('G', Signal::L1CA, el, sats.range_m[0]);
  EXPECT_NEAR(out[0].reflection_loss_db, loss, 1e-9);
  EXPECT_NEAR(out[0].cn0_dbhz, direct - loss, 1e-9);
  EXPECT_DOUBLE_EQ(out[0].error_m, 60.0);
  EXPECT_TRUE(out[0].used);
  // The same ray as a single reflection off the near wall only is another loss.
  far[0] = -1;
  m.predict(rays, scratch, out.data());
  EXPECT_GT(std::abs(out[0].reflection_loss_db - loss), 1.0);
}
