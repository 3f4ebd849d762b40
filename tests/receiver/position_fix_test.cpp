// Least-squares fix: linear checks against (H^T W H)^-1 H^T W, clock absorption, no-fix cases.
#include "canyon/receiver/position_fix.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "canyon/geo/local_frame.hpp"

using namespace canyon;
using namespace canyon::receiver;

namespace {

const geo::Geodetic kTruthGeo = geo::Geodetic::from_degrees(40.7736, -73.9566, 30);

// Satellites at given az/el (degrees) at 20,200 km from the receiver.
std::vector<FixMeasurement> sky(const std::vector<std::pair<double, double>>& az_el,
                                int system = 'G') {
  const geo::EnuFrame frame(kTruthGeo);
  std::vector<FixMeasurement> out;
  for (auto [az, el] : az_el) {
    const double a = az * geo::kDegToRad, e = el * geo::kDegToRad;
    const Eigen::Vector3d enu =
        2.02e7 * Eigen::Vector3d(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
    out.push_back({frame.to_ecef(enu), system, 0.0, 1.0});
  }
  return out;
}

const std::vector<std::pair<double, double>> kSeven = {{0, 80},   {45, 30},  {120, 50}, {200, 20},
                                                       {260, 60}, {310, 35}, {160, 15}};

}  // namespace

// One satellite biased by b: the position error is b times column i of (H^T W H)^-1 H^T W (the
// linearised LS), in ECEF; the nonlinearity is ~ b^2 / range = 5e-6 m for b = 10 m.
TEST(PositionFix, SingleBiasMatchesLinearSolution) {
  const geo::Ecef truth = geo::to_ecef(kTruthGeo);
  for (ClockMode mode : {ClockMode::Estimated, ClockMode::Synchronized}) {
    for (std::size_t biased = 0; biased < kSeven.size(); ++biased) {
      auto m = sky(kSeven);
      for (std::size_t i = 0; i < m.size(); ++i) m[i].weight = 0.5 + 0.1 * static_cast<double>(i);
      m[biased].error_m = 10.0;
      FixOptions o;
      o.clock = mode;
      const Fix fix = solve_fix(truth, m, o);
      ASSERT_TRUE(fix.ok);
      const int cols = mode == ClockMode::Estimated ? 4 : 3;
      Eigen::MatrixXd h(m.size(), cols);
      Eigen::VectorXd w(m.size());
      for (std::size_t i = 0; i < m.size(); ++i) {
        const Eigen::Vector3d u = (m[i].satellite - truth).normalized();
        h.block<1, 3>(static_cast<long>(i), 0) = -u.transpose();
        if (cols == 4) h(static_cast<long>(i), 3) = 1;
        w[static_cast<long>(i)] = m[i].weight;
      }
      const Eigen::MatrixXd gain =
          (h.transpose() * w.asDiagonal() * h).inverse() * h.transpose() * w.asDiagonal();
      const Eigen::Vector3d expected = 10.0 * gain.block<3, 1>(0, static_cast<long>(biased));
      EXPECT_LT((fix.position - truth - expected).norm(), 1e-3) << to_string(mode) << " " << biased;
    }
  }
}

// A bias common to every satellite is a clock offset: absorbed when the clock is estimated,
// a position error (mostly vertical) when the receiver is assumed synchronized.
TEST(PositionFix, CommonBiasAndClockMode) {
  const geo::Ecef truth = geo::to_ecef(kTruthGeo);
  auto m = sky(kSeven);
  for (auto& x : m) x.error_m = 25.0;
  const Fix est = solve_fix(truth, m, {ClockMode::Estimated});
  ASSERT_TRUE(est.ok);
  EXPECT_LT(est.error_3d_m, 1e-3);
  EXPECT_NEAR(est.clock_m, 25.0, 1e-3);
  const Fix sync = solve_fix(truth, m, {ClockMode::Synchronized});
  ASSERT_TRUE(sync.ok);
  EXPECT_GT(sync.error_3d_m, 10.0);
  EXPECT_GT(std::abs(sync.error_enu.z()), sync.error_h_m);
}

TEST(PositionFix, NoFixWhenUnderdeterminedOrSingular) {
  const geo::Ecef truth = geo::to_ecef(kTruthGeo);
  const Fix three = solve_fix(truth, sky({{0, 80}, {120, 40}, {240, 40}}), {ClockMode::Estimated});
  EXPECT_FALSE(three.ok);
  EXPECT_NE(three.reason.find("3 satellites for 4 unknowns"), std::string::npos);
  EXPECT_EQ(three.error_h_m, 0.0);  // and it must not be read as a 0 m error: ok is false
  EXPECT_TRUE(solve_fix(truth, sky({{0, 80}, {120, 40}, {240, 40}}), {ClockMode::Synchronized}).ok);
  // A second constellation adds an unknown: 4 GPS + 1 Galileo still fixes (5 for 5), and the
  // Galileo satellite's error goes into its inter-system bias.
  auto mixed = sky({{0, 80}, {90, 30}, {180, 40}, {270, 50}});
  auto gal = sky({{45, 45}}, 'E');
  gal[0].error_m = 40;
  mixed.push_back(gal[0]);
  const Fix f = solve_fix(truth, mixed, {ClockMode::Estimated});
  ASSERT_TRUE(f.ok);
  EXPECT_LT(f.error_3d_m, 1e-3);
  // All satellites in one direction: singular.
  const Fix coplanar =
      solve_fix(truth, sky({{10, 30}, {10, 30}, {10, 30}, {10, 30}, {10, 30}}), {});
  EXPECT_FALSE(coplanar.ok);
}

// DOP of a known geometry: 4 satellites, one at zenith and three at 0 deg elevation 120 deg apart
// -> H in ENU has closed-form (H^T H)^-1 with HDOP = sqrt(4/3), VDOP^2 + ... checked via PDOP.
TEST(PositionFix, DopsOfASymmetricGeometry) {
  const geo::Ecef truth = geo::to_ecef(kTruthGeo);
  const Fix f =
      solve_fix(truth, sky({{0, 90}, {0, 0}, {120, 0}, {240, 0}}), {ClockMode::Estimated});
  ASSERT_TRUE(f.ok);
  // Rows: (0,0,-1,1) and (-sin a, -cos a, 0, 1) for a = 0, 120, 240: east/north part gives
  // sum of sin^2 = sum of cos^2 = 3/2 -> HDOP^2 = 2/(3/2) = 4/3; up/clock block
  // [[1, -1], [-1, 4]] -> inverse [[4, 1], [1, 1]] / 3 -> VDOP^2 = 4/3, PDOP^2 = 8/3.
  EXPECT_NEAR(f.hdop, std::sqrt(4.0 / 3.0), 1e-6);
  EXPECT_NEAR(f.pdop, std::sqrt(8.0 / 3.0), 1e-6);
}

// The linear fixer (one step from the truth, shared line-of-sight vectors) agrees with the
// iterated Gauss-Newton fix on random subsets of a 30-satellite, 4-constellation sky, weighted
// and unweighted, with errors up to 100 m. Gauss-Newton linearises at its own solution, up to
// |dx| ~ 500 m from the truth in the worst geometries here, which turns the line-of-sight
// vectors by |dx| / range ~ 2.5e-5 rad: a few mm of position and ~1e-5 relative DOP. Bounds:
// 1 cm and 1e-4 relative, for PDOP <= 10. In near-degenerate geometries (PDOP 40 occurs in
// these random subsets) errors amplify to kilometres and the two linearisation points differ by
// decimetres; there only ok/no-fix must agree. Too few satellites -> no fix in both.
#include <algorithm>
#include <random>

#include "canyon/receiver/linear_fixer.hpp"

TEST(LinearFixer, AgreesWithGaussNewton) {
  const geo::Ecef truth = geo::to_ecef(kTruthGeo);
  const geo::EnuFrame frame(kTruthGeo);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> az(0, 360), el(5, 89), err(-30, 100), w(0.2, 1);
  std::vector<FixMeasurement> all;
  std::vector<Eigen::Vector3d> los;
  std::vector<int> systems;
  const int keys[] = {'G', 'R', 'E', 'C'};
  for (int i = 0; i < 30; ++i) {
    auto m = sky({{az(rng), el(rng)}}, keys[i % 4]);
    all.push_back(m[0]);
    los.push_back(frame.rotate_to_enu((m[0].satellite - truth).normalized()));
    systems.push_back(keys[i % 4]);
  }
  for (ClockMode mode : {ClockMode::Estimated, ClockMode::Synchronized}) {
    const LinearFixer fixer(los, systems, mode);
    int fixes = 0, no_fixes = 0;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<std::uint8_t> used(30);
      std::vector<double> weight(30), error(30);
      std::vector<FixMeasurement> subset;
      const int keep = 3 + trial % 20;
      for (int i = 0; i < 30; ++i) {
        used[static_cast<std::size_t>(i)] = (rng() % 30) < static_cast<unsigned>(keep);
        weight[static_cast<std::size_t>(i)] = trial % 2 ? w(rng) : 1.0;
        error[static_cast<std::size_t>(i)] = err(rng);
        if (used[static_cast<std::size_t>(i)]) {
          FixMeasurement m = all[static_cast<std::size_t>(i)];
          m.error_m = error[static_cast<std::size_t>(i)];
          m.weight = weight[static_cast<std::size_t>(i)];
          subset.push_back(m);
        }
      }
      const LinearFix fast = fixer.solve(used.data(), weight.data(), error.data());
      const Fix full = solve_fix(truth, subset, {mode});
      ASSERT_EQ(fast.ok, full.ok) << trial << " " << full.reason;
      if (!full.ok) {
        ++no_fixes;
        continue;
      }
      ++fixes;
      if (full.pdop > 10) continue;
      EXPECT_LT((fast.error_enu - full.error_enu).norm(), 1e-2) << trial;
      EXPECT_NEAR(fast.hdop, full.hdop, 1e-4 * full.hdop) << trial;
      EXPECT_NEAR(fast.pdop, full.pdop, 1e-4 * full.pdop) << trial;
    }
    EXPECT_GT(fixes, 200);
    EXPECT_GT(no_fixes, 0);
  }
}

// The clock-eliminated 3 x 3 solve against the textbook one: the full (3 + clocks)-state
// weighted least squares solved densely by Eigen (column-pivoting QR of W^1/2 H), its DOPs from
// the explicit inverse of H^T H and its residuals e - H x. Same mathematics, independent
// arithmetic: agreement to 1e-9 relative is rounding only. Random subsets of 4 constellations,
// unequal and equal weights, and one constellation of 70 satellites (more than the fixer's
// 64-satellite compaction chunk).
TEST(LinearFixer, MatchesDenseLeastSquares) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> az(0, 2 * M_PI), el(0.1, 1.5), err(-30, 100), w(0.2, 1);
  for (const int n : {30, 70}) {
    const int n_sys = n == 30 ? 4 : 1;
    std::vector<Eigen::Vector3d> los;
    std::vector<int> systems;
    for (int i = 0; i < n; ++i) {
      const double a = az(rng), e = el(rng);
      los.emplace_back(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
      systems.push_back("GREC"[i % n_sys]);
    }
    for (ClockMode mode : {ClockMode::Estimated, ClockMode::Synchronized}) {
      const LinearFixer fixer(los, systems, mode);
      int compared = 0;
      for (int trial = 0; trial < 200; ++trial) {
        std::vector<std::uint8_t> used(static_cast<std::size_t>(n));
        std::vector<double> weight(static_cast<std::size_t>(n)), error(weight.size());
        for (std::size_t i = 0; i < used.size(); ++i) {
          used[i] = rng() % 4 != 0;
          weight[i] = trial % 2 ? w(rng) : 1.0;
          error[i] = err(rng);
        }
        // Dense design matrix: position columns, then one clock column per constellation
        // present (estimated mode).
        std::vector<int> clock_of;
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < used.size(); ++i) {
          if (!used[i]) continue;
          rows.push_back(i);
          if (mode == ClockMode::Estimated &&
              std::find(clock_of.begin(), clock_of.end(), systems[i]) == clock_of.end())
            clock_of.push_back(systems[i]);
        }
        const auto m = static_cast<Eigen::Index>(rows.size());
        const auto k = static_cast<Eigen::Index>(3 + clock_of.size());
        Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, k);
        Eigen::VectorXd e(m), sw(m);
        for (Eigen::Index r = 0; r < m; ++r) {
          const std::size_t i = rows[static_cast<std::size_t>(r)];
          h.block<1, 3>(r, 0) = -los[i].transpose();
          if (mode == ClockMode::Estimated) {
            const auto c =
                std::find(clock_of.begin(), clock_of.end(), systems[i]) - clock_of.begin();
            h(r, 3 + c) = 1;
          }
          e(r) = error[i];
          sw(r) = std::sqrt(weight[i]);
        }
        std::vector<double> residual(used.size(), 0.0);
        const LinearFix fast =
            fixer.solve(used.data(), weight.data(), error.data(), true, residual.data());
        const Eigen::MatrixXd q = (h.transpose() * h).inverse();
        const double pdop = std::sqrt(q.block<3, 3>(0, 0).trace());
        if (m < k || !std::isfinite(pdop) || pdop > 30) continue;  // near-singular: skip
        ASSERT_TRUE(fast.ok) << trial;
        const Eigen::VectorXd x =
            (sw.asDiagonal() * h).colPivHouseholderQr().solve((sw.asDiagonal() * e).eval());
        EXPECT_EQ(fast.states, k);
        EXPECT_EQ(fast.n_used, m);
        EXPECT_LT((fast.error_enu - x.head<3>()).norm(), 1e-9 * (1 + x.head<3>().norm()));
        EXPECT_NEAR(fast.pdop, pdop, 1e-9 * pdop);
        EXPECT_NEAR(fast.hdop, std::sqrt(q(0, 0) + q(1, 1)), 1e-9 * pdop);
        const Eigen::VectorXd res = e - h * x;
        for (Eigen::Index r = 0; r < m; ++r)
          EXPECT_NEAR(residual[rows[static_cast<std::size_t>(r)]], res(r), 1e-8) << trial;
        ++compared;
      }
      EXPECT_GT(compared, 150) << n;
    }
  }
}
