#pragma once
// The true antenna position over time, from a CSV: with a header `time,lat,lon,height` (time
// ISO 8601 with a scale, e.g. 2020-06-03T03:02:27 GPST) or `week,tow,lat,lon,height` or
// `tow,lat,lon,height` (GPS week and seconds of week; without a week, the week of the
// recording); or headerless `tow,tow,lat,lon,height` rows (the UrbanNav / GraphGNSSLib truth
// layout). Degrees; the height as the caller declares it. Positions between rows are
// interpolated linearly (a receiver moving at street speed moves < 0.1 m off the chord in 1 s).

#include <optional>
#include <string>
#include <vector>

#include "canyon/geo/ellipsoid.hpp"
#include "canyon/geo/time.hpp"

namespace canyon::validate {

class TruthTrack {
 public:
  // `recording` fixes the week of rows that give none. Throws InputError naming the line.
  static TruthTrack read(const std::string& path, geo::GpsTime recording);
  static TruthTrack fixed(const geo::Geodetic& at);

  // The position at t; nullopt outside the rows' span or across a gap over `max_gap_s`.
  std::optional<geo::Geodetic> at(geo::GpsTime t, double max_gap_s) const;
  bool is_static() const { return times_.empty(); }
  std::size_t rows() const { return times_.size(); }

 private:
  std::vector<geo::GpsTime> times_;
  std::vector<geo::Geodetic> positions_;
};

}  // namespace canyon::validate
