#include "canyon/geo/time.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace canyon::geo;

// The GPS epoch and a week/second pair printed in the shared SP3 header
// ("## 1590 345600.00000000" for 2010-07-01 00:00:00 GPST).
TEST(Time, GpsWeekAndSecondsOfWeek) {
  const GpsTime epoch = to_gps_time({1980, 1, 6, 0, 0, 0}, TimeScale::GPST);
  EXPECT_EQ(epoch.ns(), 0);
  const GpsTime t = to_gps_time({2010, 7, 1, 0, 0, 0}, TimeScale::GPST);
  EXPECT_EQ(t.week(), 1590);
  EXPECT_DOUBLE_EQ(t.seconds_of_week(), 345600.0);
  EXPECT_EQ(GpsTime::from_week_seconds(1590, 345600.0), t);
  // 2026-04-27 is GPS week 2416, Monday (the shared BRDM header's week).
  const GpsTime t26 = to_gps_time({2026, 4, 27, 0, 0, 0}, TimeScale::GPST);
  EXPECT_EQ(t26.week(), 2416);
  EXPECT_DOUBLE_EQ(t26.seconds_of_week(), 86400.0);
}

// Leap seconds: 15 s in 2010 (brdc1820.10n header), 18 s since 2017-01-01 (BRDM header).
TEST(Time, LeapSecondTable) {
  EXPECT_EQ(gpst_minus_utc(CivilTime{1980, 1, 6}), 0);
  EXPECT_EQ(gpst_minus_utc(CivilTime{2010, 7, 1}), 15);
  EXPECT_EQ(gpst_minus_utc(CivilTime{2016, 12, 31, 23, 59, 59}), 17);
  EXPECT_EQ(gpst_minus_utc(CivilTime{2017, 1, 1}), 18);
  EXPECT_EQ(gpst_minus_utc(CivilTime{2026, 4, 27}), 18);
  const GpsTime utc_midnight = to_gps_time({2017, 1, 1, 0, 0, 0}, TimeScale::UTC);
  EXPECT_EQ(gpst_minus_utc(utc_midnight), 18);
  EXPECT_EQ(gpst_minus_utc(utc_midnight - 1.5), 17);
}

// The inserted second 2016-12-31T23:59:60Z lies between 23:59:59 and 00:00:00, one second
// each; formatting shows it as :60.
TEST(Time, UtcLeapSecondIsRepresented) {
  const GpsTime before = parse_iso8601("2016-12-31T23:59:59Z");
  const GpsTime leap = parse_iso8601("2016-12-31T23:59:60Z");
  const GpsTime after = parse_iso8601("2017-01-01T00:00:00Z");
  EXPECT_DOUBLE_EQ(leap - before, 1.0);
  EXPECT_DOUBLE_EQ(after - leap, 1.0);
  EXPECT_EQ(format_iso8601(leap), "2016-12-31T23:59:60Z");
  EXPECT_EQ(format_iso8601(leap + 0.5), "2016-12-31T23:59:60.5Z");
  EXPECT_THROW(parse_iso8601("2016-12-30T23:59:60Z"), std::invalid_argument);
}

TEST(Time, UtcGpstConversionRoundTrip) {
  const GpsTime t = parse_iso8601("2026-04-27T12:00:00Z");
  EXPECT_EQ(format_iso8601(t, TimeScale::GPST), "2026-04-27T12:00:18 GPST");
  EXPECT_EQ(format_iso8601(t, TimeScale::UTC), "2026-04-27T12:00:00Z");
  EXPECT_EQ(parse_iso8601("2026-04-27T12:00:18 GPST"), t);
  EXPECT_EQ(parse_iso8601("2026-04-27T12:00:18GPST"), t);
  EXPECT_EQ(parse_iso8601("2026-04-27T20:00:00+08:00"), t);
  EXPECT_EQ(parse_iso8601("2026-04-27T07:00:00-0500"), t);
  EXPECT_EQ(parse_iso8601("2026-04-27 12:00Z"), t);
  EXPECT_DOUBLE_EQ(parse_iso8601("2026-04-27T12:00:00.25Z") - t, 0.25);
}

// BDT = GPST - 14 s, BDT week 0 starts 2006-01-01 00:00:00 UTC; GST week = GPS week - 1024;
// GLONASS time = UTC + 3 h.
TEST(Time, OtherSystemTimeScales) {
  const GpsTime bdt0 = to_gps_time({2006, 1, 1, 0, 0, 0}, TimeScale::BDT);
  EXPECT_EQ(bdt0, to_gps_time({2006, 1, 1, 0, 0, 0}, TimeScale::UTC));
  EXPECT_EQ(bdt_week(bdt0), 0);
  EXPECT_EQ(bdt_week(bdt0 - 1.0), -1);
  EXPECT_EQ(format_iso8601(bdt0, TimeScale::BDT), "2006-01-01T00:00:00 BDT");
  const GpsTime t = parse_iso8601("2026-04-27T00:00:00 GPST");
  EXPECT_EQ(gst_week(t), 2416 - 1024);
  EXPECT_EQ(bdt_week(t), 2416 - 1356);
  EXPECT_DOUBLE_EQ(offset_from_gpst(TimeScale::BDT, t), -14.0);
  EXPECT_EQ(to_gps_time({2026, 4, 27, 3, 0, 0}, TimeScale::GLONASST),
            to_gps_time({2026, 4, 27, 0, 0, 0}, TimeScale::UTC));
  EXPECT_EQ(format_iso8601(t, TimeScale::TAI), "2026-04-27T00:00:19 TAI");
}

TEST(Time, RejectsAmbiguousOrInvalidText) {
  EXPECT_THROW(parse_iso8601("2026-04-27T12:00:00"), std::invalid_argument);  // no scale
  EXPECT_THROW(parse_iso8601("2026-13-01T00:00:00Z"), std::invalid_argument);
  EXPECT_THROW(parse_iso8601("2026-02-29T00:00:00Z"), std::invalid_argument);
  EXPECT_THROW(parse_iso8601("2026-04-27T24:00:00Z"), std::invalid_argument);
  EXPECT_THROW(parse_iso8601("2026-04-27"), std::invalid_argument);
  EXPECT_THROW(parse_iso8601("1979-12-31T00:00:00Z"), std::invalid_argument);
  EXPECT_THROW(parse_iso8601("2026-04-27T12:00:00 XYZ"), std::invalid_argument);
  try {
    parse_iso8601("2026-04-27T12:00:00");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("append 'Z'"), std::string::npos) << e.what();
  }
}
