#include "canyon/receiver/raim.hpp"

#include <vector>

namespace canyon::receiver {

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
