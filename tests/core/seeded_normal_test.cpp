// Keyed normal draws: reproducible by key, different between keys, and standard normal in
// distribution (moments and tail share of 200,000 draws against N(0, 1)).
#include "canyon/core/seeded_normal.hpp"

#include <gtest/gtest.h>

#include <cmath>

using canyon::combine_key;
using canyon::standard_normal;

TEST(SeededNormal, SameKeySameDrawOtherKeyOtherDraw) {
  const std::uint64_t k = combine_key(combine_key(1, 1700000000000000000ULL), "G05");
  EXPECT_EQ(standard_normal(k), standard_normal(k));
  EXPECT_NE(standard_normal(k),
            standard_normal(combine_key(combine_key(1, 1700000000000000000ULL), "G06")));
  EXPECT_NE(standard_normal(k),
            standard_normal(combine_key(combine_key(2, 1700000000000000000ULL), "G05")));
  EXPECT_NE(combine_key(0, "G05"), combine_key(0, "G5"));
}

// 200,000 draws: the mean's standard error is 1/sqrt(n) = 0.0022, the variance's sqrt(2/n) =
// 0.0032, the share beyond 1.96 has a standard error of 0.0005 around 0.05: 5 standard errors
// each (a failure by chance is below 1e-6).
TEST(SeededNormal, DrawsAreStandardNormal) {
  const int n = 200000;
  double sum = 0, sq = 0, cube = 0;
  int tail = 0;
  for (int i = 0; i < n; ++i) {
    const double x = standard_normal(combine_key(7, static_cast<std::uint64_t>(i)));
    sum += x, sq += x * x, cube += x * x * x;
    tail += std::abs(x) > 1.959963984540054;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5 * 0.0022);
  EXPECT_NEAR(var, 1.0, 5 * 0.0032);
  EXPECT_NEAR(cube / n, 0.0, 5 * std::sqrt(15.0 / n));  // E[x^3] = 0, Var[x^3] = 15
  EXPECT_NEAR(static_cast<double>(tail) / n, 0.05, 5 * 0.0005);
}
