// Signal-specific correlation functions and envelopes, against references computed another
// way: a simulated random code (time domain) for the infinite-bandwidth correlations, a
// time-domain convolution with the ideal filter's sinc kernel for the band-limited ones, closed
// forms for BPSK envelopes at every chip rate, and a dense scan of the discriminator for BOC.
#include "canyon/receiver/signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "canyon/receiver/envelope.hpp"

using namespace canyon::receiver;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Samples of a spread signal: `chips` random +-1 chips, `per_chip` samples each, of the chip
// shape with k alternating segments (k = 1: BPSK).
std::vector<double> spread(int chips, int per_chip, int k, std::mt19937& rng) {
  std::vector<double> x;
  x.reserve(static_cast<std::size_t>(chips) * per_chip);
  std::uniform_int_distribution<int> bit(0, 1);
  for (int c = 0; c < chips; ++c) {
    const double sign = bit(rng) ? 1.0 : -1.0;
    for (int s = 0; s < per_chip; ++s) {
      const int segment = s * k / per_chip;
      x.push_back(sign * (segment % 2 ? -1.0 : 1.0));
    }
  }
  return x;
}

double correlate(const std::vector<double>& a, int lag) {
  double sum = 0;
  const std::size_t n = a.size() - static_cast<std::size_t>(lag);
  for (std::size_t i = 0; i < n; ++i) sum += a[i] * a[i + static_cast<std::size_t>(lag)];
  return sum / static_cast<double>(n);
}

// EML closed form of envelope_test.cpp (in chips), for BPSK at any chip rate.
double el_closed_form(double a, double d, double delta) {
  if (delta <= (1 + a) * d / 2) return a * delta / (1 + a);
  if (delta <= 1 - d / 2 + a * d / 2) return a * d / 2;
  if (delta <= 1 + d / 2) return a * (1 + d / 2 - delta) / (2 - a);
  return 0.0;
}

}  // namespace

// The E1 composite: E1-B = sqrt(10/11) BOC(1,1) + sqrt(1/11) BOC(6,1), E1-C with the BOC(6,1)
// part negated, independent codes; tracked together (average of the two channels'
// correlations). 20,000 chips, 48 samples per chip (divisible by 2 and 12): the random-code
// cross terms are ~1/sqrt(20,000) = 0.007 (1 sigma); tolerance 0.025 (3.5 sigma).
TEST(Signals, MbocCorrelationMatchesASimulatedCode) {
  std::mt19937 rng(20261218);
  const int chips = 20000, per_chip = 48;
  const auto b11 = spread(chips, per_chip, 2, rng), b61 = spread(chips, per_chip, 12, rng);
  const auto c11 = spread(chips, per_chip, 2, rng), c61 = spread(chips, per_chip, 12, rng);
  std::vector<double> e1b(b11.size()), e1c(b11.size());
  const double wa = std::sqrt(10.0 / 11.0), wb = std::sqrt(1.0 / 11.0);
  for (std::size_t i = 0; i < b11.size(); ++i) {
    e1b[i] = wa * b11[i] + wb * b61[i];
    e1c[i] = wa * c11[i] - wb * c61[i];
  }
  for (Signal sig : {Signal::E1, Signal::B1C}) {
    const CorrelationFunction r(sig, 0.0);
    for (int lag = 0; lag <= per_chip + 6; lag += 2) {
      const double simulated = 0.5 * (correlate(e1b, lag) + correlate(e1c, lag));
      EXPECT_NEAR(r(static_cast<double>(lag) / per_chip), simulated, 0.025)
          << to_string(sig) << " lag " << lag;
    }
  }
  // BPSK: the simulated code gives the triangle.
  const auto bpsk = spread(chips, per_chip, 1, rng);
  const CorrelationFunction ca(Signal::L1CA, 0.0);
  for (int lag = 0; lag <= per_chip + 6; lag += 4)
    EXPECT_NEAR(ca(static_cast<double>(lag) / per_chip), correlate(bpsk, lag), 0.025);
  // The main peak of k segments crosses zero at 1 / (2k - 1) chip (between the knots 1 and
  // -(1 - 1/k)): BOC(1,1) at 1/3, BOC(6,1) at 1/23.
  EXPECT_NEAR(boc_correlation(2, 1.0 / 3.0), 0.0, 1e-12);
  EXPECT_NEAR(boc_correlation(12, 1.0 / 23.0), 0.0, 1e-12);
}

// Band-limited correlations (frequency domain: the chip spectrum over |f| <= B/2) against the
// time-domain convolution of the exact infinite-bandwidth correlation with the ideal low-pass
// kernel B sinc(B t), both normalised at 0. R is zero beyond 1 chip, so the convolution is
// exact over [-1, 1] chip, evaluated with 40,000 midpoints (R is piecewise linear: error ~1e-8
// per panel). Tolerance 2e-3: the table's 0.001-chip linear interpolation of a curve whose
// curvature is <= (pi B / chip rate)^2 bounds the interpolation error by ~1e-4 for these cases.
TEST(Signals, BandLimitedCorrelationMatchesTimeDomainFilter) {
  struct Case {
    Signal sig;
    double mhz;
  };
  for (const Case c : {Case{Signal::L1CA, 2.0}, Case{Signal::E1, 4.0}, Case{Signal::E1, 14.0},
                       Case{Signal::B1I, 4.0}, Case{Signal::L5, 20.0}, Case{Signal::G1, 1.0}}) {
    const CorrelationFunction ideal(c.sig, 0.0), limited(c.sig, c.mhz);
    const double b = c.mhz / signal_spec(c.sig).chip_rate_mhz;  // in chip-rate units
    const auto filtered = [&](double tau) {
      const int n = 40000;
      const double h = 2.0 / n;
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const double t = -1.0 + (i + 0.5) * h;
        const double x = b * (tau - t);
        const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(kPi * x) / (kPi * x);
        sum += ideal(t) * b * sinc;
      }
      return sum * h;
    };
    const double peak = filtered(0.0);
    for (double tau = 0.0; tau <= 1.5; tau += 0.05)
      EXPECT_NEAR(limited(tau), filtered(tau) / peak, 2e-3)
          << to_string(c.sig) << " " << c.mhz << " MHz tau " << tau;
  }
}

// Parseval: each chip spectrum integrates to R(0) = 1 (here over |x| <= 400 chip rates: the
// tails beyond hold about k / (pi^2 400) of a k-segment part, 5e-4 for BPSK and up to 1.5e-3
// for the MBOC mixes with their 12-segment part).
TEST(Signals, ChipSpectraIntegrateToOne) {
  for (int k = 0; k < kSignals; ++k) {
    const SignalSpec& s = signal_spec(static_cast<Signal>(k));
    double sum = 0;
    const double h = 1e-3;
    for (double x = -400; x < 400; x += h) sum += signal_power_spectrum(s, x + 0.5 * h) * h;
    EXPECT_NEAR(sum, 1.0, 2e-3) << s.name;
    EXPECT_LT(sum, 1.0) << s.name;  // only tails are missing
  }
}

// BPSK envelopes at every chip rate: the C/A closed form scaled by the signal's chip length
// (infinite bandwidth, EML d = 0.2, alpha 0.501): within 1 cm x chip ratio.
TEST(Signals, BpskEnvelopesScaleWithTheChip) {
  for (Signal sig : {Signal::L1CA, Signal::B1I, Signal::G1, Signal::L5}) {
    ReceiverConfig cfg;
    cfg.correlator = Correlator::EarlyMinusLate;
    cfg.spacing_chips = 0.2;
    cfg.signal = sig;
    const MultipathEnvelope env(cfg);
    const double chip = env.chip_length_m();
    EXPECT_NEAR(chip, chip_length_m(sig), 1e-3);
    for (double delta = 0.0; delta <= 1.3; delta += 0.01) {
      const double expected = el_closed_form(cfg.alpha(), 0.2, delta) * chip;
      EXPECT_NEAR(env.error_m(delta * chip), expected, 0.01 * chip / kChipLengthM + 1e-3)
          << to_string(sig) << " delta " << delta;
    }
  }
  // What the chip rate buys: 60 m of extra path costs C/A 14.7 m (the plateau a d / 2 chip), L5
  // nothing (beyond 1 + d/2 of its 29.3 m chips).
  ReceiverConfig ca, l5;
  ca.correlator = l5.correlator = Correlator::EarlyMinusLate;
  l5.signal = Signal::L5;
  EXPECT_NEAR(MultipathEnvelope(ca).error_m(60.0), 0.501 * 0.1 * kChipLengthM, 0.05);
  EXPECT_EQ(MultipathEnvelope(l5).error_m(60.0), 0.0);
}

// BOC envelopes: the solver's lock point against a dense scan of the discriminator (the first
// sign change from - to + when walking outwards from 0 on a 1e-5 chip grid), E1 at infinite
// and 4 MHz bandwidth, EML and strobe, both bounds: within 1e-4 chip (3 cm).
TEST(Signals, BocEnvelopeMatchesADenseDiscriminatorScan) {
  const double d = 0.1, a = 0.501;
  for (double mhz : {0.0, 4.0}) {
    const CorrelationFunction r(Signal::E1, mhz);
    for (double coef : {a, -a}) {
      for (double delta : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0}) {
        const auto disc = [&](double tau) {
          auto comp = [&](double x) { return r(x) + coef * r(x - delta); };
          return comp(tau - d / 2) - comp(tau + d / 2);
        };
        double found = NAN;
        for (int k = 0; k < 50000 && std::isnan(found); ++k) {
          for (double sign : {1.0, -1.0}) {
            const double t0 = sign * k * 1e-5, t1 = sign * (k + 1) * 1e-5;
            const double lo = std::min(t0, t1), hi = std::max(t0, t1);
            if (disc(lo) <= 0 && disc(hi) > 0) {
              found = 0.5 * (lo + hi);
              break;
            }
          }
        }
        ASSERT_FALSE(std::isnan(found));
        EXPECT_NEAR(tracking_error_chips(r, Correlator::EarlyMinusLate, d, coef, delta), found,
                    1e-4)
            << mhz << " MHz a " << coef << " delta " << delta;
      }
    }
  }
  // The sharper BOC peak: at d = 0.1 and 0.1 chip of delay, E1's in-phase error is below C/A's.
  ReceiverConfig e1, ca;
  e1.correlator = ca.correlator = Correlator::EarlyMinusLate;
  e1.spacing_chips = ca.spacing_chips = 0.1;
  e1.signal = Signal::E1;
  const double delay_m = 0.3 * kChipLengthM;
  EXPECT_LT(MultipathEnvelope(e1).error_m(delay_m), MultipathEnvelope(ca).error_m(delay_m));
}

TEST(Signals, TrackedSignalPerSystem) {
  EXPECT_EQ(tracked_signal('E', 5, false, true), Signal::L1CA);  // the paper: C/A for all
  EXPECT_EQ(tracked_signal('E', 5, true, false), Signal::E1);
  EXPECT_EQ(tracked_signal('E', 5, true, true), Signal::L5);
  EXPECT_EQ(tracked_signal('C', 12, true, true), Signal::B1I);  // BDS-2: no B2a
  EXPECT_EQ(tracked_signal('C', 25, true, true), Signal::L5);
  EXPECT_EQ(tracked_signal('R', 3, true, true), Signal::G1);
  EXPECT_EQ(tracked_signal('G', 3, true, true), Signal::L1CA);  // block unknown: stays on L1
  EXPECT_EQ(tracked_signal('J', 2, true, true), Signal::L5);
  EXPECT_EQ(tracked_signal('I', 10, true, true), Signal::L5);  // NavIC: its service is on L5
  EXPECT_EQ(signal_from_string("B1C"), Signal::B1C);
  EXPECT_THROW(signal_from_string("L2C"), std::invalid_argument);
}
