#include "canyon/receiver/protection_level.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace canyon::receiver {
namespace {

// Fixed upper sizes keep a protection level off the heap (a map computes one per cell and
// epoch): every satellite of seven constellations in view, three axes and a clock each.
constexpr int kMaxSignals = 160, kMaxUnknowns = 10;
using Design = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSignals, kMaxUnknowns>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;
using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSignals, 1>;
using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;

// The weighted least-squares problem of every signal: design G (columns east, north, up, one
// clock per system), weights 1/sigma^2, and each signal's clock column.
struct Problem {
  Design g;
  Column w;
  std::vector<int> clock;  // column of each signal's clock
  int unknowns = 0;
};

Problem design(const std::vector<IntegritySignal>& s) {
  Problem p;
  std::map<int, int> clock;
  for (const auto& x : s) clock.emplace(x.system, 3 + static_cast<int>(clock.size()));
  const int n = static_cast<int>(s.size());
  p.unknowns = 3 + static_cast<int>(clock.size());
  p.g = Design::Zero(n, p.unknowns);
  p.w.resize(n);
  for (int r = 0; r < n; ++r) {
    const IntegritySignal& x = s[static_cast<std::size_t>(r)];
    const double ce = std::cos(x.el_rad);
    // Unit vector receiver -> satellite in ENU; the design row is its negative.
    p.g(r, 0) = -ce * std::sin(x.az_rad);
    p.g(r, 1) = -ce * std::cos(x.az_rad);
    p.g(r, 2) = -std::sin(x.el_rad);
    p.clock.push_back(clock[x.system]);
    p.g(r, p.clock.back()) = 1;
    p.w(r) = 1.0 / (x.sigma_m * x.sigma_m);
  }
  return p;
}

// P = (G' W G)^-1 over the signals `in` (zero rows and columns for the clocks none of them
// observe; with `horizontal_only` its east and north columns only), from the all-in-view normal
// matrix less the signals left out; nothing when that subset cannot fix: too few signals, or a
// singular geometry (e.g. every satellite of a subset on one azimuth).
std::optional<Normal> normal_inverse(const Problem& p, const Normal& all,
                                     const std::vector<bool>& in, bool horizontal_only) {
  Normal normal = all;
  int rows = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (in[i]) {
      ++rows;
    } else {
      normal.noalias() -= p.w(ii) * p.g.row(ii).transpose() * p.g.row(ii);
    }
  }
  std::array<bool, kMaxUnknowns> observed{true, true, true};
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i]) observed[static_cast<std::size_t>(p.clock[i])] = true;
  std::vector<int> keep;  // unknowns the subset observes (positions always)
  for (int c = 0; c < p.unknowns; ++c)
    if (observed[static_cast<std::size_t>(c)]) keep.push_back(c);
  const int m = static_cast<int>(keep.size());
  if (rows < m) return std::nullopt;
  Normal kept(m, m);
  for (int a = 0; a < m; ++a)
    for (int c = 0; c < m; ++c)
      kept(a, c) = normal(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(c)]);
  // The normal matrix of a solvable subset is symmetric positive definite: Cholesky, with its
  // condition estimate to refuse a (numerically) singular geometry.
  const Eigen::LLT<Normal> llt(kept);
  if (llt.info() != Eigen::Success || llt.rcond() < 1e-12) return std::nullopt;
  // Every column, or the east and north ones only (all a fault mode's subset needs).
  const int cols = horizontal_only ? 2 : m;
  const Normal inv = llt.solve(Normal::Identity(m, cols));
  Normal out = Normal::Zero(p.unknowns, p.unknowns);
  for (int a = 0; a < m; ++a)
    for (int c = 0; c < cols; ++c)
      out(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(c)]) = inv(a, c);
  return out;
}

// One axis (east or north) of a solution: sigma and bias bound of its error, and, for a fault
// mode, the solution-separation threshold's sigma (times K_fa later) and the mode's prior.
struct Axis {
  double sigma = 0, bias = 0, separation = 0, p = 0;
};

// A quantile of the unit normal's tail, remembered: a map asks for the same few (one per
// prior, budget and mode count) at every cell, and boost's inverse costs ~1 us.
double tail_quantile(double p) {
  if (p >= 1) return -std::numeric_limits<double>::infinity();
  thread_local std::array<std::pair<double, double>, 16> seen{};
  thread_local std::size_t next = 0;
  for (const auto& [key, value] : seen)
    if (key == p) return value;
  const double q = gaussian_tail_inverse(p);
  seen[next++ % seen.size()] = {p, q};
  return q;
}

// The root L of 2 Q((L - b0)/s0) + sum p_k Q((L - K_fa ss_k - b_k)/s_k) = target (decreasing
// in L). Bracketed by the largest root of any one term alone (the risk is at least that
// term's) and the largest root with the target split evenly over the terms (the risk is at
// most their sum), then regula falsi with the Illinois modification on log(risk / target),
// close to linear over a bracket that narrow: ~6 evaluations instead of bisection's ~30.
// Terms below 1e-12 of the target at the bracket's low end are left out of the evaluations
// (they only fall from there): the root moves by less than that relative risk.
double solve_axis(const Axis& all, const std::vector<Axis>& modes, double k_fa, double target,
                  std::vector<Axis>& significant) {
  const double terms = 1.0 + static_cast<double>(modes.size());
  double lo = all.bias + all.sigma * tail_quantile(target / 2);
  double hi = all.bias + all.sigma * tail_quantile(target / (2 * terms));
  for (const Axis& m : modes) {
    const double offset = k_fa * m.separation + m.bias;
    lo = std::max(lo, offset + m.sigma * tail_quantile(target / m.p));
    hi = std::max(hi, offset + m.sigma * tail_quantile(target / (terms * m.p)));
  }
  if (modes.empty() || hi - lo < 1e-6) return hi;
  significant.clear();
  for (const Axis& m : modes)
    if (m.p * gaussian_tail((lo - k_fa * m.separation - m.bias) / m.sigma) > 1e-12 * target)
      significant.push_back(m);
  const auto f = [&](double l) {
    double r = 2 * gaussian_tail((l - all.bias) / all.sigma);
    for (const Axis& m : significant)
      r += m.p * gaussian_tail((l - k_fa * m.separation - m.bias) / m.sigma);
    return std::log(r / target);
  };
  double flo = f(lo), fhi = f(hi);
  if (!(flo > 0)) return lo;
  if (!(fhi < 0)) return hi;
  int side = 0;
  for (int it = 0; it < 100 && hi - lo > 1e-6; ++it) {
    const double x = hi - fhi * (hi - lo) / (fhi - flo);
    const double fx = f(x);
    if (std::abs(fx) < 1e-10) return x;
    if (fx > 0) {
      lo = x, flo = fx;
      if (side == -1) fhi /= 2;
      side = -1;
    } else {
      hi = x, fhi = fx;
      if (side == 1) flo /= 2;
      side = 1;
    }
  }
  return hi;
}

// Sum over the signals of |row_i| b_i, row = W G P e_q + c W G u (the last term when c != 0),
// over the signals `counts(i)` keeps (those of the subset).
template <class Counts>
double bias_bound(const Problem& pr, const std::vector<IntegritySignal>& s, const Column& gpq,
                  const Column& gu, double c, Counts counts) {
  double b = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!counts(i) || s[i].bias_m == 0) continue;
    const auto ii = static_cast<Eigen::Index>(i);
    b += std::abs(pr.w(ii) * (gpq(ii) + c * gu(ii))) * s[i].bias_m;
  }
  return b;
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
  const std::size_t n = s.size();
  if (n > static_cast<std::size_t>(kMaxSignals)) {
    out.reason = "more than " + std::to_string(kMaxSignals) + " signals";
    return out;
  }
  const Problem pr = design(s);
  const std::vector<bool> everyone(n, true);
  const Normal normal0 = pr.g.transpose() * pr.w.asDiagonal() * pr.g;
  const auto p0 = normal_inverse(pr, normal0, everyone, false);
  if (!p0) {
    out.reason = "too few satellites for a fix";
    return out;
  }
  const auto every = [](std::size_t) { return true; };
  const auto all_but = [](std::size_t k) { return [k](std::size_t i) { return i != k; }; };
  const Column zero = Column::Zero(static_cast<Eigen::Index>(n));
  // G P e_q: the all-in-view projection's row q is W times it.
  const std::array<Column, 2> gp0{pr.g * p0->col(0), pr.g * p0->col(1)};
  std::array<Axis, 2> axis0;
  for (int q = 0; q < 2; ++q)
    axis0[static_cast<std::size_t>(q)] = {std::sqrt((*p0)(q, q)),
                                          bias_bound(pr, s, gp0[q], zero, 0, every), 0, 0};
  out.sigma_east_m = axis0[0].sigma, out.sigma_north_m = axis0[1].sigma;

  std::map<int, int> members;
  for (const auto& x : s) ++members[x.system];
  // Each monitored fault mode's east and north axes. For an efficient estimator and its
  // subset, the separation's variance is the difference of the two variances.
  std::array<std::vector<Axis>, 2> modes;
  if (b.p_sat > 0) {
    // Without satellite k the normal matrix loses w_k g_k g_k': by Sherman-Morrison
    // P_k = P + w_k u u' / (1 - h_k), u = P g_k, h_k = w_k g_k' u, so the subset's projection
    // row q is W G (P e_q + c_q u), c_q = w_k u_q / (1 - h_k), without signal k: no subset is
    // solved again.
    for (std::size_t k = 0; k < n; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      if (members[s[k].system] == 1) {
        // The only satellite of its clock: the clock absorbs it, the position is unchanged.
        for (int q = 0; q < 2; ++q)
          modes[static_cast<std::size_t>(q)].push_back(
              {axis0[static_cast<std::size_t>(q)].sigma,
               bias_bound(pr, s, gp0[q], zero, 0, all_but(k)), 0, b.p_sat});
        continue;
      }
      const Small u = (*p0) * pr.g.row(kk).transpose();
      const double h = pr.w(kk) * pr.g.row(kk).dot(u);
      if (!(1 - h > 1e-10)) {
        out.p_not_monitored += b.p_sat;  // the rest cannot fix: singular geometry
        continue;
      }
      const Column gu = pr.g * u;
      for (int q = 0; q < 2; ++q) {
        const double c = pr.w(kk) * u(q) / (1 - h);
        const double var_ss = c * u(q);
        modes[static_cast<std::size_t>(q)].push_back({std::sqrt((*p0)(q, q) + var_ss),
                                                      bias_bound(pr, s, gp0[q], gu, c, all_but(k)),
                                                      std::sqrt(var_ss), b.p_sat});
      }
    }
  }
  if (b.p_const > 0 && members.size() >= 2)
    for (const auto& [sys, count] : members) {
      std::vector<bool> in(n);
      for (std::size_t i = 0; i < n; ++i) in[i] = s[i].system != sys;
      const auto pk = normal_inverse(pr, normal0, in, true);
      if (!pk) {
        out.p_not_monitored += b.p_const;
        continue;
      }
      for (int q = 0; q < 2; ++q) {
        const double bias =
            bias_bound(pr, s, pr.g * pk->col(q), zero, 0, [&in](std::size_t i) { return in[i]; });
        const double var = (*pk)(q, q), var0 = (*p0)(q, q);
        modes[static_cast<std::size_t>(q)].push_back(
            {std::sqrt(var), bias, std::sqrt(std::max(0.0, var - var0)), b.p_const});
      }
    }
  out.modes = static_cast<int>(modes[0].size());
  const double per_axis = (b.p_hmi - out.p_not_monitored) / 2;
  if (!(per_axis > 0)) {
    out.reason = "fault modes that cannot be monitored exceed the integrity budget";
    return out;
  }
  const double k_fa =
      out.modes == 0 ? 0.0 : tail_quantile(b.p_fa / (4.0 * static_cast<double>(out.modes)));
  double hpl2 = 0, ff2 = 0;
  thread_local std::vector<Axis> significant;
  for (int q = 0; q < 2; ++q) {
    const Axis& a0 = axis0[static_cast<std::size_t>(q)];
    const double l =
        solve_axis(a0, modes[static_cast<std::size_t>(q)], k_fa, per_axis, significant);
    const double ff = a0.bias + a0.sigma * tail_quantile(per_axis / 2);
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
