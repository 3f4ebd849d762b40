#include "session_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "canyon/core/percentile.hpp"

namespace canyon::validate {

SessionPercentiles session_percentiles(const std::vector<ErrorSeries>& series,
                                       std::size_t epochs_per_session) {
  SessionPercentiles out;
  std::vector<double> fixes;
  const std::size_t m = std::max<std::size_t>(epochs_per_session, 1);
  for (const ErrorSeries& s : series) {
    const std::size_t len = std::min(m, s.size());
    if (len == 0) continue;
    for (std::size_t start = 0; start + len <= s.size(); ++start) {
      fixes.clear();
      for (std::size_t k = start; k < start + len; ++k) {
        if (!std::isnan(s[k])) fixes.push_back(s[k]);
      }
      if (fixes.empty()) continue;  // the session had no fix: it reports no percentiles
      std::sort(fixes.begin(), fixes.end());
      out.p50_each.push_back(percentile_of_sorted(std::span<const double>(fixes), 0.50));
      out.p95_each.push_back(percentile_of_sorted(std::span<const double>(fixes), 0.95));
    }
  }
  return out;
}

std::size_t epochs_per_session(double session_s, double step_s) {
  // 1e-9: a session of exactly k steps spans k + 1 epochs despite rounding of the ratio.
  return static_cast<std::size_t>(std::floor(session_s / step_s + 1e-9)) + 1;
}

}  // namespace canyon::validate
