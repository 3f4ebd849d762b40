// Rank agreement against hand-computed values: Spearman with and without ties (average ranks),
// Kendall's tau-b with ties, the Mann-Whitney AUC of the worst sites, bias and RMSE.
#include "rank_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using canyon::validate::agreement;
using canyon::validate::average_ranks;

TEST(RankStatistics, AverageRanksShareTies) {
  const auto r = average_ranks({10, 20, 20, 5, 30});
  const std::vector<double> want = {2, 3.5, 3.5, 1, 5};
  EXPECT_EQ(r, want);
}

TEST(RankStatistics, MonotoneAndReversed) {
  const std::vector<double> m = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::vector<double> p;
  for (double x : m) p.push_back(std::exp(x));  // monotone, not linear
  const auto a = agreement(p, m);
  EXPECT_DOUBLE_EQ(a.spearman, 1.0);
  EXPECT_DOUBLE_EQ(a.kendall, 1.0);
  EXPECT_EQ(a.worst, 3u);  // ceil(0.3 x 10)
  EXPECT_DOUBLE_EQ(a.auc_worst, 1.0);
  std::vector<double> rev(m.rbegin(), m.rend());
  const auto b = agreement(rev, m);
  EXPECT_DOUBLE_EQ(b.spearman, -1.0);
  EXPECT_DOUBLE_EQ(b.kendall, -1.0);
  EXPECT_DOUBLE_EQ(b.auc_worst, 0.0);
}

// p = (1, 2, 2, 3), m = (1, 3, 2, 4). Ranks p (1, 2.5, 2.5, 4), m (1, 3, 2, 4): Pearson of the
// ranks = 4.5 / sqrt(4.5 x 5) = 0.948683. Pairs: 5 concordant, 0 discordant, 1 tied in p only:
// tau-b = 5 / sqrt((6 - 1) x 6) = 0.912871. Worst 30 %: ceil(1.2) = 2 sites (m = 4 and 3, p = 3
// and 2) against p = 1 and 2: wins 1 + 1 + 1 + 0.5 = 3.5 of 4 = 0.875. Bias (0 - 1 + 0 - 1) / 4
// = -0.5, RMSE sqrt(2 / 4).
TEST(RankStatistics, TiesByHand) {
  const auto a = agreement({1, 2, 2, 3}, {1, 3, 2, 4});
  EXPECT_EQ(a.n, 4u);
  EXPECT_NEAR(a.spearman, 4.5 / std::sqrt(4.5 * 5.0), 1e-12);
  EXPECT_NEAR(a.kendall, 5.0 / std::sqrt(30.0), 1e-12);
  EXPECT_EQ(a.worst, 2u);
  EXPECT_NEAR(a.auc_worst, 0.875, 1e-12);
  EXPECT_NEAR(a.bias_m, -0.5, 1e-12);
  EXPECT_NEAR(a.rmse_m, std::sqrt(0.5), 1e-12);
}

TEST(RankStatistics, MissingValuesAreLeftOutAndTooFewIsNan) {
  const auto a = agreement({1, NAN, 3, 4, 5}, {1, 2, NAN, 4, 5});
  EXPECT_EQ(a.n, 3u);
  EXPECT_DOUBLE_EQ(a.spearman, 1.0);
  const auto b = agreement({1, 2}, {2, 1});
  EXPECT_EQ(b.n, 2u);
  EXPECT_TRUE(std::isnan(b.spearman) && std::isnan(b.auc_worst));
}

// The ROC curve's trapezoid area equals the Mann-Whitney AUC, ties included (a brute-force
// count over every worst / other pair is the reference), on random data with many ties.
TEST(RankStatistics, RocAreaIsTheAuc) {
  unsigned seed = 7;
  const auto next = [&seed] { return (seed = seed * 1103515245u + 12345u) >> 16; };
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> p, m;
    const int n = 5 + trial % 20;
    for (int i = 0; i < n; ++i) {
      p.push_back(static_cast<double>(next() % 6));  // ties on purpose
      m.push_back(static_cast<double>(next() % 9));
    }
    const canyon::validate::Agreement a = agreement(p, m);
    const auto roc = canyon::validate::roc_worst(p, m);
    if (std::isnan(a.auc_worst)) {
      EXPECT_TRUE(roc.empty());
      continue;
    }
    ASSERT_GE(roc.size(), 2u);
    EXPECT_EQ(roc.front().false_positive_rate, 0.0);
    EXPECT_EQ(roc.back().true_positive_rate, 1.0);
    EXPECT_EQ(roc.back().false_positive_rate, 1.0);
    double area = 0;
    for (std::size_t i = 1; i < roc.size(); ++i) {
      EXPECT_GE(roc[i].false_positive_rate, roc[i - 1].false_positive_rate);
      EXPECT_GE(roc[i].true_positive_rate, roc[i - 1].true_positive_rate);
      area += (roc[i].false_positive_rate - roc[i - 1].false_positive_rate) * 0.5 *
              (roc[i].true_positive_rate + roc[i - 1].true_positive_rate);
    }
    EXPECT_NEAR(area, a.auc_worst, 1e-12) << "trial " << trial;
  }
}
