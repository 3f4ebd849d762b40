#pragma once
// Percentiles by linear interpolation between order statistics: Hyndman and Fan's type 7 (as
// numpy's and R's default; what `canyon validate` reports for a site, and the map for epochs
// at their strata's starts) or type 5 (Hazen's midpoint plotting positions: the map's time
// percentiles of epochs placed within their strata, each standing for 1/n of the slot). And the
// plain mean those callers report beside them.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace canyon {

// Where the q-percentile of n sorted values falls: between the order statistics `lo` and `hi`
// (0-based, ascending), at h - lo of the way. One function for every caller, so that a
// percentile found from part of the values (core/top_values.hpp) is the same double.
struct PercentileRank {
  std::size_t lo = 0, hi = 0;
  double h = 0;
};

// Linear: sorted value i at fraction i / (n - 1) (type 7). Midpoint: at (i + 0.5) / n, the
// middle of the i-th of n equal strata (type 5); below the first and above the last middle the
// extreme value holds (a percentile of n values can only lie between them). For n stratified
// samples of a function of time, type 7 puts p95 of 8 epochs near the time's 89th percentile,
// type 5 near its 94th: it reads the epochs as the time shares they sample.
enum class QuantileRule { Linear, Midpoint };

inline PercentileRank percentile_rank(std::size_t n, double q,
                                      QuantileRule rule = QuantileRule::Linear) {
  const double h = rule == QuantileRule::Linear ? q * static_cast<double>(n - 1)
                                                : std::clamp(q * static_cast<double>(n) - 0.5, 0.0,
                                                             static_cast<double>(n - 1));
  const auto lo = static_cast<std::size_t>(std::floor(h));
  return {lo, std::min(lo + 1, n - 1), h};
}

// The interpolation between the order statistics a (at rank.lo) and b (at rank.hi).
inline double interpolate_at(const PercentileRank& rank, double a, double b) {
  return a + (rank.h - static_cast<double>(rank.lo)) * (b - a);
}

// q in [0, 1] of values already sorted ascending; NaN when empty.
template <class T>
double percentile_of_sorted(std::span<const T> sorted, double q,
                            QuantileRule rule = QuantileRule::Linear) {
  if (sorted.empty()) return NAN;
  const PercentileRank r = percentile_rank(sorted.size(), q, rule);
  return interpolate_at(r, sorted[r.lo], sorted[r.hi]);
}

// The arithmetic mean, summed in order; NaN when empty.
inline double mean_of(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

template <class T>
double percentile(std::vector<T> v, double q) {
  std::sort(v.begin(), v.end());
  return percentile_of_sorted(std::span<const T>(v), q);
}

}  // namespace canyon
