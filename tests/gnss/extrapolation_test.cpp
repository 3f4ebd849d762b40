// Broadcast records propagated past their validity (NavigationSet extrapolation), checked
// against the IGS final orbit of the same day, an independent product.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/sp3.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

namespace {

NavigationSet records_before(const std::string& path, geo::GpsTime cutoff, double hours) {
  RinexNavFile f = read_rinex_nav(path);
  std::vector<Ephemeris> kept;
  for (auto& r : f.records)
    if (reference_epoch(r) < cutoff) kept.push_back(std::move(r));
  NavigationSet nav;
  nav.set_extrapolation_hours(hours);
  nav.add(std::move(kept), path);
  nav.finalize();
  return nav;
}

}  // namespace

// The 2010-07-01 file's records before 06:00, at 12:00 (6-8 h past the latest of them): off by
// default; with extrapolation every healthy GPS satellite is there, labelled, with its age, and
// a few hundred metres off the IGS final orbit. Bound: 500 m median, 1.5 km max, from
// bench/forecast_study.cpp's measurement (170 m median, 476 m max over 12-13 h) with margin;
// the broadcast-to-SP3 baseline itself is ~2 m (PreciseOrbit.BroadcastGpsAgreesWithIgsFinal).
TEST(Extrapolation, OffByDefaultAndHundredsOfMetresAfterHours) {
  const Sp3File sp3 = read_sp3(test::shared("gnss/igs15904.sp3"));
  const geo::GpsTime day = sp3.epochs.front();
  const std::string path = test::shared("gnss/brdc1820.10n");
  const NavigationSet off = records_before(path, day + 6 * 3600.0, 0.0);
  const NavigationSet on = records_before(path, day + 6 * 3600.0, 24.0);
  const geo::GpsTime t = day + 12 * 3600.0;
  std::vector<double> diffs;
  for (const auto& [sat, samples] : sp3.samples) {
    EXPECT_FALSE(off.select(sat, t)) << sat.to_string();
    const auto sample = std::find_if(samples.begin(), samples.end(),
                                     [&](const Sp3Sample& s) { return s.time == t; });
    if (sample == samples.end()) continue;
    const auto chosen = on.select(sat, t);
    if (!chosen) continue;
    EXPECT_EQ(chosen->source, OrbitSource::Extrapolated);
    EXPECT_GT(chosen->age_s, 4 * 3600.0);  // past every record's 2 h validity (toe <= 05:59)
    EXPECT_LE(chosen->age_s, 12 * 3600.0);
    diffs.push_back((evaluate(*chosen->record, t).position - sample->position).norm());
  }
  ASSERT_GE(diffs.size(), 29u);  // every healthy GPS satellite of the day but PRN 01
  std::sort(diffs.begin(), diffs.end());
  EXPECT_LT(diffs[diffs.size() / 2], 500.0);
  EXPECT_LT(diffs.back(), 1500.0);
  EXPECT_GT(diffs[diffs.size() / 2], 10.0);  // it is a forecast: far beyond the 2 m baseline
  EXPECT_NE(off.unavailable_reason(SatelliteId{System::GPS, 5}, t).find("extrapolation is off"),
            std::string::npos);
}

// Screening applies: the file's bogus "healthy" PRN 01 record (06:00, ~20,000 km off) is not
// propagated into the next day, and the reason says it was screened.
TEST(Extrapolation, ScreenedRecordsAreNotPropagated) {
  NavigationSet nav;
  nav.set_extrapolation_hours(36.0);
  const std::string path = test::shared("gnss/brdc1820.10n");
  const geo::GpsTime t = geo::parse_iso8601("2010-07-02T12:00:00 GPST");
  load_nav_file(nav, path, t);
  nav.finalize();
  const SatelliteId g01{System::GPS, 1};
  EXPECT_FALSE(nav.select(g01, t));
  EXPECT_NE(nav.unavailable_reason(g01, t).find("screened out"), std::string::npos);
  const auto g05 = nav.select(SatelliteId{System::GPS, 5}, t);
  ASSERT_TRUE(g05);
  EXPECT_EQ(g05->source, OrbitSource::Extrapolated);
}

// GLONASS is integrated, not evaluated in closed form: refused beyond its stated bound; SBAS
// never. Galileo and BeiDou, Keplerian, are extrapolated like GPS.
TEST(Extrapolation, GlonassBoundAndSbasNever) {
  NavigationSet nav;
  nav.set_extrapolation_hours(36.0);
  const std::string path = test::shared("gnss/BRDM00DLR_S_20261170000_01D_MN.rnx.gz");
  const geo::GpsTime t = geo::parse_iso8601("2026-04-28T12:00:00Z");
  load_nav_file(nav, path, t);
  nav.finalize();
  std::map<System, int> extrapolated;
  for (const SatelliteId& sat : nav.satellites()) {
    const auto chosen = nav.select(sat, t);
    if (!chosen) continue;
    EXPECT_EQ(chosen->source, OrbitSource::Extrapolated) << sat.to_string();
    ++extrapolated[sat.system];
  }
  EXPECT_GE(extrapolated[System::GPS], 28);
  EXPECT_GE(extrapolated[System::Galileo], 20);
  EXPECT_GE(extrapolated[System::BeiDou], 30);
  EXPECT_EQ(extrapolated.count(System::GLONASS), 0u);
  EXPECT_EQ(extrapolated.count(System::SBAS), 0u);
  EXPECT_NE(nav.unavailable_reason(SatelliteId{System::GLONASS, 5}, t)
                .find("and the 4.00 h extrapolation limit"),
            std::string::npos);
  // At the end of the file's day, within the bound, GLONASS is extrapolated too.
  const geo::GpsTime late = geo::parse_iso8601("2026-04-28T01:00:00Z");
  int glonass = 0;
  for (const SatelliteId& sat : nav.satellites()) {
    const auto chosen = nav.select(sat, late);
    if (sat.system == System::GLONASS && chosen) {
      ++glonass;
      EXPECT_LE(chosen->age_s, NavigationSet::kGlonassExtrapolationLimit);
    }
  }
  EXPECT_GE(glonass, 15);
}
