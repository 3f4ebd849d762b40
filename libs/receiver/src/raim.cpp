#include "canyon/receiver/raim.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace canyon::receiver {

namespace {

// Regularised upper incomplete gamma Q(a, x): a series for P = 1 - Q below a + 1, Lentz's
// continued fraction above (both to 1e-15 relative).
double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefix);
  }
  constexpr double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, f = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return std::exp(log_prefix) * f;
}

}  // namespace

double chi2_threshold(double p, int dof) {
  if (dof < 1 || !(p > 0 && p < 1)) throw std::invalid_argument("chi2_threshold: bad arguments");
  // P(chi2_k > x) = Q(k/2, x/2), decreasing in x: bisection.
  double lo = 0, hi = 10.0 * dof + 100;
  while (gamma_q(0.5 * dof, 0.5 * hi) > p) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gamma_q(0.5 * dof, 0.5 * mid) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RaimFix raim_fix(const LinearFixer& fixer, std::uint8_t* used, const double* weight,
                 const double* error, const RaimOptions& o) {
  RaimFix out;
  const std::size_t n = fixer.satellites();
  thread_local std::vector<double> residual;
  residual.assign(n, 0.0);
  const double var = o.sigma_m * o.sigma_m;
  for (;;) {
    out.fix = fixer.solve(used, weight, error, true, residual.data());
    if (!out.fix.ok) return out;
    const int dof = out.fix.n_used - out.fix.states;
    if (dof < 1) return out;  // no redundancy: nothing to test
    double sse = 0, worst = -1;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const double q = weight[i] * residual[i] * residual[i];
      sse += q;
      if (q > worst) worst = q, worst_i = i;
    }
    if (sse / var <= chi2_threshold(o.false_alarm, dof)) return out;
    if (dof < 2) {  // detected, but one redundant measurement cannot say which one is bad
      out.alarm = true;
      return out;
    }
    used[worst_i] = 0;
    ++out.excluded;
  }
}

}  // namespace canyon::receiver
