#include "canyon/geo/time.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace canyon::geo {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
constexpr std::int64_t kNsPerDay = 86400 * kNsPerSecond;
constexpr std::int64_t kNsPerWeek = 7 * kNsPerDay;

// Days from 1970-01-01 to the civil date (proleptic Gregorian).
std::int64_t days_from_civil(int y, int m, int d) {
  using namespace std::chrono;
  return sys_days(year{y} / month{static_cast<unsigned>(m)} / day{static_cast<unsigned>(d)})
      .time_since_epoch()
      .count();
}

const std::int64_t kGpsEpochDays = days_from_civil(1980, 1, 6);

// Dates (UTC, 00:00) from which GPST - UTC takes the given value. Source: IERS Bulletin C
// (TAI - UTC) minus 19 s. Extend it when the IERS announces a leap second (none since 2017).
struct LeapEntry {
  int year, month, day, gpst_minus_utc;
};
constexpr std::array<LeapEntry, 18> kLeapTable{{
    {1981, 7, 1, 1},
    {1982, 7, 1, 2},
    {1983, 7, 1, 3},
    {1985, 7, 1, 4},
    {1988, 1, 1, 5},
    {1990, 1, 1, 6},
    {1991, 1, 1, 7},
    {1992, 7, 1, 8},
    {1993, 7, 1, 9},
    {1994, 7, 1, 10},
    {1996, 1, 1, 11},
    {1997, 7, 1, 12},
    {1999, 1, 1, 13},
    {2006, 1, 1, 14},
    {2009, 1, 1, 15},
    {2012, 7, 1, 16},
    {2015, 7, 1, 17},
    {2017, 1, 1, 18},
}};

int leap_for_day(std::int64_t days_since_1970) {
  int leap = 0;
  for (const auto& e : kLeapTable) {
    if (days_since_1970 >= days_from_civil(e.year, e.month, e.day)) leap = e.gpst_minus_utc;
  }
  return leap;
}

// True if a leap second is inserted at the end of this UTC day.
bool leap_second_at_end_of(std::int64_t days_since_1970) {
  return leap_for_day(days_since_1970 + 1) > leap_for_day(days_since_1970);
}

int days_in_month(int y, int m) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return (m == 2 && leap) ? 29 : kDays[m - 1];
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

// Nanoseconds of the scale's own "calendar clock" since the GPS epoch date, ignoring leaps.
std::int64_t civil_ns(const CivilTime& c) {
  const std::int64_t days = days_from_civil(c.year, c.month, c.day) - kGpsEpochDays;
  const auto sec_ns = static_cast<std::int64_t>(std::llround(c.second * 1e9));
  return days * kNsPerDay + (c.hour * 3600LL + c.minute * 60LL) * kNsPerSecond + sec_ns;
}

CivilTime civil_from_ns(std::int64_t ns) {
  const std::int64_t day_count = floor_div(ns, kNsPerDay);
  const std::int64_t in_day = ns - day_count * kNsPerDay;
  using namespace std::chrono;
  const year_month_day ymd{sys_days{std::chrono::days{day_count + kGpsEpochDays}}};
  CivilTime c;
  c.year = static_cast<int>(ymd.year());
  c.month = static_cast<int>(static_cast<unsigned>(ymd.month()));
  c.day = static_cast<int>(static_cast<unsigned>(ymd.day()));
  const std::int64_t whole = in_day / kNsPerSecond;
  c.hour = static_cast<int>(whole / 3600);
  c.minute = static_cast<int>((whole % 3600) / 60);
  c.second = static_cast<double>(whole % 60) + static_cast<double>(in_day % kNsPerSecond) * 1e-9;
  return c;
}

void validate(const CivilTime& c, TimeScale scale) {
  if (c.month < 1 || c.month > 12) throw std::invalid_argument("month out of range 1-12");
  if (c.day < 1 || c.day > days_in_month(c.year, c.month))
    throw std::invalid_argument("day out of range for the month");
  if (c.hour < 0 || c.hour > 23) throw std::invalid_argument("hour out of range 0-23");
  if (c.minute < 0 || c.minute > 59) throw std::invalid_argument("minute out of range 0-59");
  if (!(c.second >= 0.0) || c.second >= 61.0)
    throw std::invalid_argument("second out of range 0-60");
  if (c.second >= 60.0) {
    const bool ok = scale == TimeScale::UTC && c.hour == 23 && c.minute == 59 &&
                    leap_second_at_end_of(days_from_civil(c.year, c.month, c.day));
    if (!ok) throw std::invalid_argument("second 60 is only valid at a UTC leap second");
  }
  if (c.year < 1980 || (c.year == 1980 && c.month == 1 && c.day < 6))
    throw std::out_of_range("time before the GPS epoch (1980-01-06) is not supported");
  if (c.year > 2200) throw std::out_of_range("year beyond 2200 is not supported");
}

}  // namespace

std::string_view to_string(TimeScale scale) {
  switch (scale) {
    case TimeScale::GPST:
      return "GPST";
    case TimeScale::UTC:
      return "UTC";
    case TimeScale::TAI:
      return "TAI";
    case TimeScale::GST:
      return "GST";
    case TimeScale::BDT:
      return "BDT";
    case TimeScale::QZSST:
      return "QZSST";
    case TimeScale::IRNSST:
      return "IRNSST";
    case TimeScale::GLONASST:
      return "GLONASST";
  }
  return "?";
}

// Nanoseconds in an int64 span +-292 years; accept +-280 years of 1980 so sums stay in range.
constexpr double kMaxAbsSeconds = 280.0 * 365.25 * 86400.0;

GpsTime GpsTime::from_seconds(double seconds_since_epoch) {
  if (!(std::abs(seconds_since_epoch) <= kMaxAbsSeconds)) {
    throw std::out_of_range("time " + std::to_string(seconds_since_epoch) +
                            " s from the GPS epoch is outside +-280 years");
  }
  return GpsTime(static_cast<std::int64_t>(std::llround(seconds_since_epoch * 1e9)));
}

GpsTime GpsTime::from_week_seconds(int week, double seconds_of_week) {
  // Checked in seconds (double) first: the product in int64 nanoseconds overflows (undefined
  // behaviour) past week ~15,250 (found by fuzzing).
  const double total = static_cast<double>(week) * 604800.0 + seconds_of_week;
  if (!(std::abs(total) <= kMaxAbsSeconds)) {
    throw std::out_of_range("GPS week " + std::to_string(week) + " + " +
                            std::to_string(seconds_of_week) + " s is outside +-280 years of 1980");
  }
  return GpsTime(week * kNsPerWeek +
                 static_cast<std::int64_t>(std::llround(seconds_of_week * 1e9)));
}

int GpsTime::week() const {
  return static_cast<int>(floor_div(ns_, kNsPerWeek));
}

double GpsTime::seconds_of_week() const {
  return static_cast<double>(ns_ - floor_div(ns_, kNsPerWeek) * kNsPerWeek) * 1e-9;
}

GpsTime GpsTime::operator+(double seconds) const {
  return GpsTime(ns_ + static_cast<std::int64_t>(std::llround(seconds * 1e9)));
}

int gpst_minus_utc(const CivilTime& utc) {
  if (utc.year < 1980) throw std::out_of_range("time before the GPS epoch");
  return leap_for_day(days_from_civil(utc.year, utc.month, utc.day));
}

int gpst_minus_utc(GpsTime t) {
  // A new offset takes effect at UTC 00:00 of its day, i.e. at GPST = that midnight + offset.
  int leap = 0;
  for (const auto& e : kLeapTable) {
    const std::int64_t change_gpst =
        (days_from_civil(e.year, e.month, e.day) - kGpsEpochDays) * kNsPerDay +
        e.gpst_minus_utc * kNsPerSecond;
    if (t.ns() >= change_gpst) leap = e.gpst_minus_utc;
  }
  return leap;
}

double offset_from_gpst(TimeScale scale, GpsTime t) {
  switch (scale) {
    case TimeScale::GPST:
    case TimeScale::GST:
    case TimeScale::QZSST:
    case TimeScale::IRNSST:
      return 0.0;
    case TimeScale::TAI:
      return 19.0;
    case TimeScale::BDT:
      return kBdtMinusGpst;
    case TimeScale::UTC:
      return -gpst_minus_utc(t);
    case TimeScale::GLONASST:
      return -gpst_minus_utc(t) + 3 * 3600.0;
  }
  return 0.0;
}

GpsTime to_gps_time(const CivilTime& c, TimeScale scale) {
  if (scale == TimeScale::GLONASST) {
    // GLONASS time is UTC(SU) + 3 h: convert to a UTC civil time first.
    validate(c, TimeScale::GPST);
    CivilTime utc = civil_from_ns(civil_ns(c) - 3 * 3600 * kNsPerSecond);
    return to_gps_time(utc, TimeScale::UTC);
  }
  validate(c, scale);
  const std::int64_t ns = civil_ns(c);
  switch (scale) {
    case TimeScale::UTC:
      return GpsTime::from_ns(ns + gpst_minus_utc(c) * kNsPerSecond);
    case TimeScale::TAI:
      return GpsTime::from_ns(ns - 19 * kNsPerSecond);
    case TimeScale::BDT:
      return GpsTime::from_ns(ns + 14 * kNsPerSecond);
    default:
      return GpsTime::from_ns(ns);
  }
}

CivilTime to_civil(GpsTime t, TimeScale scale) {
  switch (scale) {
    case TimeScale::UTC: {
      const int leap = gpst_minus_utc(t);
      // The inserted second 23:59:60 is the GPST second just before the new offset applies.
      if (gpst_minus_utc(t + 1.0) > leap) {
        CivilTime c = civil_from_ns(t.ns() - (leap + 1) * kNsPerSecond);
        c.second += 1.0;  // 59.x -> 60.x
        return c;
      }
      return civil_from_ns(t.ns() - leap * kNsPerSecond);
    }
    case TimeScale::GLONASST: {
      const int leap = gpst_minus_utc(t);
      return civil_from_ns(t.ns() - leap * kNsPerSecond + 3 * 3600 * kNsPerSecond);
    }
    case TimeScale::TAI:
      return civil_from_ns(t.ns() + 19 * kNsPerSecond);
    case TimeScale::BDT:
      return civil_from_ns(t.ns() - 14 * kNsPerSecond);
    default:
      return civil_from_ns(t.ns());
  }
}

int bdt_week(GpsTime t) {
  return (t + kBdtMinusGpst).week() - kBdtWeekOffset;
}
int gst_week(GpsTime t) {
  return t.week() - kGstWeekOffset;
}

std::string format_iso8601(GpsTime t, TimeScale scale) {
  const CivilTime c = to_civil(t, scale);
  const double whole = std::floor(c.second);
  char frac[16] = "";
  const long nanos = std::lround((c.second - whole) * 1e9);
  if (nanos != 0) {
    std::snprintf(frac, sizeof frac, ".%09ld", nanos);
    for (int i = static_cast<int>(std::char_traits<char>::length(frac)) - 1; frac[i] == '0'; --i)
      frac[i] = '\0';
  }
  char out[80];
  std::snprintf(out, sizeof out, "%04d-%02d-%02dT%02d:%02d:%02d%s", c.year, c.month, c.day, c.hour,
                c.minute, static_cast<int>(whole), frac);
  std::string s(out);
  if (scale == TimeScale::UTC) {
    s += "Z";
  } else {
    s += " ";
    s += to_string(scale);
  }
  return s;
}

}  // namespace canyon::geo
