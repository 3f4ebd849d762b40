#include "canyon/receiver/protection_level.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <map>
#include <optional>

namespace canyon::receiver {
namespace {

// A subset's weighted least-squares projection: rows 0, 1 of S (east, north) over every signal
// (zero for the signals the subset leaves out), with S = (G' W G)^-1 G' W.
struct Projection {
  Eigen::VectorXd east, north;
};

std::optional<Projection> project(const std::vector<IntegritySignal>& s,
                                  const std::vector<bool>& in) {
  std::map<int, int> clock;
  int rows = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!in[i]) continue;
    clock.emplace(s[i].system, static_cast<int>(clock.size()));
    ++rows;
  }
  const int unknowns = 3 + static_cast<int>(clock.size());
  if (rows < unknowns) return std::nullopt;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(rows, unknowns);
  Eigen::VectorXd w(rows);
  std::vector<std::size_t> index;
  int r = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!in[i]) continue;
    const double ce = std::cos(s[i].el_rad);
    // Unit vector receiver -> satellite in ENU; the design row is its negative.
    g(r, 0) = -ce * std::sin(s[i].az_rad);
    g(r, 1) = -ce * std::cos(s[i].az_rad);
    g(r, 2) = -std::sin(s[i].el_rad);
    g(r, 3 + clock[s[i].system]) = 1;
    w(r) = 1.0 / (s[i].sigma_m * s[i].sigma_m);
    index.push_back(i);
    ++r;
  }
  const Eigen::MatrixXd gtw = g.transpose() * w.asDiagonal();
  const Eigen::MatrixXd normal = gtw * g;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
  // A singular geometry (e.g. every satellite of a subset on one azimuth) is not solvable.
  if (lu.rank() < unknowns || lu.rcond() < 1e-12) return std::nullopt;
  const Eigen::MatrixXd sm = lu.solve(gtw);
  Projection p{Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.size())),
               Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.size()))};
  for (int k = 0; k < rows; ++k) {
    p.east(static_cast<Eigen::Index>(index[static_cast<std::size_t>(k)])) = sm(0, k);
    p.north(static_cast<Eigen::Index>(index[static_cast<std::size_t>(k)])) = sm(1, k);
  }
  return p;
}

struct Axis {
  double sigma = 0, bias = 0;
};

Axis axis_of(const Eigen::VectorXd& row, const std::vector<IntegritySignal>& s) {
  Axis a;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = row(static_cast<Eigen::Index>(i));
    a.sigma += v * v * s[i].sigma_m * s[i].sigma_m;
    a.bias += std::abs(v) * s[i].bias_m;
  }
  a.sigma = std::sqrt(a.sigma);
  return a;
}

struct Mode {
  double p = 0;
  Axis axis;
  double threshold = 0;
};

// The root of 2 Q((L - b0)/s0) + sum p_k Q((L - T_k - b_k)/s_k) = target (decreasing in L).
double solve_axis(const Axis& all, const std::vector<Mode>& modes, double target) {
  const auto risk = [&](double l) {
    double r = 2 * gaussian_tail((l - all.bias) / all.sigma);
    for (const Mode& m : modes)
      r += m.p * gaussian_tail((l - m.threshold - m.axis.bias) / m.axis.sigma);
    return r;
  };
  double lo = 0, hi = all.bias + all.sigma * gaussian_tail_inverse(target / 2);
  for (const Mode& m : modes) hi = std::max(hi, m.threshold + m.axis.bias + m.axis.sigma * 10.0);
  while (risk(hi) > target) hi *= 2;
  // Bisection to a micrometre (the risk is monotone in L).
  for (int it = 0; it < 200 && hi - lo > 1e-6; ++it) {
    const double mid = 0.5 * (lo + hi);
    (risk(mid) > target ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

double gaussian_tail(double x) {
  return 0.5 * std::erfc(x / std::sqrt(2.0));
}

double gaussian_tail_inverse(double p) {
  static const boost::math::normal unit;
  return boost::math::quantile(boost::math::complement(unit, p));
}

ProtectionLevel horizontal_protection_level(const std::vector<IntegritySignal>& s,
                                            const IntegrityBudget& b) {
  ProtectionLevel out;
  const std::vector<bool> everyone(s.size(), true);
  const auto all = project(s, everyone);
  if (!all) {
    out.reason = "too few satellites for a fix";
    return out;
  }
  const Axis east0 = axis_of(all->east, s), north0 = axis_of(all->north, s);
  out.sigma_east_m = east0.sigma, out.sigma_north_m = north0.sigma;
  // Fault modes: each satellite, and each constellation when there are two or more.
  std::vector<std::pair<double, std::vector<bool>>> subsets;
  if (b.p_sat > 0)
    for (std::size_t k = 0; k < s.size(); ++k) {
      std::vector<bool> in = everyone;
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
  std::vector<std::pair<double, Projection>> monitored;
  for (const auto& [p, in] : subsets) {
    if (auto proj = project(s, in)) {
      monitored.push_back({p, std::move(*proj)});
    } else {
      out.p_not_monitored += p;
    }
  }
  out.modes = static_cast<int>(monitored.size());
  const double per_axis = (b.p_hmi - out.p_not_monitored) / 2;
  if (!(per_axis > 0)) {
    out.reason = "fault modes that cannot be monitored exceed the integrity budget";
    return out;
  }
  const double k_fa =
      monitored.empty()
          ? 0.0
          : gaussian_tail_inverse(b.p_fa / (4.0 * static_cast<double>(monitored.size())));
  double hpl2 = 0, ff2 = 0;
  for (int q = 0; q < 2; ++q) {
    const Axis& a0 = q == 0 ? east0 : north0;
    std::vector<Mode> modes;
    for (const auto& [p, proj] : monitored) {
      const Eigen::VectorXd& row = q == 0 ? proj.east : proj.north;
      const Eigen::VectorXd& row0 = q == 0 ? all->east : all->north;
      // The separation's sigma: the difference of the two solutions' projections.
      double ss = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const double d = row(static_cast<Eigen::Index>(i)) - row0(static_cast<Eigen::Index>(i));
        ss += d * d * s[i].sigma_m * s[i].sigma_m;
      }
      modes.push_back({p, axis_of(row, s), k_fa * std::sqrt(ss)});
    }
    const double l = solve_axis(a0, modes, per_axis);
    const double ff = a0.bias + a0.sigma * gaussian_tail_inverse(per_axis / 2);
    (q == 0 ? out.hpl_east_m : out.hpl_north_m) = l;
    hpl2 += l * l;
    ff2 += ff * ff;
  }
  out.available = true;
  out.hpl_m = std::sqrt(hpl2);
  out.hpl_ff_m = std::sqrt(ff2);
  return out;
}

}  // namespace canyon::receiver
