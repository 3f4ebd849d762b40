// Gaussian overbounds of residuals (receiver/overbound.hpp), against independent references:
// the bound is checked sample by sample with std::erfc (overbound_shortfall), its sigma against
// the generating Gaussian's (an exact case: with many samples the bound tends to the true
// sigma), and the Clopper-Pearson limit against its closed form for k = 0, (1 - alpha)^(1/n).
#include "canyon/receiver/overbound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace canyon::receiver;

namespace {

std::vector<double> gaussian(std::size_t n, double mean, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(mean, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = d(rng);
  return x;
}

}  // namespace

TEST(Overbound, ClopperPearsonMatchesItsClosedFormAtZero) {
  // k = 0: the upper limit p solves (1 - p)^n = 1 - confidence.
  for (long n : {10L, 100L, 5000L})
    EXPECT_NEAR(clopper_pearson_upper(0, n, 0.95), 1 - std::pow(0.05, 1.0 / n), 1e-12);
  EXPECT_EQ(clopper_pearson_upper(7, 7, 0.95), 1.0);
  EXPECT_GT(clopper_pearson_upper(50, 100, 0.95), 0.5);
}

TEST(Overbound, AGaussianSampleIsBoundedNearItsOwnSigma) {
  // 200,000 draws of N(0, 2 m): sigma is never below 2 m by more than sampling noise (2 %), and
  // above it by what the farthest samples ask: the farthest of 200,000 lies near 4.5 sigma,
  // and a single sample there only bounds its tail probability by 2.4e-5 (Clopper-Pearson,
  // count 1), z = 4.07: up to ~20 % (this seed's farthest draw, +9.6 m, asks 2.36 m). The bias
  // is the median's offset (~0.007 m) and the centre's margin (0.018 m).
  const auto x = gaussian(200000, 0.0, 2.0, 7);
  const Overbound b = fit_overbound(x);
  EXPECT_GT(b.sigma_m, 2.0 * 0.98);
  EXPECT_LT(b.sigma_m, 2.0 * 1.25);
  EXPECT_LT(b.bias_hi_m, 0.05);
  EXPECT_LE(overbound_shortfall(x, b), 1e-12);
}

TEST(Overbound, SmallSamplesGetWiderBounds) {
  const auto x = gaussian(40, 0.0, 2.0, 11);
  const Overbound b = fit_overbound(x);
  EXPECT_GT(b.sigma_m, 2.0 * 1.15);  // 40 samples cannot support a tight tail
  EXPECT_LE(overbound_shortfall(x, b), 1e-12);
}

TEST(Overbound, HeavyTailsInflateSigmaBeyondTheStandardDeviation) {
  // Laplace (scale 1: standard deviation sqrt 2): its tails are heavier than a Gaussian's of
  // the same spread, so the bound must be wider than the standard deviation.
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> e(1.0);
  std::bernoulli_distribution sign(0.5);
  std::vector<double> x(20000);
  for (double& v : x) v = (sign(rng) ? 1 : -1) * e(rng);
  const Overbound b = fit_overbound(x);
  EXPECT_GT(b.sigma_m, std::sqrt(2.0) * 1.2);
  EXPECT_LE(overbound_shortfall(x, b), 1e-12);
  // A bound 10 % narrower misses some sample: the fit is the smallest that holds.
  Overbound narrower = b;
  narrower.sigma_m *= 0.9;
  EXPECT_GT(overbound_shortfall(x, narrower), 0);
}

TEST(Overbound, NlosIsBoundedWithABiasAboveOnly) {
  // An NLOS residual: extra path (positive, 0..30 m) plus noise. The one-sided bound puts the
  // offset in the bias above and none below; the symmetric bound needs it on both sides.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> extra(0.0, 30.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(5000);
  for (double& v : x) v = extra(rng) + noise(rng);
  const Overbound one = fit_overbound(x, {0.95, true});
  EXPECT_EQ(one.bias_lo_m, 0.0);
  EXPECT_NEAR(one.bias_hi_m, 15.0, 1.5);  // the median of 0..30 m
  EXPECT_LE(overbound_shortfall(x, one), 1e-12);
  const Overbound two = fit_overbound(x);
  EXPECT_EQ(two.bias_lo_m, two.bias_hi_m);
  EXPECT_LE(overbound_shortfall(x, two), 1e-12);
}

TEST(Overbound, BadInputIsRefused) {
  EXPECT_THROW(fit_overbound({1.0}), std::invalid_argument);
  EXPECT_THROW(fit_overbound({1.0, NAN}), std::invalid_argument);
}
