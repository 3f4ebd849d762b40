#pragma once
// GNSS time: one typed instant (GpsTime, integer nanoseconds of GPST since the GPS epoch) and
// conversions from/to the civil calendar in each time scale a navigation file uses.
//
// Offsets (fixed by the systems' ICDs):
//   GST = GPST (Galileo week = GPS week - 1024), QZSST = GPST, IRNSST = GPST,
//   BDT = GPST - 14 s (BDT week 0 began 2006-01-01 00:00:00 UTC = GPS week 1356 + 14 s),
//   TAI = GPST + 19 s, UTC = GPST - leap seconds (table below), GLONASST = UTC(SU) + 3 h.
// The few-nanosecond steering differences (GGTO, UTC(USNO) vs UTC(SU)) are not modelled: they
// move a satellite by micrometres.

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>

namespace canyon::geo {

enum class TimeScale { GPST, UTC, TAI, GST, BDT, QZSST, IRNSST, GLONASST };

std::string_view to_string(TimeScale scale);

inline constexpr double kSecondsPerWeek = 604800.0;
inline constexpr int kBdtWeekOffset = 1356;  // GPS week of BDT week 0
inline constexpr int kGstWeekOffset = 1024;  // GPS week of GST week 0
inline constexpr double kBdtMinusGpst = -14.0;

class GpsTime {
 public:
  constexpr GpsTime() = default;
  static constexpr GpsTime from_ns(std::int64_t ns) { return GpsTime(ns); }
  static GpsTime from_seconds(double seconds_since_epoch);
  static GpsTime from_week_seconds(int week, double seconds_of_week);

  constexpr std::int64_t ns() const { return ns_; }
  double seconds() const { return static_cast<double>(ns_) * 1e-9; }
  int week() const;
  double seconds_of_week() const;

  // Shift by a (possibly fractional) number of seconds, rounded to the nanosecond.
  GpsTime operator+(double seconds) const;
  GpsTime operator-(double seconds) const { return *this + (-seconds); }
  // Difference in seconds; exact to 1 ns.
  double operator-(const GpsTime& other) const {
    return static_cast<double>(ns_ - other.ns_) * 1e-9;
  }
  constexpr auto operator<=>(const GpsTime&) const = default;

 private:
  constexpr explicit GpsTime(std::int64_t ns) : ns_(ns) {}
  std::int64_t ns_ = 0;
};

// A calendar date and time of day in some time scale. `second` may be 60.x only for a UTC
// leap second.
struct CivilTime {
  int year = 1980, month = 1, day = 6, hour = 0, minute = 0;
  double second = 0;
};

// GPST - UTC in whole seconds at a UTC calendar instant (0 before 1981-07-01).
// Throws std::out_of_range before the GPS epoch.
int gpst_minus_utc(const CivilTime& utc);
// GPST - UTC in force at a GPST instant.
int gpst_minus_utc(GpsTime t);

// Civil time in `scale` -> GPST instant. Validates the fields (std::invalid_argument).
GpsTime to_gps_time(const CivilTime& civil, TimeScale scale);
// GPST instant -> civil time in `scale` (UTC leap seconds shown as :60).
CivilTime to_civil(GpsTime t, TimeScale scale);

// Offset of a scale from GPST in seconds at instant t (scale = GPST + offset).
double offset_from_gpst(TimeScale scale, GpsTime t);

// Week numbers of the other systems' continuous weeks.
int bdt_week(GpsTime t);
int gst_week(GpsTime t);

// ISO 8601 with an explicit scale designator, one of:
//   2026-04-27T12:00:00Z, 2026-04-27T12:00:00.5+02:00 (UTC with an offset),
//   2026-04-27T12:00:00 GPST (also GPS, GST, BDT, TAI, UTC suffixes; 'T' may be a blank).
// A time without a designator is rejected: for GNSS work the 18 s UTC/GPST ambiguity matters.
// Throws std::invalid_argument with what is wrong.
GpsTime parse_iso8601(std::string_view text);

// Formats as ISO 8601 in the given scale ("...Z" for UTC, " GPST" etc. otherwise); fractional
// seconds are printed only when non-zero (to the nanosecond, trailing zeros removed).
std::string format_iso8601(GpsTime t, TimeScale scale = TimeScale::UTC);

}  // namespace canyon::geo
