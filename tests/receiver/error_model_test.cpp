// The error model (receiver/error_model.hpp): per-bin overbounds from residuals, the fallback
// of sparse bins to their neighbours (never narrower), lookup, and its TOML round trip.
#include "canyon/receiver/error_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "canyon/core/error.hpp"
#include "canyon/receiver/overbound.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::receiver;

namespace {

// LOS: N(0, 1 m) at every elevation and C/N0 >= 45; multipath: N(0, 3 m) at 30-45 deg, 40-45
// dB-Hz; NLOS: 10 m + N(0, 2 m), and only 5 of them (a sparse bin).
std::vector<ResidualSample> synthetic() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> unit(0, 1);
  std::vector<ResidualSample> s;
  for (int i = 0; i < 4000; ++i)
    s.push_back({ErrorClass::Los, 10.0 + 75.0 * (i % 100) / 100.0, 47.0, unit(rng)});
  for (int i = 0; i < 2000; ++i) s.push_back({ErrorClass::Multipath, 35.0, 42.0, 3 * unit(rng)});
  for (int i = 0; i < 5; ++i) s.push_back({ErrorClass::Nlos, 35.0, 42.0, 10 + 2 * unit(rng)});
  return s;
}

}  // namespace

TEST(ErrorModel, BinsWithEnoughResidualsCarryTheirOwnOverbound) {
  const auto samples = synthetic();
  const ErrorModel m = fit_error_model(samples, {});
  const ErrorBin& mp = m.bound(ErrorClass::Multipath, 35, 42);
  EXPECT_EQ(mp.source, "fit");
  EXPECT_EQ(mp.n, 2000);
  // The same bound as the overbound of those residuals alone.
  std::vector<double> x;
  for (const auto& s : samples)
    if (s.cls == ErrorClass::Multipath) x.push_back(s.residual_m);
  const Overbound direct = fit_overbound(x);
  EXPECT_DOUBLE_EQ(mp.sigma_m, direct.sigma_m);
  EXPECT_GT(mp.sigma_m, 3.0 * 0.97);
  EXPECT_LT(mp.sigma_m, 3.0 * 1.35);
  EXPECT_LT(m.bound(ErrorClass::Los, 50, 47).sigma_m, 1.6);
}

TEST(ErrorModel, SparseBinsNeverGetANarrowerBoundThanTheirNeighbours) {
  const ErrorModel m = fit_error_model(synthetic(), {});
  // Multipath at 45-60 deg, 40-45 dB-Hz has no residuals: its fitted neighbour (30-45 deg)
  // gives the bound.
  const ErrorBin& empty = m.bound(ErrorClass::Multipath, 50, 42);
  EXPECT_EQ(empty.source, "neighbour");
  EXPECT_GE(empty.sigma_m, m.bound(ErrorClass::Multipath, 35, 42).sigma_m);
  // NLOS has 5 residuals in all (fewer than 30): it takes the widest class's pooled bound,
  // widened by its own five (10 m above: the bias covers them).
  const ErrorBin& nlos = m.bound(ErrorClass::Nlos, 35, 42);
  EXPECT_EQ(nlos.source, "class");
  EXPECT_EQ(nlos.n, 5);
  EXPECT_GE(nlos.sigma_m, m.bound(ErrorClass::Multipath, 35, 42).sigma_m * 0.999);
  EXPECT_GT(nlos.bias_hi_m, 5.0);
  // Every (class, elevation, C/N0) bin exists once.
  EXPECT_EQ(m.bins.size(), 3u * m.el_bins() * m.cn0_bins());
}

TEST(ErrorModel, TomlRoundTripAndLocatedErrors) {
  test::ScratchDir dir;
  ErrorModel m = fit_error_model(synthetic(), {});
  m.provenance.recordings = {"a.obs"};
  m.provenance.canyon_version = "test";
  const std::string path = dir.write("model.toml", m.to_toml());
  const ErrorModel back = ErrorModel::read(path);
  ASSERT_EQ(back.bins.size(), m.bins.size());
  for (std::size_t i = 0; i < m.bins.size(); ++i) {
    // Written rounded up to the millimetre: never narrower than fitted.
    EXPECT_GE(back.bins[i].sigma_m, m.bins[i].sigma_m - 1e-9);
    EXPECT_LT(back.bins[i].sigma_m, m.bins[i].sigma_m + 1e-3);
    EXPECT_GE(back.bins[i].bias_hi_m, m.bins[i].bias_hi_m - 1e-9);
    EXPECT_EQ(back.bins[i].source, m.bins[i].source);
  }
  EXPECT_EQ(back.provenance.recordings, std::vector<std::string>{"a.obs"});
  // A model missing a bin, or with a bad sigma, names the file.
  std::string text = m.to_toml();
  const auto cut = text.rfind("[[bin]]");
  const std::string missing = dir.write("missing.toml", text.substr(0, cut));
  try {
    ErrorModel::read(missing);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}
