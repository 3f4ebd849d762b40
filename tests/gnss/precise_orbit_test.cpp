// Broadcast GPS orbits against the IGS final precise orbit of the same day, an independent
// product. Broadcast SIS errors are ~1-2 m; the comparison also carries the antenna-offset
// (broadcast = antenna phase centre, SP3 = centre of mass, ~1 m) and frame (WGS 84 vs IGS05,
// cm) differences, so the bounds (median < 2.5 m, p95 < 5 m) apply to the raw diff.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/rinex_nav.hpp"
#include "canyon/gnss/sp3.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::gnss;

TEST(PreciseOrbit, BroadcastGpsAgreesWithIgsFinal) {
  const Sp3File sp3 = read_sp3(test::shared("gnss/igs15904.sp3"));
  ASSERT_EQ(sp3.epochs.size(), 96u);
  NavigationSet nav;
  load_nav_file(nav, test::shared("gnss/brdc1820.10n"), sp3.epochs.front());
  nav.finalize();

  std::vector<double> diffs;
  std::size_t satellites_compared = 0;
  for (const auto& [sat, samples] : sp3.samples) {
    bool any = false;
    for (const auto& s : samples) {
      const auto state = nav.state(sat, s.time);
      if (!state) continue;  // unhealthy or outside every record's validity
      diffs.push_back((state->position - s.position).norm());
      any = true;
    }
    satellites_compared += any ? 1 : 0;
  }
  ASSERT_GT(diffs.size(), 2500u);  // 30 healthy satellites x 96 epochs, minus gaps
  EXPECT_GE(satellites_compared, 29u);
  std::sort(diffs.begin(), diffs.end());
  const double median = diffs[diffs.size() / 2];
  const double p95 = diffs[static_cast<std::size_t>(0.95 * static_cast<double>(diffs.size()))];
  std::printf(
      "broadcast vs IGS final: %zu samples, %zu satellites, median %.2f m, p95 %.2f m, "
      "max %.2f m\n",
      diffs.size(), satellites_compared, median, p95, diffs.back());
  RecordProperty("median_m", std::to_string(median));
  RecordProperty("p95_m", std::to_string(p95));
  EXPECT_LT(median, 2.5);
  EXPECT_LT(p95, 5.0);
}

// The shared file's PRN 01 is unhealthy all day except one "healthy" 06:00 record that
// describes another orbit: it must be screened out, so PRN 01 has no usable orbit at all.
TEST(PreciseOrbit, BogusHealthyRecordIsScreenedOut) {
  NavigationSet nav;
  const auto t = geo::parse_iso8601("2010-07-01T06:00:00 GPST");
  load_nav_file(nav, test::shared("gnss/brdc1820.10n"), t);
  nav.finalize();
  const SatelliteId g01{System::GPS, 1};
  ASSERT_EQ(nav.screened().size(), 1u);
  EXPECT_EQ(nav.screened()[0].sat, g01);
  EXPECT_EQ(nav.screened()[0].line, 937);
  for (double dt = -7200; dt <= 7200; dt += 600) {
    EXPECT_FALSE(nav.select(g01, t + dt).has_value()) << dt;
  }
  EXPECT_NE(nav.unavailable_reason(g01, t).find("screened out"), std::string::npos);

  // And the SP3 confirms the record was wrong by thousands of km, not a marginal call.
  const Sp3File sp3 = read_sp3(test::shared("gnss/igs15904.sp3"));
  RinexNavFile raw = read_rinex_nav(test::shared("gnss/brdc1820.10n"));
  const Sp3Sample* truth = nullptr;
  for (const auto& s : sp3.samples.at(g01)) {
    if (s.time == t) truth = &s;
  }
  ASSERT_NE(truth, nullptr);
  bool found = false;
  for (const auto& r : raw.records) {
    if (line_of(r) == 937) {
      EXPECT_GT((evaluate(r, t).position - truth->position).norm(), 1e6);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}
