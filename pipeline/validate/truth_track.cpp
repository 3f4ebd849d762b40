#include "truth_track.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"

namespace canyon::validate {
namespace {

double number_field(const csv::Record& r, std::size_t i, const std::string& path,
                    const char* what) {
  const auto v = i < r.fields.size() ? parse_double(r.fields[i]) : std::nullopt;
  if (!v || !std::isfinite(*v))
    throw InputError(path, r.line,
                     std::string("bad ") + what + " '" +
                         (i < r.fields.size() ? r.fields[i] : std::string()) + "'");
  return *v;
}

// The week that puts `tow` nearest to `reference`.
geo::GpsTime nearest_week(double tow, geo::GpsTime reference) {
  const int w = reference.week();
  geo::GpsTime best = geo::GpsTime::from_week_seconds(w, tow);
  for (int d : {-1, 1}) {
    const geo::GpsTime c = geo::GpsTime::from_week_seconds(w + d, tow);
    if (std::abs(c - reference) < std::abs(best - reference)) best = c;
  }
  return best;
}

}  // namespace

TruthTrack TruthTrack::fixed(const geo::Geodetic& at) {
  TruthTrack t;
  t.positions_.push_back(at);
  return t;
}

TruthTrack TruthTrack::read(const std::string& path, geo::GpsTime recording) {
  csv::Reader reader(path);
  csv::Record r;
  if (!reader.next(r)) throw InputError(path, 0, "empty truth file");
  enum class Layout { Time, WeekTow, Tow, UrbanNav } layout;
  std::size_t lat = 0;
  const bool numeric = parse_double(r.fields.empty() ? "" : r.fields[0]).has_value();
  auto name = [&](std::size_t i) {
    std::string s = i < r.fields.size() ? std::string(trim(r.fields[i])) : "";
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  bool have_row = false;
  if (numeric) {
    if (r.fields.size() != 5)
      throw InputError(path, r.line,
                       "a truth file without a header must have the 5 columns tow,tow,lat,lon,"
                       "height (found " +
                           std::to_string(r.fields.size()) + ")");
    layout = Layout::UrbanNav;
    lat = 2;
    have_row = true;
  } else if (name(0) == "time") {
    layout = Layout::Time, lat = 1;
  } else if (name(0) == "week" && name(1) == "tow") {
    layout = Layout::WeekTow, lat = 2;
  } else if (name(0) == "tow") {
    layout = Layout::Tow, lat = 1;
  } else {
    throw InputError(path, r.line,
                     "expected a header time,lat,lon,height or week,tow,lat,lon,height or "
                     "tow,lat,lon,height (or headerless tow,tow,lat,lon,height rows)");
  }
  if (!numeric && (name(lat) != "lat" || name(lat + 1) != "lon" || name(lat + 2) != "height"))
    throw InputError(path, r.line, "the columns after the time must be lat,lon,height");
  TruthTrack t;
  while (have_row || reader.next(r)) {
    have_row = false;
    geo::GpsTime time;
    switch (layout) {
      case Layout::Time:
        try {
          time = geo::parse_iso8601(r.fields.empty() ? "" : r.fields[0]);
        } catch (const std::exception& e) {
          throw InputError(path, r.line, std::string("bad time: ") + e.what());
        }
        break;
      case Layout::WeekTow: {
        const double week = number_field(r, 0, path, "week");
        const double tow = number_field(r, 1, path, "tow");
        if (week < 0 || week > 9999 || tow < 0 || tow >= geo::kSecondsPerWeek)
          throw InputError(path, r.line, "week or tow out of range");
        time = geo::GpsTime::from_week_seconds(static_cast<int>(week), tow);
        break;
      }
      case Layout::Tow:
      case Layout::UrbanNav: {
        const double tow = number_field(r, 0, path, "tow");
        if (tow < 0 || tow >= geo::kSecondsPerWeek)
          throw InputError(path, r.line, "tow out of range 0-604800");
        time = nearest_week(tow, recording);
        break;
      }
    }
    const double la = number_field(r, lat, path, "lat");
    const double lo = number_field(r, lat + 1, path, "lon");
    const double h = number_field(r, lat + 2, path, "height");
    if (std::abs(la) > 90 || std::abs(lo) > 180 || std::abs(h) > 1e5)
      throw InputError(path, r.line, "lat, lon or height out of range");
    if (!t.times_.empty() && time <= t.times_.back())
      throw InputError(path, r.line, "times must increase");
    t.times_.push_back(time);
    t.positions_.push_back(geo::Geodetic::from_degrees(la, lo, h));
  }
  if (t.times_.empty()) throw InputError(path, 0, "no truth rows");
  return t;
}

std::optional<geo::Geodetic> TruthTrack::at(geo::GpsTime t, double max_gap_s) const {
  if (times_.empty()) return positions_.front();
  const auto it = std::lower_bound(times_.begin(), times_.end(), t);
  if (it == times_.end()) return std::nullopt;
  const std::size_t j = static_cast<std::size_t>(it - times_.begin());
  if (*it == t) return positions_[j];
  if (j == 0) return std::nullopt;
  const double gap = times_[j] - times_[j - 1];
  if (gap > max_gap_s) return std::nullopt;
  const double f = (t - times_[j - 1]) / gap;
  const geo::Geodetic& a = positions_[j - 1];
  const geo::Geodetic& b = positions_[j];
  return geo::Geodetic{a.lat_rad + f * (b.lat_rad - a.lat_rad),
                       a.lon_rad + f * (b.lon_rad - a.lon_rad),
                       a.height_m + f * (b.height_m - a.height_m)};
}

}  // namespace canyon::validate
