#pragma once
// Code-tracking multipath error of a delay-lock loop: a direct signal plus one reflection of
// relative amplitude alpha, extra delay delta and relative carrier phase theta. The composite
// correlation is R(tau) + a R(tau - delta) with a = alpha cos(theta) (coherent discriminator);
// the tracking error is the discriminator's zero crossing nearest the true delay. The envelope
// is that error for theta = 0 (a = +alpha, in phase: the upper bound the paper uses) and
// theta = pi (a = -alpha).

#include <cstddef>
#include <string>
#include <vector>

#include "canyon/receiver/signal.hpp"

namespace canyon::receiver {

inline constexpr double kChipLengthM = 293.052;  // GPS C/A chip: c / 1.023 MHz

enum class Correlator {
  EarlyMinusLate,  // E - L with spacing d (narrow correlator when d < 1)
  Strobe,          // double delta: 2 (E1 - L1) - (E2 - L2), spacings d and 2d
};
Correlator correlator_from_string(const std::string& name);  // "el" | "strobe"
const char* to_string(Correlator c);

enum class EnvelopeBound { InPhase, OutOfPhase };

struct ReceiverConfig {
  Correlator correlator = Correlator::Strobe;
  double spacing_chips = 0.2;
  double attenuation_db = 6.0;  // reflection power below the direct signal
  double bandwidth_mhz = 0.0;   // two-sided front-end bandwidth; 0 = infinite
  EnvelopeBound bound = EnvelopeBound::InPhase;
  Signal signal = Signal::L1CA;  // chip rate and chip shape (spacing is in its chips)

  double alpha() const;  // amplitude ratio 10^(-dB/20)
};

// Correlation function of a signal's spreading code (a random code: chips uncorrelated),
// normalised to 1 at 0, in that signal's chips. Infinite bandwidth: exact, piecewise linear
// (BPSK: the triangle 1 - |tau|; a BOC waveform of k segments: (-1)^j (1 - j/k) at tau = j/k,
// linear between). Band-limited by an ideal filter of two-sided bandwidth B: the inverse Fourier
// transform of the chip shape's power spectrum over |f| <= B/2 (signal_power_spectrum),
// tabulated once.
class CorrelationFunction {
 public:
  explicit CorrelationFunction(double bandwidth_mhz);  // GPS L1 C/A
  CorrelationFunction(Signal signal, double bandwidth_mhz);
  double operator()(double tau_chips) const;
  const SignalSpec& spec() const { return *spec_; }
  double bandwidth_mhz() const { return bandwidth_mhz_; }

 private:
  double ideal(double tau) const;
  const SignalSpec* spec_;
  double bandwidth_mhz_;
  double step_ = 0;
  std::vector<double> table_;  // tau from 0 (symmetric)
};

// Power spectral density of the chip shape of `spec` at frequency x (in units of the chip rate),
// normalised so that its integral over all x is 1: sinc^2(x) for BPSK; for a BOC waveform of k
// segments |sum_i (-1)^i e^{-j 2 pi x i/k}|^2 sinc^2(x/k) / k^2 (= [sin(pi x) tan(pi x/k) /
// (pi x)]^2 for even k); the mixes power-weighted.
double signal_power_spectrum(const SignalSpec& spec, double x);

// The infinite-bandwidth correlation of one BOC waveform of k segments (k = 1: BPSK), exact.
double boc_correlation(int segments, double tau_chips);

// Tracking error in chips for a reflection with coefficient a (= +-alpha) and delay delta
// (chips), solved by bracketing the discriminator's zero crossing and bisection (1e-10 chip).
double tracking_error_chips(const CorrelationFunction& r, Correlator c, double spacing_chips,
                            double a, double delta_chips);

// The envelope tabulated from 0 to `max_delay_chips` for one configuration: a lookup per
// (cell, satellite). Immutable after construction: thread-safe.
class MultipathEnvelope {
 public:
  explicit MultipathEnvelope(const ReceiverConfig& config, double max_delay_chips = 1.5,
                             double step_chips = 0.001);
  // The same with the correlation function of config.signal at config.bandwidth_mhz made by
  // the caller (a band-limited one is a numerical integration: callers tabulating many
  // attenuations of one signal make it once). Throws if it is another signal's or bandwidth's.
  MultipathEnvelope(const ReceiverConfig& config, const CorrelationFunction& correlation,
                    double max_delay_chips = 1.5, double step_chips = 0.001);
  const ReceiverConfig& config() const { return config_; }

  // Code error in metres for an extra path length in metres (linear interpolation); zero beyond
  // the table (the envelope of both discriminators is 0 past 1 + d chips). Metres of the
  // configured signal's chips.
  // Inline: evaluated per (cell, satellite) in the map stage.
  double error_m(double extra_path_m, EnvelopeBound bound) const {
    if (!(extra_path_m > 0)) return 0.0;
    const double x = extra_path_m * cells_per_m_;
    if (!(x < last_cell_)) return 0.0;  // also keeps the cast below defined for huge inputs
    const auto& t = bound == EnvelopeBound::InPhase ? in_phase_m_ : out_phase_m_;
    const auto i = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(i);
    return t[i] + f * (t[i + 1] - t[i]);
  }
  double error_m(double extra_path_m) const { return error_m(extra_path_m, config_.bound); }

  double step_chips() const { return step_; }
  double chip_length_m() const { return chip_m_; }
  const std::vector<double>& in_phase_chips() const { return in_phase_; }
  const std::vector<double>& out_of_phase_chips() const { return out_phase_; }

 private:
  ReceiverConfig config_;
  double step_;
  std::vector<double> in_phase_, out_phase_;
  std::vector<double> in_phase_m_, out_phase_m_;  // the same tables in metres
  double cells_per_m_ = 0, last_cell_ = 0;
  double chip_m_ = kChipLengthM;
};

}  // namespace canyon::receiver
