#pragma once
// Percentiles by linear interpolation between order statistics (Hyndman and Fan's type 7, as
// numpy's and R's default): what `canyon validate` reports for a site and the map stores per
// cell, so the two compare like with like.

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace canyon {

// q in [0, 1] of values already sorted ascending; NaN when empty.
template <class T>
double percentile_of_sorted(std::span<const T> sorted, double q) {
  if (sorted.empty()) return NAN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double a = sorted[lo], b = sorted[hi];
  return a + (h - static_cast<double>(lo)) * (b - a);
}

template <class T>
double percentile(std::vector<T> v, double q) {
  std::sort(v.begin(), v.end());
  return percentile_of_sorted(std::span<const T>(v), q);
}

}  // namespace canyon
