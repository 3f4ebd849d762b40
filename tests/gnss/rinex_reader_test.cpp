#include <gtest/gtest.h>

#include <cmath>

#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

// Each record of the RINEX 2 file is 8 lines after an 8-line header.
TEST(RinexNav, Version2RecordCount) {
  const std::string path = test::shared("gnss/brdc1820.10n");
  const RinexNavFile f = read_rinex_nav(path);
  EXPECT_DOUBLE_EQ(f.version, 2.0);
  EXPECT_EQ(f.leap_seconds, 15);
  const std::string text = test::read_text(path);
  const auto lines = std::count(text.begin(), text.end(), '\n');
  EXPECT_EQ(static_cast<long>(f.records.size()), (lines - 8) / 8);
}

// The same day in two formats (RINEX 2 GPS-only and the RINEX 3.04 mixed merge) must give the
// same orbits for the same record: positions agree to 1 mm (both print 12 significant digits).
TEST(RinexNav, Version2AndVersion3AgreeOnTheSameRecords) {
  const RinexNavFile v2 = read_rinex_nav(test::shared("gnss/brdc1170.26n"));
  const RinexNavFile v3 =
      read_rinex_nav(test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz"));
  int matched = 0;
  for (const auto& a : v2.records) {
    const auto& ka = std::get<KeplerEphemeris>(a);
    for (const auto& b : v3.records) {
      const auto* kb = std::get_if<KeplerEphemeris>(&b);
      if (!kb || kb->sat != ka.sat || kb->toe != ka.toe || kb->iode != ka.iode) continue;
      const geo::GpsTime t = ka.toe + 1234.5;
      EXPECT_LT((evaluate(a, t).position - evaluate(b, t).position).norm(), 1e-3);
      EXPECT_NEAR(evaluate(a, t).clock_s, evaluate(b, t).clock_s, 1e-15);
      ++matched;
      break;
    }
  }
  EXPECT_GT(matched, 200);
}

// RINEX 3.02 single-system BeiDou with blank spare fields (HKSC station file).
TEST(RinexNav, Version302BeidouWithBlankSpares) {
  const RinexNavFile f = read_rinex_nav(test::shared("gnss/hksc1180.19b"));
  EXPECT_EQ(f.system, 'C');
  ASSERT_FALSE(f.records.empty());
  for (const auto& r : f.records) {
    const auto& k = std::get<KeplerEphemeris>(r);
    EXPECT_EQ(k.sat.system, System::BeiDou);
    const double radius = evaluate(r, k.toe).position.norm();
    EXPECT_GT(radius, 27.0e6);
    EXPECT_LT(radius, 42.6e6);
  }
  const RinexNavFile g = read_rinex_nav(test::shared("gnss/hksc1180.19n"));
  EXPECT_EQ(g.system, 'G');
  EXPECT_GT(g.records.size(), 100u);
}

// Selection picks the nearest healthy record within its validity and never one outside it.
TEST(RinexNav, SelectionNearestWithinValidity) {
  NavigationSet nav;
  const auto t = geo::parse_iso8601("2026-04-27T12:10:00 GPST");
  load_nav_file(nav, test::shared("gnss/brdc1170.26n"), t);
  nav.finalize();
  const SatelliteId g05{System::GPS, 5};
  const auto chosen = nav.select(g05, t);
  ASSERT_TRUE(chosen);
  const auto& k = std::get<KeplerEphemeris>(*chosen->record);
  EXPECT_LE(std::abs(t - k.toe), 3600.0);  // records every 2 h: the nearest is within 1 h
  // 3 days later nothing is valid, and the reason says so.
  EXPECT_FALSE(nav.select(g05, t + 3 * 86400.0));
  EXPECT_NE(nav.unavailable_reason(g05, t + 3 * 86400.0).find("beyond its validity"),
            std::string::npos);
}
