#pragma once
// What a measurement of limited length sees: a site measured for one session of D seconds at a
// time unknown within the window reports percentiles over that session only. Its expected
// value is the mean, over every session of D seconds that fits in the window, of the session's
// percentile; the percentile pooled over the whole window is another quantity (a 3-hour window
// gathers every bad moment of the sky; a 5-minute session sees one or none of them).

#include <cstddef>
#include <vector>

#include "canyon/core/percentile.hpp"

namespace canyon::validate {

// Per receiver point: the horizontal error of each epoch of the window in time order, NaN
// where the epoch had no fix.
using ErrorSeries = std::vector<double>;

// The percentiles of each session with at least one fix, over every point; their means are
// the predictions (NaN without any such session).
struct SessionPercentiles {
  std::vector<double> p50_each, p95_each;
  std::size_t sessions() const { return p50_each.size(); }
  double p50_m() const { return mean_of(p50_each); }
  double p95_m() const { return mean_of(p95_each); }
};

// Sessions of `epochs_per_session` consecutive epochs (every start in each series; a series
// shorter than that is one session), percentiles by core/percentile.hpp over the session's
// epochs with a fix, averaged over the sessions of every series.
SessionPercentiles session_percentiles(const std::vector<ErrorSeries>& series,
                                       std::size_t epochs_per_session);

// Epochs a session of `session_s` seconds spans at `step_s` between epochs (both ends
// included), at least 1.
std::size_t epochs_per_session(double session_s, double step_s);

}  // namespace canyon::validate
