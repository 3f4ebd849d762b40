#pragma once
// Percentiles by linear interpolation between order statistics (Hyndman and Fan's type 7, as
// numpy's and R's default): what `canyon validate` reports for a site and the map stores per
// cell, so the two compare like with like. And the plain mean those callers report beside them.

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

inline PercentileRank percentile_rank(std::size_t n, double q) {
  const double h = q * static_cast<double>(n - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  return {lo, std::min(lo + 1, n - 1), h};
}

// The interpolation between the order statistics a (at rank.lo) and b (at rank.hi).
inline double interpolate_at(const PercentileRank& rank, double a, double b) {
  return a + (rank.h - static_cast<double>(rank.lo)) * (b - a);
}

// q in [0, 1] of values already sorted ascending; NaN when empty.
template <class T>
double percentile_of_sorted(std::span<const T> sorted, double q) {
  if (sorted.empty()) return NAN;
  const PercentileRank r = percentile_rank(sorted.size(), q);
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
