// Rank agreement against hand-computed values: Spearman with and without ties (average ranks),
// Kendall's tau-b with ties, the Mann-Whitney AUC of the worst sites, bias and RMSE.
#include "rank_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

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

// The 95 % intervals, by hand for the TiesByHand case (r = 4.5 / sqrt(22.5) = 0.948683,
// n = 4: z = atanh r = 1.818446, se = sqrt((1 + r^2/2) / 1) = 1.204159, tanh(z -+ 1.959964 se)
// = -0.494246 and 0.999531; AUC 0.875 of 2 x 2: Hanley-McNeil q1 = A / (2 - A) = 0.777778,
// q2 = 2 A^2 / (1 + A) = 0.816667, var = (A (1 - A) + (q1 - A^2) + (q2 - A^2)) / 4 = 0.0431424;
// on the logit scale: logit 0.875 = ln 7 = 1.945910, s = sqrt(var) / (A (1 - A)) = 1.899039,
// expit(ln 7 -+ 1.959964 s) = 0.144781 and 0.996557).
TEST(RankStatistics, IntervalsByHand) {
  const auto a = agreement({1, 2, 2, 3}, {1, 3, 2, 4});
  EXPECT_NEAR(a.spearman_lo, -0.494246, 1e-6);
  EXPECT_NEAR(a.spearman_hi, 0.999531, 1e-6);
  EXPECT_NEAR(a.auc_lo, 0.144781, 1e-6);
  EXPECT_NEAR(a.auc_hi, 0.996557, 1e-6);
  // Three pairs: no Spearman interval (n - 3 = 0). A perfect ranking: none either (not the
  // point 1 that the formulas degenerate to).
  const auto b = agreement({1, 2, 3}, {1, 3, 2});
  EXPECT_TRUE(std::isnan(b.spearman_lo) && std::isnan(b.spearman_hi));
  const auto c = agreement({1, 2, 3, 4, 5}, {1, 2, 3, 4, 5});
  EXPECT_EQ(c.spearman, 1.0);
  EXPECT_EQ(c.auc_worst, 1.0);
  EXPECT_TRUE(std::isnan(c.spearman_lo) && std::isnan(c.auc_lo) && std::isnan(c.auc_hi));
}

// Coverage, against samples of known population values (independent of the formulas), 4000
// samples each: 19 bivariate normal pairs with Pearson 0.5, whose population Spearman is
// (6 / pi) asin(0.25) = 0.482584; and 6 worst sites among 20 with scores N(d, 1) against N(0, 1)
// for the others, whose population AUC is Phi(d / sqrt 2). A 95 % interval should hold the true
// value in 95 % of samples; the binomial standard error of 4000 samples is 0.35 %. Measured
// here: Spearman 0.960; AUC 0.964 at d = 0 (AUC 0.5), 0.971 at d = 1 (0.760), 0.903 at d = 1.8
// (0.898): with 6 worst sites the interval is slightly wide at middling AUCs and short near
// 0.9. The bounds hold those with room for the seed and fail a wrong standard error (30 % too
// large or small moves a normal interval's coverage to 0.99 or 0.83); the Wald interval on A itself
// covered 0.907 / 0.905 / 0.878 (a separate run of the same design in Python, which is why the
// logit scale is used).
TEST(RankStatistics, IntervalsCoverTheTrueValue) {
  std::mt19937_64 rng(20261223);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr int kSamples = 4000;
  const double rho_s = 6 / M_PI * std::asin(0.25);
  int spearman_in = 0;
  for (int k = 0; k < kSamples; ++k) {
    std::vector<double> x, y;
    for (int i = 0; i < 19; ++i) {
      const double u = normal(rng), v = normal(rng);
      x.push_back(u);
      y.push_back(0.5 * u + std::sqrt(0.75) * v);
    }
    const auto a = agreement(x, y);
    spearman_in += a.spearman_lo <= rho_s && rho_s <= a.spearman_hi;
  }
  const double sc = spearman_in / static_cast<double>(kSamples);
  std::printf("coverage: Spearman %.4f\n", sc);
  EXPECT_NEAR(sc, 0.95, 0.025);
  for (const auto& [d, low, high] :
       {std::tuple{0.0, 0.93, 0.98}, std::tuple{1.0, 0.93, 0.98}, std::tuple{1.8, 0.87, 0.94}}) {
    const double auc = 0.5 * (1 + std::erf(d / 2));  // Phi(d / sqrt 2)
    int auc_in = 0;
    for (int k = 0; k < kSamples; ++k) {
      std::vector<double> p, m;
      for (int i = 0; i < 20; ++i) {
        const bool worst = i < 6;  // ceil(0.3 x 20) = 6 sites measured worst
        p.push_back(normal(rng) + (worst ? d : 0.0));
        m.push_back(worst ? 1.0 : 0.0);
      }
      const auto b = agreement(p, m);
      ASSERT_EQ(b.worst, 6u);
      auc_in += b.auc_lo <= auc && auc <= b.auc_hi;
    }
    const double ac = auc_in / static_cast<double>(kSamples);
    std::printf("coverage: AUC %.3f, %.4f\n", auc, ac);
    EXPECT_GE(ac, low) << "AUC " << auc;
    EXPECT_LE(ac, high) << "AUC " << auc;
  }
}

// A site the model never gives a fix (+infinity) ranks as the worst prediction, ties with
// another such site, and stays out of the bias and RMSE: here the two worst measured sites.
TEST(RankStatistics, NoFixRanksWorstAndHasNoMetres) {
  const std::vector<double> m = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<double> p = {1, 2, 3, 4, 5, 6, 7, 8, INFINITY, INFINITY};
  const auto a = agreement(p, m);
  EXPECT_EQ(a.n, 10u);
  // Ranks of p: 1..8, 9.5, 9.5 against 1..10; their Pearson correlation by hand.
  std::vector<double> rp = {1, 2, 3, 4, 5, 6, 7, 8, 9.5, 9.5}, rm = m;
  double mp = 5.5, sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < 10; ++i)
    sxy += (rp[i] - mp) * (rm[i] - mp), sxx += (rp[i] - mp) * (rp[i] - mp),
        syy += (rm[i] - mp) * (rm[i] - mp);
  EXPECT_NEAR(a.spearman, sxy / std::sqrt(sxx * syy), 1e-12);
  EXPECT_DOUBLE_EQ(a.auc_worst, 1.0);  // the 3 worst (8, inf, inf) above every other
  EXPECT_DOUBLE_EQ(a.bias_m, 0.0);     // the 8 finite pairs agree exactly
  EXPECT_DOUBLE_EQ(a.rmse_m, 0.0);
  // NaN (not predicted) is still left out.
  const auto b = agreement({1, 2, NAN, 4}, {1, 2, 3, 4});
  EXPECT_EQ(b.n, 3u);
}
