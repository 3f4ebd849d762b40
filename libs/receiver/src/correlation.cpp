#include <cmath>
#include <complex>
#include <stdexcept>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/receiver/envelope.hpp"

namespace canyon::receiver {
namespace {

constexpr double kTableSpan = 4.0;    // chips; R is ~0 beyond
constexpr double kTableStep = 0.001;  // chips

double sinc2(double x) {
  if (std::abs(x) < 1e-12) return 1.0;
  const double s = std::sin(geo::kPi * x) / (geo::kPi * x);
  return s * s;
}

// |P(x)|^2 of one BOC waveform of k alternating segments, by its defining sum (no removable
// singularities to special-case, unlike the tan form).
double boc_spectrum(int k, double x) {
  if (k == 1) return sinc2(x);
  std::complex<double> sum = 0;
  for (int i = 0; i < k; ++i)
    sum += (i % 2 ? -1.0 : 1.0) * std::polar(1.0, -2 * geo::kPi * x * i / k);
  return std::norm(sum) * sinc2(x / k) / (static_cast<double>(k) * k);
}

}  // namespace

double boc_correlation(int k, double tau) {
  tau = std::abs(tau) * k;  // in segments
  if (!(tau < k)) return 0.0;
  const int j = static_cast<int>(tau);
  const double f = tau - j;
  const auto knot = [k](int n) {
    return (n % 2 ? -1.0 : 1.0) * (1.0 - static_cast<double>(n) / k);
  };
  return knot(j) * (1 - f) + knot(j + 1) * f;
}

double signal_power_spectrum(const SignalSpec& s, double x) {
  double g = (1 - s.weight_b) * boc_spectrum(s.segments_a, x);
  if (s.weight_b > 0) g += s.weight_b * boc_spectrum(s.segments_b, x);
  return g;
}

CorrelationFunction::CorrelationFunction(double bandwidth_mhz)
    : CorrelationFunction(Signal::L1CA, bandwidth_mhz) {}

CorrelationFunction::CorrelationFunction(Signal signal, double bandwidth_mhz)
    : spec_(&signal_spec(signal)), bandwidth_mhz_(bandwidth_mhz) {
  if (bandwidth_mhz < 0) throw std::invalid_argument("bandwidth must be >= 0 (0 = infinite)");
  if (bandwidth_mhz == 0) return;
  // R_B(tau) = integral over |F| <= b/2 of G(F) cos(2 pi F tau) dF, F in chip-rate units,
  // b = B / chip rate, normalised by R_B(0) so the peak is 1 as for the ideal shape.
  // Simpson's rule with 200 panels per chip-rate unit: for |tau| <= 4 chips the cosine's
  // period is >= 1/4, i.e. >= 50 points, and G varies on scales >= 1/k of the chip rate (k <= 12
  // segments: >= 16 points), so the relative quadrature error is ~1e-6 (0.3 mm of C/A code
  // error). cos(2 pi k h tau) comes from a rotation recurrence.
  const double half = 0.5 * bandwidth_mhz / spec_->chip_rate_mhz;
  const int panels = std::max(100, static_cast<int>(std::ceil(half * 100.0)) * 2);
  const double h = half / panels;
  std::vector<double> ws(static_cast<std::size_t>(panels) + 1);
  for (int k = 0; k <= panels; ++k) {
    const double weight = (k == 0 || k == panels) ? 1 : (k % 2 ? 4 : 2);
    ws[static_cast<std::size_t>(k)] = weight * signal_power_spectrum(*spec_, k * h);
  }
  step_ = kTableStep;
  const int n = static_cast<int>(kTableSpan / step_) + 1;
  table_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double theta = 2 * geo::kPi * h * (i * step_);
    const double ct = std::cos(theta), st = std::sin(theta);
    double c = 1, s = 0, sum = 0;
    for (int k = 0; k <= panels; ++k) {
      sum += ws[static_cast<std::size_t>(k)] * c;
      const double next = c * ct - s * st;
      s = s * ct + c * st;
      c = next;
    }
    table_[static_cast<std::size_t>(i)] = 2.0 * sum * h / 3.0;  // both halves of the band
  }
  const double peak = table_[0];
  for (auto& v : table_) v /= peak;
}

double CorrelationFunction::ideal(double tau) const {
  double r = (1 - spec_->weight_b) * boc_correlation(spec_->segments_a, tau);
  if (spec_->weight_b > 0) r += spec_->weight_b * boc_correlation(spec_->segments_b, tau);
  return r;
}

double CorrelationFunction::operator()(double tau) const {
  tau = std::abs(tau);
  if (bandwidth_mhz_ == 0) {
    if (spec_->segments_a == 1 && spec_->weight_b == 0) return tau < 1.0 ? 1.0 - tau : 0.0;
    return ideal(tau);
  }
  const double x = tau / step_;
  const std::size_t i = static_cast<std::size_t>(x);
  if (i + 1 >= table_.size()) return 0.0;
  const double f = x - static_cast<double>(i);
  return table_[i] * (1 - f) + table_[i + 1] * f;
}

}  // namespace canyon::receiver
