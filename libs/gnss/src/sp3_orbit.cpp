// SP3 samples as an orbit source: Lagrange interpolation of positions over kSp3Window samples,
// linear interpolation of clocks (sp3.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "canyon/gnss/sp3.hpp"

namespace canyon::gnss {
namespace {

// The index of the first sample at or after t.
std::size_t first_at_or_after(const Sp3Track& track, geo::GpsTime t) {
  const auto& s = track.samples;
  return static_cast<std::size_t>(
      std::lower_bound(s.begin(), s.end(), t,
                       [](const Sp3Sample& a, geo::GpsTime x) { return a.time < x; }) -
      s.begin());
}

// The first sample of the window used at t: kSp3Window samples centred on t where the track
// allows, shifted inwards at its ends.
std::size_t window_start(const Sp3Track& track, geo::GpsTime t) {
  const long i = static_cast<long>(first_at_or_after(track, t));
  const long n = static_cast<long>(track.samples.size());
  return static_cast<std::size_t>(std::clamp(i - kSp3Window / 2, 0L, n - kSp3Window));
}

// The two samples around t (lo <= t <= hi), as indices; t within the track.
std::pair<std::size_t, std::size_t> bracket(const Sp3Track& track, geo::GpsTime t) {
  const std::size_t hi = first_at_or_after(track, t);
  if (hi < track.samples.size() && track.samples[hi].time == t) return {hi, hi};
  return {hi - 1, hi};
}

Eigen::Vector3d lagrange(const Sp3Track& track, std::size_t first, geo::GpsTime t) {
  Eigen::Vector3d sum(0, 0, 0);
  const auto& s = track.samples;
  for (int j = 0; j < kSp3Window; ++j) {
    const auto& sj = s[first + static_cast<std::size_t>(j)];
    double w = 1.0;
    for (int m = 0; m < kSp3Window; ++m) {
      if (m == j) continue;
      const auto& sm = s[first + static_cast<std::size_t>(m)];
      w *= (t - sm.time) / (sj.time - sm.time);
    }
    sum += w * sj.position;
  }
  return sum;
}

std::string minutes(double seconds) {
  char out[32];
  std::snprintf(out, sizeof out, "%.0f min", seconds / 60.0);
  return out;
}

}  // namespace

std::optional<std::string> sp3_gap(const Sp3Track& track, geo::GpsTime t) {
  const auto& s = track.samples;
  if (s.size() < static_cast<std::size_t>(kSp3Window))
    return "SP3 has " + std::to_string(s.size()) + " samples of it, fewer than the " +
           std::to_string(kSp3Window) + " the interpolation needs";
  if (t < s.front().time || t > s.back().time) return std::string("outside the SP3's epochs");
  const auto [lo, hi] = bracket(track, t);
  const double around = s[hi].time - s[lo].time;
  if (around > 2 * track.interval_s + 1e-6)
    return "SP3 gap: its samples around this time are " + minutes(around) + " apart (> 2 x " +
           minutes(track.interval_s) + ")";
  const std::size_t first = window_start(track, t);
  const double span = s[first + kSp3Window - 1].time - s[first].time;
  if (span > 12 * track.interval_s + 1e-6)
    return "SP3 gap: its " + std::to_string(kSp3Window) + " samples around this time span " +
           minutes(span) + " (> 12 x " + minutes(track.interval_s) + ")";
  return std::nullopt;
}

bool sp3_predicted(const Sp3Track& track, geo::GpsTime t) {
  if (track.samples.size() < static_cast<std::size_t>(kSp3Window)) return false;  // no window
  const std::size_t first = window_start(track, t);
  for (int j = 0; j < kSp3Window; ++j)
    if (track.samples[first + static_cast<std::size_t>(j)].predicted) return true;
  return false;
}

double sp3_age_s(const Sp3Track& track, geo::GpsTime t, bool predicted) {
  const auto& s = track.samples;
  if (predicted) {
    const auto last =
        std::find_if(s.rbegin(), s.rend(), [](const Sp3Sample& x) { return !x.predicted; });
    return t - (last != s.rend() ? last->time : s.front().time);
  }
  return t - s[bracket(track, t).first].time;
}

SatelliteState interpolate(const Sp3Track& track, geo::GpsTime t) {
  SatelliteState state;
  const std::size_t first = window_start(track, t);
  state.position = lagrange(track, first, t);
  state.velocity = lagrange(track, first, t + 0.5) - lagrange(track, first, t - 0.5);
  const auto [lo, hi] = bracket(track, t);
  const auto& a = track.samples[lo];
  const auto& b = track.samples[hi];
  if (a.clock_s && b.clock_s) {
    const double span = b.time - a.time;
    const double f = span > 0 ? (t - a.time) / span : 0.0;
    state.clock_s = *a.clock_s + f * (*b.clock_s - *a.clock_s);
  } else {
    state.clock_s = std::numeric_limits<double>::quiet_NaN();
  }
  return state;
}

}  // namespace canyon::gnss
