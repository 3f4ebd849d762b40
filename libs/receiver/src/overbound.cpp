#include "canyon/receiver/overbound.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <stdexcept>

namespace canyon::receiver {
namespace {

double median_of_sorted(const std::vector<double>& x) {
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// The standard normal's quantile.
double phi_inverse(double p) {
  static const boost::math::normal unit;
  return boost::math::quantile(unit, p);
}

// The same limit, from the Wilson score interval where both counts are large (its difference
// from Clopper-Pearson's is then below 1e-4 of p, and it costs no incomplete beta inversion).
double tail_upper(long k, long n, double confidence) {
  constexpr long kExactBelow = 200;
  if (k < kExactBelow || n - k < kExactBelow) return clopper_pearson_upper(k, n, confidence);
  const double z = phi_inverse(confidence), nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn, z2 = z * z;
  return (p + z2 / (2 * nn) + z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn))) / (1 + z2 / nn);
}

// Upper confidence limits of each sample's tail probability: below[k] for P(X <= x_k)
// (k + 1 samples at or below), above[k] for P(X >= x_k) (n - k samples at or above).
struct Envelope {
  std::vector<double> below, above;
};

Envelope envelope(const std::vector<double>& sorted, double confidence) {
  const long n = static_cast<long>(sorted.size());
  Envelope e;
  e.below.resize(sorted.size());
  e.above.resize(sorted.size());
  for (long k = 0; k < n; ++k) {
    // Ties count together: the probability at x includes every sample equal to it.
    long at_or_below = k + 1;
    while (at_or_below < n && sorted[at_or_below] == sorted[k]) ++at_or_below;
    long at_or_above = n - k;
    for (long j = k - 1; j >= 0 && sorted[j] == sorted[k]; --j) ++at_or_above;
    e.below[k] = tail_upper(at_or_below, n, confidence);
    e.above[k] = tail_upper(at_or_above, n, confidence);
  }
  return e;
}

}  // namespace

double clopper_pearson_upper(long k, long n, double confidence) {
  if (n <= 0 || k < 0 || k > n) throw std::invalid_argument("clopper_pearson_upper: bad counts");
  if (k == n) return 1.0;
  return boost::math::ibeta_inv(static_cast<double>(k + 1), static_cast<double>(n - k), confidence);
}

namespace {

// The smallest sigma for which N(-b_lo, sigma) below and N(b_hi, sigma) above bound the
// envelope at every tail sample; infinity when some sample cannot be bounded at these biases
// (its envelope reaches 1/2 beyond the bias: a Gaussian centred inside it stays below 1/2).
double sigma_for(const std::vector<double>& x, const Envelope& env, double b_lo, double b_hi,
                 double floor) {
  double sigma = floor;
  for (std::size_t k = 0; k < x.size(); ++k) {
    // Below: Phi((x + b_lo) / sigma) >= p  <=>  sigma >= (x + b_lo) / Phi^-1(p), both < 0.
    if (x[k] < -b_lo) {
      if (env.below[k] >= 0.5) return INFINITY;
      sigma = std::max(sigma, (x[k] + b_lo) / phi_inverse(env.below[k]));
    }
    // Above: 1 - Phi((x - b_hi) / sigma) >= q  <=>  sigma >= (x - b_hi) / -Phi^-1(q).
    if (x[k] > b_hi) {
      if (env.above[k] >= 0.5) return INFINITY;
      sigma = std::max(sigma, (x[k] - b_hi) / -phi_inverse(env.above[k]));
    }
  }
  return sigma;
}

}  // namespace

Overbound fit_overbound(std::vector<double> x, const OverboundOptions& o) {
  if (x.size() < 2) throw std::invalid_argument("an overbound needs at least 2 residuals");
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument("a residual is not finite");
  std::sort(x.begin(), x.end());
  const Envelope env = envelope(x, o.confidence);
  const double median = median_of_sorted(x);
  // The core's spread (a Gaussian's interquartile range is 1.349 sigma).
  const double q1 = x[x.size() / 4], q3 = x[(3 * x.size()) / 4];
  const double core = std::max(o.sigma_floor_m, (q3 - q1) / 1.349);
  // The bias: the median's offset, plus what the envelope's margin needs near the centre. Just
  // beyond the median the envelope exceeds the empirical CDF by m = z sqrt(1/4n) (z the
  // confidence's quantile) while a Gaussian centred at the bias gains phi(0) b / sigma over it:
  // a bias of twice m sigma / phi(0) covers the margin there, so sigma is set by the tails and
  // not by sampling noise at the centre. It shrinks as 1/sqrt(n).
  const double z = phi_inverse(o.confidence);
  const double margin =
      2.0 * z * 0.5 / std::sqrt(static_cast<double>(x.size())) / 0.3989422804 * core;
  // One-sided needs a non-negative centre (a residual after the receiver clock's removal can
  // sit below zero): otherwise the bound is two-sided.
  const bool one_sided = o.one_sided && median >= 0;
  Overbound b;
  b.n = static_cast<long>(x.size());
  b.bias_hi_m = (one_sided ? median : std::abs(median)) + margin;
  b.bias_lo_m = one_sided ? 0.0 : b.bias_hi_m;
  b.sigma_m = sigma_for(x, env, b.bias_lo_m, b.bias_hi_m, o.sigma_floor_m);
  if (!std::isfinite(b.sigma_m)) {
    // A sample so lopsided or small that its envelope reaches 1/2 beyond that bias: the bias
    // goes out to the farthest such sample, sigma from the rest.
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!one_sided && x[k] < -b.bias_lo_m && env.below[k] >= 0.5) b.bias_lo_m = -x[k];
      if (x[k] > b.bias_hi_m && env.above[k] >= 0.5) b.bias_hi_m = x[k];
    }
    if (!one_sided) b.bias_lo_m = b.bias_hi_m = std::max(b.bias_lo_m, b.bias_hi_m);
    b.sigma_m = sigma_for(x, env, b.bias_lo_m, b.bias_hi_m, o.sigma_floor_m);
  }
  return b;
}

double overbound_shortfall(std::vector<double> x, const Overbound& b, double confidence) {
  std::sort(x.begin(), x.end());
  const Envelope env = envelope(x, confidence);
  const auto cdf = [&](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  double worst = -1;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < -b.bias_lo_m)
      worst = std::max(worst, env.below[k] - cdf((x[k] + b.bias_lo_m) / b.sigma_m));
    if (x[k] > b.bias_hi_m)
      worst = std::max(worst, env.above[k] - (1 - cdf((x[k] - b.bias_hi_m) / b.sigma_m)));
  }
  return worst;
}

}  // namespace canyon::receiver
