// The ceiling of one session per site against an exact enumeration of every draw, and its
// limits: a prediction that is each site's only session scores 1 in every draw.
#include "session_ceiling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rank_statistics.hpp"

using canyon::validate::agreement;
using canyon::validate::session_ceiling;

TEST(SessionCeiling, OneSessionPerSiteIsTheMeasurement) {
  const std::vector<double> pred{1, 5, 3, 9, 7};
  const std::vector<std::vector<double>> sessions{{1}, {5}, {3}, {9}, {7}};
  const auto c = session_ceiling(pred, sessions, 50, 1);
  EXPECT_EQ(c.sites, 5u);
  EXPECT_DOUBLE_EQ(c.spearman.mean, 1.0);
  EXPECT_DOUBLE_EQ(c.spearman.p05, 1.0);
  EXPECT_DOUBLE_EQ(c.auc_worst.mean, 1.0);
}

TEST(SessionCeiling, MeanOfTheDrawsMatchesTheEnumeration) {
  // Four sites with two or three equally likely sessions each: 2 x 3 x 2 x 3 = 36 outcomes,
  // each scored exactly; the draws' mean Spearman must be their average. Monte Carlo with 4000
  // draws: the standard deviation of one draw's Spearman is <= 1, so the mean's is <= 0.016;
  // the tolerance 0.06 is 3.75 of those. Sites without a prediction or sessions are left out.
  const std::vector<double> pred{2, 4, 5, 8, NAN, 1};
  const std::vector<std::vector<double>> sessions{{1, 6}, {3, 4, 9}, {5, 2}, {7, 8, 0.5}, {3}, {}};
  double sum = 0;
  int outcomes = 0;
  for (double a : sessions[0])
    for (double b : sessions[1])
      for (double c : sessions[2])
        for (double d : sessions[3]) {
          sum += agreement({2, 4, 5, 8}, {a, b, c, d}).spearman;
          ++outcomes;
        }
  ASSERT_EQ(outcomes, 36);
  const auto c = session_ceiling(pred, sessions, 4000, 20261223);
  EXPECT_EQ(c.sites, 4u);
  EXPECT_EQ(c.draws, 4000u);
  EXPECT_NEAR(c.spearman.mean, sum / outcomes, 0.06);
  EXPECT_LT(c.spearman.p05, c.spearman.mean);
  EXPECT_GT(c.spearman.p95, c.spearman.mean);
  // The same seed, the same figures.
  const auto again = session_ceiling(pred, sessions, 4000, 20261223);
  EXPECT_EQ(again.spearman.mean, c.spearman.mean);
  EXPECT_EQ(again.auc_worst.p95, c.auc_worst.p95);
}
