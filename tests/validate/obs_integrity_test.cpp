// The integrity fix of a recorded epoch (validate/obs_integrity.hpp) against an independent
// computation: the weighted least-squares solution of the linearised problem solved here
// (ENU design matrix from the satellites' directions, weights 1/sigma^2 of each signal's bin).
// Satellites are 20,000 km away and errors metres: the linearisation differs from the
// library's iterated fix by well under a millimetre (tolerance 1e-3 m).
#include "obs_integrity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "canyon/geo/local_frame.hpp"

using namespace canyon;

namespace {

receiver::ErrorModel two_sigma_model() {
  receiver::ErrorModel m;
  for (const auto& c : receiver::kErrorClasses)
    for (int e = 0; e < m.el_bins(); ++e)
      for (int k = 0; k < m.cn0_bins(); ++k) {
        receiver::ErrorBin b;
        b.cls = c.value, b.el_bin = e, b.cn0_bin = k;
        // LOS 1 m, multipath 3 m, NLOS 10 m (a bias of 2 m above for NLOS).
        b.sigma_m = c.value == receiver::ErrorClass::Los         ? 1.0
                    : c.value == receiver::ErrorClass::Multipath ? 3.0
                                                                 : 10.0;
        b.bias_hi_m = c.value == receiver::ErrorClass::Nlos ? 2.0 : 0.0;
        m.bins.push_back(b);
      }
  return m;
}

}  // namespace

TEST(ObsIntegrity, TheFixIsTheWeightedLeastSquaresOfTheModelsSigmas) {
  const geo::Geodetic truth_g = geo::Geodetic::from_degrees(22.3, 114.18, 5);
  const geo::EnuFrame enu(truth_g);
  const geo::Ecef truth = enu.origin_ecef();
  const double az[] = {10, 70, 130, 190, 250, 310, 40, 220};
  const double el[] = {20, 35, 50, 65, 25, 45, 80, 15};
  const double err[] = {1.5, -2.0, 0.7, 3.1, -0.4, 12.0, 0.2, -1.1};
  const char* sats[] = {"G01", "G02", "G03", "G04", "G05", "G06", "G07", "G08"};
  std::map<std::string, validate::PredictedSignal> predicted;
  validate::EpochResiduals r;
  const double clock = 1234.5;
  for (int i = 0; i < 8; ++i) {
    validate::SignalResidual s;
    s.sat = *gnss::SatelliteId::parse(sats[i]);
    s.az_deg = az[i], s.el_deg = el[i];
    const double a = az[i] * geo::kDegToRad, e = el[i] * geo::kDegToRad;
    const Eigen::Vector3d u(std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e));
    s.satellite = enu.to_ecef(2.0e7 * u);
    s.tracked = true;
    s.cn0_dbhz = 45;
    s.corrected_m = clock + err[i];
    r.signals.push_back(s);
    predicted[sats[i]] = {i == 5  ? receiver::ErrorClass::Nlos
                          : i % 2 ? receiver::ErrorClass::Multipath
                                  : receiver::ErrorClass::Los,
                          45};
  }
  const receiver::ErrorModel model = two_sigma_model();
  const receiver::ReceiverModel rx{receiver::ReceiverSettings{}};
  const validate::EpochIntegrity in =
      validate::epoch_integrity(r, predicted, truth, model, receiver::IntegrityBudget{}, rx);
  ASSERT_TRUE(in.fix);
  EXPECT_EQ(in.signals, 8);
  // Independent: linearised WLS, x = (G' W G)^-1 G' W err, G rows (-u, 1).
  Eigen::MatrixXd g(8, 4);
  Eigen::VectorXd w(8), y(8);
  for (int i = 0; i < 8; ++i) {
    const double a = az[i] * geo::kDegToRad, e = el[i] * geo::kDegToRad;
    g.row(i) << -std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a), -std::sin(e), 1;
    const auto& b = model.bound(predicted[sats[i]].cls, el[i], 45);
    w(i) = 1 / (b.sigma_m * b.sigma_m);
    y(i) = clock + err[i];
  }
  const Eigen::VectorXd x =
      (g.transpose() * w.asDiagonal() * g).ldlt().solve(g.transpose() * w.asDiagonal() * y);
  EXPECT_NEAR(in.h_error_m, std::hypot(x(0), x(1)), 1e-3);
  // The protection level is the library's for the same signals and bounds.
  std::vector<receiver::IntegritySignal> signals;
  for (int i = 0; i < 8; ++i) {
    const auto& b = model.bound(predicted[sats[i]].cls, el[i], 45);
    signals.push_back({az[i] * geo::kDegToRad, el[i] * geo::kDegToRad, 0, b.sigma_m,
                       std::max(b.bias_lo_m, b.bias_hi_m)});
  }
  const receiver::ProtectionLevel pl =
      receiver::horizontal_protection_level(signals, receiver::IntegrityBudget{});
  ASSERT_TRUE(in.pl.available);
  EXPECT_DOUBLE_EQ(in.pl.hpl_m, pl.hpl_m);
  // The NLOS signal (12 m, sigma 10 m) barely moves the fix: the error is the LOS ones'.
  EXPECT_LT(in.h_error_m, 3.0);
}
