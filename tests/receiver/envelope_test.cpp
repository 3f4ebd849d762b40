// Multipath error envelopes: the zero-crossing solver against closed forms (infinite bandwidth,
// coherent discriminators), the band-limited correlation's behaviour, and the multipath error
// at a reflection's carrier phase.
#include "canyon/receiver/envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "canyon/receiver/receiver_model.hpp"
#include "canyon/receiver/receiver_settings.hpp"

using namespace canyon::receiver;

namespace {

// Closed forms, errors tau in chips for a reflection a * R(tau - delta), a = +-alpha, triangle
// R(x) = 1 - |x| for |x| < 1.
//
// Early-minus-late, spacing d: D(tau) = Rc(tau - d/2) - Rc(tau + d/2) with Rc = R + a R(. - delta).
// Near the lock point the direct part contributes 2 tau (slope 2 for |tau| < d/2) and the
// reflection a [R(tau - delta - d/2) - R(tau - delta + d/2)], which is
//   -2a (delta - tau)          while delta - tau <= d/2      -> tau = a delta / (1 + a),
//   -a d                       while d/2 <= delta - tau <= 1 - d/2 -> tau = a d / 2 (plateau),
//   -a (1 + d/2 - (delta-tau)) while 1 - d/2 <= delta - tau <= 1 + d/2
//                                                          -> tau = a (1 + d/2 - delta) / (2 - a),
//   0 beyond. In delta: first piece up to (1 + a) d / 2, plateau up to 1 - d/2 + a d / 2, then
//   the third piece down to 0 at 1 + d/2.
double el_closed_form(double a, double d, double delta) {
  if (delta <= (1 + a) * d / 2) return a * delta / (1 + a);
  if (delta <= 1 - d / 2 + a * d / 2) return a * d / 2;
  if (delta <= 1 + d / 2) return a * (1 + d / 2 - delta) / (2 - a);
  return 0.0;
}

// Strobe (double delta): D = 2 [Rc(tau - d/2) - Rc(tau + d/2)] - [Rc(tau - d) - Rc(tau + d)].
// For the single triangle, D0(x) (odd in x), x >= 0:
//   2x on [0, d/2]; 2d - 2x on [d/2, d]; 0 on [d, 1 - d]; x - 1 + d on [1 - d, 1 - d/2];
//   1 - x on [1 - d/2, 1 + d/2]; x - 1 - d on [1 + d/2, 1 + d]; 0 beyond.
// The lock point solves D0(tau) + a D0(tau - delta) = 0 with D0(tau) = 2 tau near 0, i.e.
// tau = a D0(delta - tau) / 2; each piece of D0 gives a linear equation for tau, and the valid
// solution is the one whose x = delta - tau lies in that piece's interval:
//   x in [0, d/2]:         tau = a delta / (1 + a)
//   x in [d/2, d]:         tau = a (d - delta) / (1 - a)
//   x in [d, 1 - d]:       tau = 0
//   x in [1 - d, 1 - d/2]: tau = a (delta - 1 + d) / (2 + a)
//   x in [1 - d/2, 1 + d/2]: tau = a (1 - delta) / (2 - a)
//   x in [1 + d/2, 1 + d]: tau = a (delta - 1 - d) / (2 + a)
//   beyond:                tau = 0
// Peak a d / 2 at delta = (1 + a) d / 2; zero for delta in [d, 1 - d].
double strobe_closed_form(double a, double d, double delta) {
  struct Piece {
    double lo, hi;
    double tau;
  };
  const Piece pieces[] = {
      {0, d / 2, a * delta / (1 + a)},
      {d / 2, d, a * (d - delta) / (1 - a)},
      {d, 1 - d, 0.0},
      {1 - d, 1 - d / 2, a * (delta - 1 + d) / (2 + a)},
      {1 - d / 2, 1 + d / 2, a * (1 - delta) / (2 - a)},
      {1 + d / 2, 1 + d, a * (delta - 1 - d) / (2 + a)},
  };
  for (const auto& p : pieces) {
    const double x = delta - p.tau;
    if (x >= p.lo - 1e-12 && x <= p.hi + 1e-12) return p.tau;
  }
  return 0.0;
}

constexpr double kAlpha = 0.501;  // 6 dB power ratio: 10^(-6/20) = 0.50119

}  // namespace

// >= 50 delays over 0-1.5 chips, both types, d = 0.2 and 0.1, a = +-alpha: < 1 cm.
TEST(Envelope, SolverMatchesClosedForms) {
  const CorrelationFunction ideal(0.0);
  int checked = 0;
  for (Correlator c : {Correlator::EarlyMinusLate, Correlator::Strobe}) {
    for (double d : {0.2, 0.1}) {
      for (double a : {kAlpha, -kAlpha}) {
        for (int k = 0; k <= 150; ++k) {
          const double delta = 0.01 * k;
          const double solved = tracking_error_chips(ideal, c, d, a, delta) * kChipLengthM;
          const double expected = (c == Correlator::Strobe ? strobe_closed_form(a, d, delta)
                                                           : el_closed_form(a, d, delta)) *
                                  kChipLengthM;
          EXPECT_NEAR(solved, expected, 0.01)
              << to_string(c) << " d=" << d << " a=" << a << " delta=" << delta;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 2 * 2 * 151);
}

// The paper's Fig. 3 numbers: alpha = 0.501, d = 0.2: both types peak at +-14.7 m (a d / 2
// chips); strobe is 0 from 0.2 to 0.8 chip and has a small bump near 1 chip.
TEST(Envelope, PaperFigureThreeNumbers) {
  for (Correlator c : {Correlator::EarlyMinusLate, Correlator::Strobe}) {
    ReceiverConfig cfg;
    cfg.correlator = c;
    cfg.spacing_chips = 0.2;
    cfg.attenuation_db = 6.0;
    const MultipathEnvelope env(cfg);
    double peak = 0, trough = 0;
    for (std::size_t i = 0; i < env.in_phase_chips().size(); ++i) {
      peak = std::max(peak, env.in_phase_chips()[i] * kChipLengthM);
      trough = std::min(trough, env.out_of_phase_chips()[i] * kChipLengthM);
    }
    EXPECT_NEAR(peak, 14.7, 0.05) << to_string(c);
    EXPECT_NEAR(trough, -14.7, 0.05) << to_string(c);
  }
  ReceiverConfig strobe;
  const MultipathEnvelope env(strobe);
  for (double chips : {0.25, 0.4, 0.6, 0.75}) {
    EXPECT_NEAR(env.error_m(chips * kChipLengthM), 0.0, 1e-6) << chips;
  }
  // The bump near 1 chip: a (delta - 1 + d) / (2 + a) = +5.9 m at 0.9 chip, then
  // a (1 - delta) / (2 - a) < 0 past 1 chip.
  EXPECT_NEAR(env.error_m(0.9 * kChipLengthM), 0.501 * 0.1 / 2.501 * kChipLengthM, 0.01);
  EXPECT_LT(env.error_m(1.05 * kChipLengthM), -0.5);
  EXPECT_NEAR(ReceiverConfig{}.alpha(), 0.50119, 1e-5);
}

// Band-limited correlation: as the bandwidth grows the envelope converges to the ideal one;
// at 2 MHz the rounded peak widens the narrow correlator's plateau.
TEST(Envelope, BandLimitedBehaviour) {
  auto envelope_at = [](double mhz, Correlator c) {
    ReceiverConfig cfg;
    cfg.correlator = c;
    cfg.spacing_chips = 0.1;
    cfg.bandwidth_mhz = mhz;
    return MultipathEnvelope(cfg, 1.5, 0.01);
  };
  const MultipathEnvelope ideal = envelope_at(0, Correlator::EarlyMinusLate);
  double previous = 1e9;
  for (double mhz : {8.0, 24.0, 100.0}) {
    const MultipathEnvelope b = envelope_at(mhz, Correlator::EarlyMinusLate);
    double worst = 0;
    for (std::size_t i = 0; i < ideal.in_phase_chips().size(); ++i) {
      worst = std::max(worst,
                       std::abs(b.in_phase_chips()[i] - ideal.in_phase_chips()[i]) * kChipLengthM);
    }
    std::printf("E-L d=0.1: max |envelope(%g MHz) - ideal| = %.3f m\n", mhz, worst);
    EXPECT_LT(worst, previous);
    previous = worst;
  }
  EXPECT_LT(previous, 1.0);  // 100 MHz within 1 m of the ideal envelope everywhere
  const MultipathEnvelope two = envelope_at(2.0, Correlator::EarlyMinusLate);
  const double plateau_ideal = ideal.error_m(0.5 * kChipLengthM);
  const double plateau_2mhz = two.error_m(0.5 * kChipLengthM);
  std::printf("E-L d=0.1 plateau at 0.5 chip: ideal %.2f m, 2 MHz %.2f m\n", plateau_ideal,
              plateau_2mhz);
  EXPECT_GT(plateau_2mhz, 1.5 * plateau_ideal);
}

// multipath_phase = carrier: at each extra path the error is the envelope of amplitude
// alpha |cos theta| on the side of cos theta's sign, theta = pi - 2 pi extra / lambda. Checked
// against the closed form of a coherent early-minus-late DLL on BPSK (infinite bandwidth, the
// first two pieces above): tau = a delta / (1 + a) up to delta = (1 + a) d / 2, then a d / 2,
// with a = alpha cos theta. The model interpolates envelopes tabulated at whole dB linearly in
// dB; the closed form is curved in dB, most for strong out-of-phase reflections (a / (1 + a) at
// 6-7 dB, a < 0: 0.7 % of the error midway between two levels), so the tolerance is 1 % of the
// error plus 1 mm (the tables' 0.001-chip steps are exact here: the error is linear in the
// delay, then constant).
TEST(MultipathEnvelope, CarrierPhaseFollowsTheClosedForm) {
  ReceiverSettings s;
  s.correlator = Correlator::EarlyMinusLate;
  s.spacing_chips = 0.1;  // d / 2 = 0.05 chip = 14.65 m
  s.bandwidth_mhz = 0;
  s.attenuation_db = 6.0;
  s.multipath_phase = MultipathPhase::Carrier;
  const ReceiverModel rx(s);
  const double lambda = carrier_wavelength_m(Signal::L1CA);
  const double alpha = std::pow(10.0, -6.0 / 20.0);
  int in_phase = 0, out_of_phase = 0, compared = 0;
  const double d = s.spacing_chips;
  for (double extra = 0.013; extra < 30.0; extra += 0.0377) {
    const double a = -alpha * std::cos(2 * M_PI * extra / lambda);
    if (std::abs(a) < 0.05 * alpha) continue;  // past the 40-dB table: scaled (1 %)
    const double delta = extra / kChipLengthM;
    // Near the corner between the two pieces the neighbouring levels' corners are up to ~1 m
    // apart, and interpolating between them is off by more: not what this test is about.
    if (std::abs(delta - (1 + a) * d / 2) * kChipLengthM < 1.0) continue;
    const double expected =
        kChipLengthM * (delta <= (1 + a) * d / 2 ? a * delta / (1 + a) : a * d / 2);
    const double got = rx.multipath_error_m(Signal::L1CA, extra, 6.0);
    EXPECT_NEAR(got, expected, 0.01 * std::abs(expected) + 1e-3) << "extra " << extra;
    ++compared;
    (a > 0 ? in_phase : out_of_phase) += 1;
  }
  EXPECT_GT(compared, 600);
  EXPECT_GT(in_phase, 250);
  EXPECT_GT(out_of_phase, 250);
  // Whole wavelengths: theta = pi, out of phase at the full amplitude (a whole-dB table: exact
  // to the table's interpolation in delay); half wavelengths: in phase, the paper's bound.
  const double k = std::round(5.0 / lambda);
  const MultipathEnvelope& bound = rx.envelope(Signal::L1CA);
  EXPECT_NEAR(rx.multipath_error_m(Signal::L1CA, k * lambda, 6.0),
              bound.error_m(k * lambda, EnvelopeBound::OutOfPhase), 1e-9);
  EXPECT_NEAR(rx.multipath_error_m(Signal::L1CA, (k + 0.5) * lambda, 6.0),
              bound.error_m((k + 0.5) * lambda, EnvelopeBound::InPhase), 1e-9);
  // In quadrature (a quarter wavelength off): no code error.
  EXPECT_NEAR(rx.multipath_error_m(Signal::L1CA, (k + 0.25) * lambda, 6.0), 0.0, 1e-6);
  // The bound mode (the paper) is the in-phase envelope at every extra path.
  s.multipath_phase = MultipathPhase::Bound;
  const ReceiverModel paper(s);
  EXPECT_EQ(paper.multipath_error_m(Signal::L1CA, (k + 0.1) * lambda, 6.0),
            paper.envelope(Signal::L1CA).error_m((k + 0.1) * lambda));
}
