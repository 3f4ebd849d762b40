// Session percentiles against hand-computed values: sliding sessions over one error series,
// epochs without a fix, sessions with none, series shorter than a session, several points.
#include "session_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using canyon::validate::epochs_per_session;
using canyon::validate::ErrorSeries;
using canyon::validate::session_percentiles;

TEST(SessionStatistics, SlidingSessionsByHand) {
  // 1..10 in sessions of 3: (1,2,3) ... (8,9,10). The median of each is its middle value,
  // 2..9: mean 5.5. Type 7's p95 of three sorted values a < b < c is b + 0.9 (c - b) = b + 0.9
  // here: mean 6.4.
  const std::vector<ErrorSeries> one{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
  const auto s = session_percentiles(one, 3);
  EXPECT_EQ(s.sessions(), 8u);
  EXPECT_NEAR(s.p50_m(), 5.5, 1e-12);
  EXPECT_NEAR(s.p95_m(), 6.4, 1e-12);
  // One session as long as the series: the percentiles over the whole series (5.5 and 9.55).
  const auto whole = session_percentiles(one, 10);
  EXPECT_EQ(whole.sessions(), 1u);
  EXPECT_NEAR(whole.p50_m(), 5.5, 1e-12);
  EXPECT_NEAR(whole.p95_m(), 9.55, 1e-12);
  // Longer than the series: the same single session.
  EXPECT_NEAR(session_percentiles(one, 50).p95_m(), 9.55, 1e-12);
}

TEST(SessionStatistics, EpochsWithoutAFix) {
  // Sessions of 2 over (4, -, -, 8, 2): (4,-) -> 4; (-,-) has no fix and is not counted;
  // (-,8) -> 8; (8,2): p50 5, p95 2 + 0.95 x 6 = 7.7. Means: p50 (4 + 8 + 5) / 3, p95
  // (4 + 8 + 7.7) / 3.
  const std::vector<ErrorSeries> s{{4, NAN, NAN, 8, 2}};
  const auto r = session_percentiles(s, 2);
  EXPECT_EQ(r.sessions(), 3u);
  EXPECT_NEAR(r.p50_m(), 17.0 / 3, 1e-12);
  EXPECT_NEAR(r.p95_m(), 19.7 / 3, 1e-12);
  const auto none = session_percentiles({{NAN, NAN}}, 2);
  EXPECT_EQ(none.sessions(), 0u);
  EXPECT_TRUE(std::isnan(none.p95_m()));
}

TEST(SessionStatistics, PointsPoolTheirSessions) {
  // Two points, sessions of 1: every epoch is a session; the mean of all five values.
  const auto r = session_percentiles({{1, 2}, {3, 4, 10}}, 1);
  EXPECT_EQ(r.sessions(), 5u);
  EXPECT_NEAR(r.p50_m(), 4.0, 1e-12);
  EXPECT_NEAR(r.p95_m(), 4.0, 1e-12);
}

TEST(SessionStatistics, EpochsASessionSpans) {
  EXPECT_EQ(epochs_per_session(330, 30), 12u);  // 0, 30, ..., 330 s
  EXPECT_EQ(epochs_per_session(330, 60), 6u);   // 0, 60, ..., 300 s
  EXPECT_EQ(epochs_per_session(0.3, 0.1), 4u);  // 0.3 / 0.1 = 2.9999999999999996
  EXPECT_EQ(epochs_per_session(10, 60), 1u);
}
