// Horizontal protection levels (receiver/protection_level.hpp) against independent
// references: the closed form of the fault-free level in a symmetric open sky, and, on small
// cases, the integrity-risk equation evaluated with every fault subset solved again here by an
// SVD pseudo-inverse (another decomposition than the library's normal equations).
#include "canyon/receiver/protection_level.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <random>

using namespace canyon::receiver;

namespace {

constexpr double kDeg = M_PI / 180;

// n satellites at one elevation, evenly spaced in azimuth from 0, and one at the zenith.
std::vector<IntegritySignal> ring(int n, double el_deg, double sigma, double bias) {
  std::vector<IntegritySignal> s;
  for (int k = 0; k < n; ++k) s.push_back({2 * M_PI * k / n, el_deg * kDeg, 0, sigma, bias});
  s.push_back({0, 90 * kDeg, 0, sigma, bias});
  return s;
}

// East and north rows of the subset's least-squares projection, by SVD.
std::pair<Eigen::VectorXd, Eigen::VectorXd> svd_rows(const std::vector<IntegritySignal>& s,
                                                     const std::vector<bool>& in) {
  std::map<int, int> clock;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (in[i]) clock.emplace(s[i].system, static_cast<int>(clock.size()));
  const int n = static_cast<int>(s.size()), u = 3 + static_cast<int>(clock.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, u);  // sqrt(W) G, zero rows for those left out
  for (int i = 0; i < n; ++i) {
    if (!in[static_cast<std::size_t>(i)]) continue;
    const auto& x = s[static_cast<std::size_t>(i)];
    const double ce = std::cos(x.el_rad);
    a.row(i) << -ce * std::sin(x.az_rad), -ce * std::cos(x.az_rad), -std::sin(x.el_rad),
        Eigen::RowVectorXd::Zero(u - 3);
    a(i, 3 + clock[x.system]) = 1;
    a.row(i) /= x.sigma_m;
  }
  const Eigen::MatrixXd pinv = a.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::VectorXd e(n), no(n);
  for (int i = 0; i < n; ++i) {
    const double ws = 1 / s[static_cast<std::size_t>(i)].sigma_m;  // S = pinv(sqrt(W) G) sqrt(W)
    e(i) = pinv(0, i) * ws;
    no(i) = pinv(1, i) * ws;
  }
  return {e, no};
}

// The integrity risk of axis q at level L, every fault subset (each satellite; each system
// when there are two or more) solved by svd_rows.
double risk(const std::vector<IntegritySignal>& s, const IntegrityBudget& b, int q, double l) {
  const std::vector<bool> all(s.size(), true);
  const auto r0 = svd_rows(s, all);
  const Eigen::VectorXd& row0 = q == 0 ? r0.first : r0.second;
  const auto sigma_bias = [&](const Eigen::VectorXd& row) {
    double v = 0, bias = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      v += row(static_cast<Eigen::Index>(i)) * row(static_cast<Eigen::Index>(i)) * s[i].sigma_m *
           s[i].sigma_m;
      bias += std::abs(row(static_cast<Eigen::Index>(i))) * s[i].bias_m;
    }
    return std::pair{std::sqrt(v), bias};
  };
  std::vector<std::pair<double, std::vector<bool>>> subsets;
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::vector<bool> in = all;
    in[k] = false;
    subsets.push_back({b.p_sat, in});
  }
  std::map<int, int> systems;
  for (const auto& x : s) ++systems[x.system];
  if (b.p_const > 0 && systems.size() >= 2)
    for (const auto& [sys, count] : systems) {
      std::vector<bool> in(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) in[i] = s[i].system != sys;
      subsets.push_back({b.p_const, in});
    }
  const auto [s0, b0] = sigma_bias(row0);
  double total = 2 * gaussian_tail((l - b0) / s0);
  const double kfa = gaussian_tail_inverse(b.p_fa / (4.0 * static_cast<double>(subsets.size())));
  for (const auto& [p, in] : subsets) {
    const auto rk = svd_rows(s, in);
    const Eigen::VectorXd& row = q == 0 ? rk.first : rk.second;
    const auto [sk, bk] = sigma_bias(row);
    const auto [ss, unused] = sigma_bias(row - row0);
    total += p * gaussian_tail((l - kfa * ss - bk) / sk);
  }
  return total;
}

}  // namespace

TEST(ProtectionLevel, FaultFreeEqualsTheClosedFormInASymmetricSky) {
  // 8 satellites at 30 deg every 45 deg, one at the zenith, sigma 2 m, bias 0.5 m: the
  // horizontal columns are orthogonal to the vertical and clock ones, so each horizontal axis
  // has sigma = 2 / (cos 30 sqrt(8 / 2)), and the bias bound sum |S_i| b = 0.5 * 2 sum |sin a|
  // / (8 cos 30) (east) with sum |sin(k 45 deg)| = 2 + 2 sqrt 2.
  const auto s = ring(8, 30, 2.0, 0.5);
  IntegrityBudget b;
  b.p_sat = b.p_const = 0;
  const ProtectionLevel p = horizontal_protection_level(s, b);
  ASSERT_TRUE(p.available);
  const double sigma = 2.0 / (std::cos(30 * kDeg) * std::sqrt(4.0));
  EXPECT_NEAR(p.sigma_east_m, sigma, 1e-12);
  EXPECT_NEAR(p.sigma_north_m, sigma, 1e-12);
  const double bias = 0.5 * 2 * (2 + 2 * std::sqrt(2.0)) / (8 * std::cos(30 * kDeg));
  const double k = gaussian_tail_inverse(b.p_hmi / 4);
  EXPECT_NEAR(p.hpl_east_m, bias + sigma * k, 1e-5);  // bisection to 1e-6 m
  EXPECT_NEAR(p.hpl_m, std::hypot(p.hpl_east_m, p.hpl_north_m), 1e-12);
  EXPECT_NEAR(p.hpl_ff_m, p.hpl_m, 1e-5);
  EXPECT_EQ(p.modes, 0);
}

TEST(ProtectionLevel, SolutionSeparationSolvesTheRiskEquationOfEverySubset) {
  // Random skies of 7 satellites (one constellation): the library's HPL per axis makes the
  // risk equation, with each subset solved by SVD here, equal the per-axis budget.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> az(0, 2 * M_PI), el(15 * kDeg, 85 * kDeg), sig(0.5, 4.0);
  IntegrityBudget b;
  b.p_const = 0;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<IntegritySignal> s;
    for (int i = 0; i < 7; ++i) s.push_back({az(rng), el(rng), 0, sig(rng), 0.3 * sig(rng)});
    const ProtectionLevel p = horizontal_protection_level(s, b);
    ASSERT_TRUE(p.available) << p.reason;
    EXPECT_EQ(p.modes, 7);
    const double target = b.p_hmi / 2;
    for (int q = 0; q < 2; ++q) {
      const double l = q == 0 ? p.hpl_east_m : p.hpl_north_m;
      EXPECT_NEAR(risk(s, b, q, l) / target, 1.0, 1e-3) << "trial " << trial << " axis " << q;
      EXPECT_GT(risk(s, b, q, 0.98 * l), target);
    }
    EXPECT_GE(p.hpl_m, p.hpl_ff_m);
  }
}

TEST(ProtectionLevel, FewerSatellitesNeverProtectBetter) {
  // Alternating elevations (a single ring without the zenith satellite has its vertical and
  // clock columns collinear: the zenith's fault could not be monitored).
  auto s = ring(8, 30, 2.0, 0.5);
  for (std::size_t k = 1; k < 8; k += 2) s[k].el_rad = 60 * kDeg;
  const IntegrityBudget b;
  const ProtectionLevel full = horizontal_protection_level(s, b);
  auto fewer = s;
  fewer.erase(fewer.begin() + 1);
  const ProtectionLevel less = horizontal_protection_level(fewer, b);
  ASSERT_TRUE(full.available) << full.reason;
  ASSERT_TRUE(less.available) << less.reason;
  EXPECT_GT(less.hpl_m, full.hpl_m);
  // Four satellites of one system: no subset can be solved, the faults cannot be monitored.
  const ProtectionLevel four = horizontal_protection_level(ring(3, 30, 2.0, 0.5), b);
  EXPECT_FALSE(four.available);
  EXPECT_NEAR(four.p_not_monitored, 4 * b.p_sat, 1e-15);
}

TEST(ProtectionLevel, ThreeConstellationsOneOfThemASingleSatellite) {
  // Satellite modes come from a rank-one downdate of the all-in-view solution and constellation
  // modes from their own solve; here each is checked against its subset solved by SVD. System 2
  // has one satellite: its clock absorbs it, so leaving it out must not move the position (the
  // downdate alone would divide by 1 - h = 0). Tolerance: the root is found to 1e-6 m, which
  // moves a risk of ~1e-8 by < 1e-4 of itself at these sigmas.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> az(0, 2 * M_PI), el(10 * kDeg, 85 * kDeg), sig(0.5, 6.0);
  const IntegrityBudget b;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<IntegritySignal> s;
    for (int i = 0; i < 12; ++i)
      s.push_back({az(rng), el(rng), i < 6 ? 0 : i < 11 ? 1 : 2, sig(rng), 0.4 * sig(rng)});
    const ProtectionLevel p = horizontal_protection_level(s, b);
    ASSERT_TRUE(p.available) << p.reason;
    EXPECT_EQ(p.modes, 12 + 3);
    const double target = b.p_hmi / 2;
    for (int q = 0; q < 2; ++q) {
      const double l = q == 0 ? p.hpl_east_m : p.hpl_north_m;
      EXPECT_NEAR(risk(s, b, q, l) / target, 1.0, 1e-4) << "trial " << trial << " axis " << q;
      EXPECT_GT(risk(s, b, q, 0.99 * l), target);
    }
  }
}
