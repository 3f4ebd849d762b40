#include "canyon/receiver/linear_fixer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

// The unknowns are the position offset dp (3) and one receiver clock per constellation; a
// satellite's design row is (u_i, 1 in its system's clock column) with u_i = -los_i. The clock
// columns are indicator vectors, so the normal matrix is [[A, S], [S^T, diag(W)]] with
//   A = sum w u u^T,   S_s = sum_{i in s} w u,   W_s = sum_{i in s} w,
// and eliminating the clocks (Schur complement) leaves one 3 x 3 system for the position:
//   M dp = r - sum_s S_s R_s / W_s,   M = A - sum_s S_s S_s^T / W_s,
// with r = sum w u e and R_s = sum_{i in s} w e. This is the same solution as the full
// (3 + systems)-state system, and M^-1 is exactly the position block of (H^T W H)^-1, so HDOP
// and PDOP come from it too. Per satellite that is ~14 multiply-adds, and a 3 x 3 inverse in
// closed form per cell instead of a (3 + systems)-sized factorisation and solves.
namespace canyon::receiver {
namespace {
constexpr int kSys = LinearFixer::kMaxSystems;
// Satellites without a clock column (synchronised mode) use this slot: never reduced.
constexpr int kNoClock = kSys;
}  // namespace

// Normal-equation sums of one satellite set: A and r, and per constellation group (in the
// fixer's group order) its clock slot, W, S and R. Only `groups` entries are meaningful, so
// nothing needs zeroing per cell.
struct LinearFixer::Sums {
  double a[6];  // A: xx, xy, xz, yy, yz, zz
  double r[3];
  int groups;
  int system[kSys + 1];
  double w[kSys + 1], s[kSys + 1][3], rc[kSys + 1];
  int n_used;
  double w_min, w_max;  // over the used satellites
};

namespace {

void apply(const double* inv, const double* g, double* dp) {
  dp[0] = inv[0] * g[0] + inv[1] * g[1] + inv[2] * g[2];
  dp[1] = inv[1] * g[0] + inv[3] * g[1] + inv[4] * g[2];
  dp[2] = inv[2] * g[0] + inv[4] * g[1] + inv[5] * g[2];
}

// HDOP and PDOP from the unweighted geometry's M^-1 (`scale` = w0 when the weighted inverse of
// equal weights w0 is given).
void dops(const double* inv, double scale, double& hdop, double& pdop) {
  hdop = std::sqrt(scale * (inv[0] + inv[3]));
  pdop = std::sqrt(scale * (inv[0] + inv[3] + inv[5]));
}

void finish(const double* dp, LinearFix& out) {
  out.ok = true;
  out.error_enu = Eigen::Vector3d(dp[0], dp[1], dp[2]);
  out.error_h_m = std::sqrt(dp[0] * dp[0] + dp[1] * dp[1]);
  out.error_3d_m = out.error_enu.norm();
}

// The reduced position system of a set, inverted. `states` counts 3 + clocks present.
struct Reduced {
  bool ok = false;
  int states = 3;
  double inv[6] = {};  // M^-1, same packing as Sums::a
  double g[3] = {};    // reduced right-hand side
};

template <bool kWithError>
Reduced reduce(const LinearFixer::Sums& z) {
  Reduced out;
  double m[6];
  std::copy(std::begin(z.a), std::end(z.a), m);
  double g[3] = {z.r[0], z.r[1], z.r[2]};
  double scale = std::max({m[0], m[3], m[5]});
  for (int k = 0; k < z.groups; ++k) {
    if (z.system[k] == kNoClock || !(z.w[k] > 0)) continue;
    ++out.states;
    scale = std::max(scale, z.w[k]);
    const double inv = 1.0 / z.w[k];
    const double* s = z.s[k];
    m[0] -= s[0] * s[0] * inv;
    m[1] -= s[0] * s[1] * inv;
    m[2] -= s[0] * s[2] * inv;
    m[3] -= s[1] * s[1] * inv;
    m[4] -= s[1] * s[2] * inv;
    m[5] -= s[2] * s[2] * inv;
    if constexpr (kWithError) {
      const double f = z.rc[k] * inv;
      g[0] -= s[0] * f;
      g[1] -= s[1] * f;
      g[2] -= s[2] * f;
    }
  }
  // Cofactors of the symmetric 3 x 3; the Cholesky pivots are m00, c22 / m00 and det / c22.
  // Singular geometry when one falls below 1e-12 of the largest diagonal entry of the full
  // normal matrix (the same relative test as a factorisation of it).
  const double c00 = m[3] * m[5] - m[4] * m[4], c01 = m[2] * m[4] - m[1] * m[5],
               c02 = m[1] * m[4] - m[2] * m[3], c11 = m[0] * m[5] - m[2] * m[2],
               c12 = m[1] * m[2] - m[0] * m[4], c22 = m[0] * m[3] - m[1] * m[1];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  const double tol = 1e-12 * scale;
  if (!(m[0] > tol) || !(c22 > tol * m[0]) || !(det > tol * c22)) return out;
  const double id = 1.0 / det;
  out.inv[0] = c00 * id;
  out.inv[1] = c01 * id;
  out.inv[2] = c02 * id;
  out.inv[3] = c11 * id;
  out.inv[4] = c12 * id;
  out.inv[5] = c22 * id;
  std::copy(std::begin(g), std::end(g), out.g);
  out.ok = true;
  return out;
}

}  // namespace

// One constellation at a time, so its sums stay in registers, and over a compacted list of its
// used satellites: a random 75 % used pattern costs no branch mispredictions. With
// kWithGeometry the unweighted sums (HDOP and PDOP of unequal weights) come in the same pass,
// into `geometry`: the same additions in the same order as a pass of their own with unit
// weights (w x = x exactly for w = 1), so the same bits, without the second compaction.
template <bool kWithGeometry>
void LinearFixer::accumulate(const std::uint8_t* used, const double* weight, const double* error,
                             Sums& z, Sums* geometry) const {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, r0 = 0, r1 = 0, r2 = 0;
  double b0 = 0, b1 = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0;  // unweighted A
  double w_min = HUGE_VAL, w_max = -HUGE_VAL;
  int n_used = 0;
  z.groups = static_cast<int>(group_begin_.size()) - 1;
  for (std::size_t g = 0; g + 1 < group_begin_.size(); ++g) {
    // The group's used satellites first (a branch-free compaction, 64 at a time), then plain
    // sums over them.
    double w = 0, s0 = 0, s1 = 0, s2 = 0, rc = 0;
    double n = 0, t0 = 0, t1 = 0, t2 = 0;  // unweighted W and S
    for (std::size_t base = group_begin_[g]; base < group_begin_[g + 1]; base += 64) {
      std::size_t idx[64];
      std::size_t m = 0;
      const std::size_t end = std::min(group_begin_[g + 1], base + 64);
      for (std::size_t j = base; j < end; ++j) {
        idx[m] = j;
        m += used[order_[j]] != 0;
      }
      n_used += static_cast<int>(m);
      for (std::size_t q = 0; q < m; ++q) {
        const std::size_t j = idx[q];
        const std::size_t p = static_cast<std::size_t>(order_[j]);
        const double wj = weight ? weight[p] : 1.0;
        w_min = std::min(w_min, wj);
        w_max = std::max(w_max, wj);
        const double x = sorted_[j].u[0], y = sorted_[j].u[1], zz = sorted_[j].u[2];
        const double wx = wj * x, wy = wj * y, wz = wj * zz;
        a0 += wx * x;
        a1 += wx * y;
        a2 += wx * zz;
        a3 += wy * y;
        a4 += wy * zz;
        a5 += wz * zz;
        w += wj;
        s0 += wx;
        s1 += wy;
        s2 += wz;
        const double e = error[p];
        r0 += wx * e;
        r1 += wy * e;
        r2 += wz * e;
        rc += wj * e;
        if constexpr (kWithGeometry) {
          b0 += x * x;
          b1 += x * y;
          b2 += x * zz;
          b3 += y * y;
          b4 += y * zz;
          b5 += zz * zz;
          n += 1.0;
          t0 += x;
          t1 += y;
          t2 += zz;
        }
      }
    }
    z.system[g] = sorted_[group_begin_[g]].system;
    z.w[g] = w;
    z.s[g][0] = s0;
    z.s[g][1] = s1;
    z.s[g][2] = s2;
    z.rc[g] = rc;
    if constexpr (kWithGeometry) {
      geometry->system[g] = z.system[g];
      geometry->w[g] = n;
      geometry->s[g][0] = t0;
      geometry->s[g][1] = t1;
      geometry->s[g][2] = t2;
      geometry->rc[g] = 0;
    }
  }
  z.a[0] = a0, z.a[1] = a1, z.a[2] = a2, z.a[3] = a3, z.a[4] = a4, z.a[5] = a5;
  z.r[0] = r0, z.r[1] = r1, z.r[2] = r2;
  z.n_used = n_used;
  z.w_min = w_min;
  z.w_max = w_max;
  if constexpr (kWithGeometry) {
    Sums& u = *geometry;
    u.groups = z.groups;
    u.a[0] = b0, u.a[1] = b1, u.a[2] = b2, u.a[3] = b3, u.a[4] = b4, u.a[5] = b5;
    u.r[0] = u.r[1] = u.r[2] = 0;
    u.n_used = n_used;
    u.w_min = u.w_max = n_used > 0 ? 1.0 : HUGE_VAL;
  }
}

LinearFixer::LinearFixer(const std::vector<Eigen::Vector3d>& los_enu,
                         const std::vector<int>& system, ClockMode clock) {
  std::vector<Row> rows(los_enu.size());
  std::vector<int> systems;
  for (std::size_t i = 0; i < los_enu.size(); ++i) {
    Row& row = rows[i];
    for (int k = 0; k < 3; ++k) row.u[k] = -los_enu[i][k];
    row.system = kNoClock;
    if (clock != ClockMode::Estimated) continue;
    auto it = std::find(systems.begin(), systems.end(), system.at(i));
    if (it == systems.end()) {
      if (static_cast<int>(systems.size()) == kMaxSystems)
        throw std::invalid_argument("too many constellations");
      systems.push_back(system[i]);
      it = systems.end() - 1;
    }
    row.system = static_cast<int>(it - systems.begin());
  }
  // Grouped by constellation, for accumulate().
  order_.resize(rows.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return rows[a].system < rows[b].system; });
  for (std::size_t j = 0; j < order_.size(); ++j) {
    sorted_.push_back(rows[static_cast<std::size_t>(order_[j])]);
    if (j == 0 || sorted_[j].system != sorted_[j - 1].system) group_begin_.push_back(j);
  }
  group_begin_.push_back(order_.size());
}

// Post-fit residuals e_i - u_i . dp - clock_s, with the clock of group s recovered from the
// eliminated equations: clock_s = (R_s - S_s . dp) / W_s.
void LinearFixer::write_residuals(const Sums& z, const double* dp, const std::uint8_t* used,
                                  const double* error, double* residuals) const {
  for (int g = 0; g < z.groups; ++g) {
    double clock = 0;
    if (z.system[g] != kNoClock && z.w[g] > 0) {
      clock = (z.rc[g] - (z.s[g][0] * dp[0] + z.s[g][1] * dp[1] + z.s[g][2] * dp[2])) / z.w[g];
    }
    for (std::size_t j = group_begin_[g]; j < group_begin_[g + 1]; ++j) {
      const auto p = static_cast<std::size_t>(order_[j]);
      if (!used[p]) continue;
      const double* u = sorted_[j].u;
      residuals[p] = error[p] - (u[0] * dp[0] + u[1] * dp[1] + u[2] * dp[2]) - clock;
    }
  }
}

LinearFix LinearFixer::solve(const std::uint8_t* used, const double* weight, const double* error,
                             bool with_dops, double* residuals) const {
  LinearFix out;
  Sums z, u;
  // Unequal weights need the unweighted geometry for the DOPs: gathered in the same pass.
  const bool geometry = with_dops && weight != nullptr;
  if (geometry) {
    accumulate<true>(used, weight, error, z, &u);
  } else {
    accumulate<false>(used, weight, error, z, nullptr);
  }
  out.n_used = z.n_used;
  const Reduced red = reduce<true>(z);
  out.states = red.states;  // also when unsolved: the caller can say "N satellites for M unknowns"
  if (out.n_used < red.states || !red.ok) return out;
  double dp[3];
  apply(red.inv, red.g, dp);
  finish(dp, out);
  if (residuals) write_residuals(z, dp, used, error, residuals);
  if (!with_dops) return out;
  if (z.w_min == z.w_max) {  // equal weights: the geometry is the weighted matrix / w
    dops(red.inv, z.w_min, out.hdop, out.pdop);
    return out;
  }
  const Reduced geometry_red = reduce<false>(u);
  if (geometry_red.ok) dops(geometry_red.inv, 1.0, out.hdop, out.pdop);
  return out;
}

}  // namespace canyon::receiver
