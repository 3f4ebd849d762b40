#include "canyon/receiver/envelope.hpp"

#include <cmath>
#include <exception>
#include <stdexcept>

namespace canyon::receiver {
namespace {

// Discriminator output for the composite correlation at replica offset tau (chips). Positive
// when the replica is late (tau > 0) for a clean signal, so the stable tracking point is a
// zero crossing with positive slope.
double discriminator(const CorrelationFunction& r, Correlator c, double d, double a, double delta,
                     double tau) {
  auto composite = [&](double x) { return r(x) + a * r(x - delta); };
  switch (c) {
    case Correlator::EarlyMinusLate:
      return composite(tau - d / 2) - composite(tau + d / 2);
    case Correlator::Strobe:
      return 2 * (composite(tau - d / 2) - composite(tau + d / 2)) -
             (composite(tau - d) - composite(tau + d));
  }
  return 0;
}

}  // namespace

Correlator correlator_from_string(const std::string& name) {
  if (name == "el" || name == "early-minus-late" || name == "narrow")
    return Correlator::EarlyMinusLate;
  if (name == "strobe" || name == "double-delta") return Correlator::Strobe;
  throw std::invalid_argument("unknown correlator '" + name + "' (el, strobe)");
}

const char* to_string(Correlator c) {
  return c == Correlator::EarlyMinusLate ? "el" : "strobe";
}

double ReceiverConfig::alpha() const {
  return std::pow(10.0, -attenuation_db / 20.0);
}

double tracking_error_chips(const CorrelationFunction& r, Correlator c, double d, double a,
                            double delta) {
  // Scan outwards from tau = 0 for the nearest sign change with positive slope (the stable lock
  // point a DLL started at the true delay converges to), late side first at each step, then
  // bisect. Each scan point is evaluated once and carried to the next step (the step's inner
  // end is the previous step's outer end): half the evaluations of testing each step afresh,
  // and the same points, so the same answer.
  const double step = std::min(d, 0.05) / 50.0;
  auto f = [&](double tau) { return discriminator(r, c, d, a, delta, tau); };
  const double f0 = f(0.0);
  if (f0 == 0.0) return 0.0;
  const auto bisect = [&](double lo, double hi) {
    for (int it = 0; it < 100 && hi - lo > 1e-11; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (f(mid) <= 0) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  double late_inner = f0, early_inner = f0;  // f(+k step), f(-k step)
  for (int k = 0; k * step < 1.0; ++k) {
    const double inner = k * step, outer = (k + 1) * step;
    const double late_outer = f(outer);
    if (late_inner <= 0 && late_outer > 0) return bisect(inner, outer);  // negative -> positive
    const double early_outer = f(-outer);
    if (early_outer <= 0 && early_inner > 0) return bisect(-outer, -inner);
    late_inner = late_outer;
    early_inner = early_outer;
  }
  throw std::runtime_error("discriminator has no stable zero crossing within 1 chip");
}

MultipathEnvelope::MultipathEnvelope(const ReceiverConfig& config, double max_delay, double step)
    : MultipathEnvelope(config, CorrelationFunction(config.signal, config.bandwidth_mhz), max_delay,
                        step) {}

MultipathEnvelope::MultipathEnvelope(const ReceiverConfig& config, const CorrelationFunction& r,
                                     double max_delay, double step)
    : config_(config), step_(step) {
  if (!(config.spacing_chips > 0 && config.spacing_chips <= 1.0)) {
    throw std::invalid_argument("correlator spacing must be in (0, 1] chip");
  }
  if (&r.spec() != &signal_spec(config.signal) || r.bandwidth_mhz() != config.bandwidth_mhz) {
    throw std::invalid_argument(
        "multipath envelope: the correlation function is not that of the configured signal "
        "and bandwidth");
  }
  const double alpha = config.alpha();
  const int n = static_cast<int>(std::round(max_delay / step)) + 1;
  in_phase_.resize(static_cast<std::size_t>(n));
  out_phase_.resize(static_cast<std::size_t>(n));
  // Each delay's zero crossings are independent solves (thousands per envelope, hundreds of
  // envelopes for a Fresnel receiver): in parallel, each written to its own slot, so the
  // tables are the same whatever the threads. (Inside an outer parallel region, one thread.)
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 64)
  for (int i = 0; i < n; ++i) {
    try {
      const double delta = i * step;
      in_phase_[static_cast<std::size_t>(i)] =
          tracking_error_chips(r, config.correlator, config.spacing_chips, alpha, delta);
      out_phase_[static_cast<std::size_t>(i)] =
          tracking_error_chips(r, config.correlator, config.spacing_chips, -alpha, delta);
    } catch (...) {
#pragma omp critical(canyon_envelope_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  // error_m() reads metres: the tables once more, scaled. The C/A chip as canyon has always
  // rounded it (to the millimetre: 1e-6 relative), so the paper's maps stay bit for bit.
  const double chip_m =
      config.signal == Signal::L1CA ? kChipLengthM : receiver::chip_length_m(config.signal);
  chip_m_ = chip_m;
  const auto in_metres = [chip_m](const std::vector<double>& chips) {
    std::vector<double> m;
    for (double c : chips) m.push_back(c * chip_m);
    return m;
  };
  in_phase_m_ = in_metres(in_phase_);
  out_phase_m_ = in_metres(out_phase_);
  cells_per_m_ = 1.0 / (chip_m * step_);
  last_cell_ = static_cast<double>(n - 1);
}

}  // namespace canyon::receiver
