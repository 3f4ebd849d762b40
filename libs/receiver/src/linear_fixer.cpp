#include "canyon/receiver/linear_fixer.hpp"

#include <algorithm>
#include <cmath>

namespace canyon::receiver {
namespace {

constexpr int kMaxStates = 3 + LinearFixer::kMaxSystems;

// Lower-triangular Cholesky factor in place (a = L L^T, lower triangle used; the diagonal
// stores 1 / L_jj). False when a pivot
// falls below 1e-12 of the largest diagonal entry: singular geometry.
bool cholesky(double (*a)[kMaxStates], int n, double scale) {
  for (int j = 0; j < n; ++j) {
    double d = a[j][j];
    for (int k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    if (!(d > 1e-12 * scale)) return false;
    // The diagonal holds the pivot's reciprocal: the solves then only multiply.
    const double inv = 1.0 / std::sqrt(d);
    a[j][j] = inv;
    for (int i = j + 1; i < n; ++i) {
      double v = a[i][j];
      for (int k = 0; k < j; ++k) v -= a[i][k] * a[j][k];
      a[i][j] = v * inv;
    }
  }
  return true;
}

void cholesky_solve(const double (*l)[kMaxStates], int n, const double* b, double* x) {
  double y[kMaxStates];
  for (int i = 0; i < n; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= l[i][k] * y[k];
    y[i] = v * l[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k < n; ++k) v -= l[k][i] * x[k];
    x[i] = v * l[i][i];
  }
}

}  // namespace

LinearFixer::LinearFixer(const std::vector<Eigen::Vector3d>& los_enu,
                         const std::vector<int>& system, ClockMode clock)
    : los_(los_enu), column_(los_enu.size(), -1), clock_(clock) {
  if (clock == ClockMode::Estimated) {
    std::vector<int> systems;
    for (std::size_t i = 0; i < system.size(); ++i) {
      auto it = std::find(systems.begin(), systems.end(), system[i]);
      if (it == systems.end()) {
        if (static_cast<int>(systems.size()) == kMaxSystems)
          throw std::invalid_argument("too many constellations");
        systems.push_back(system[i]);
        it = systems.end() - 1;
      }
      column_[i] = 3 + static_cast<int>(it - systems.begin());
    }
    n_clock_columns_ = static_cast<int>(systems.size());
  }
}

LinearFix LinearFixer::solve(const std::uint8_t* used, const double* weight, const double* error,
                             bool with_dops) const {
  LinearFix out;
  // Only the clock columns of constellations with a used satellite enter the solution.
  int map[kMaxStates];
  for (int k = 0; k < kMaxStates; ++k) map[k] = -1;
  int states = 3;
  bool equal_weights = true;
  double w0 = -1;
  for (std::size_t i = 0; i < los_.size(); ++i) {
    if (!used[i]) continue;
    ++out.n_used;
    if (w0 < 0) w0 = weight[i];
    equal_weights = equal_weights && weight[i] == w0;
    if (column_[i] >= 0 && map[column_[i]] < 0) map[column_[i]] = states++;
  }
  if (out.n_used < states) return out;
  // Normal equations accumulated in plain arrays (lower triangle), then factorised once.
  double nw[kMaxStates][kMaxStates] = {}, nu[kMaxStates][kMaxStates] = {}, b[kMaxStates] = {};
  const bool need_unweighted = with_dops && !equal_weights;
  for (std::size_t i = 0; i < los_.size(); ++i) {
    if (!used[i]) continue;
    const double row[3] = {-los_[i].x(), -los_[i].y(), -los_[i].z()};
    const double wi = weight[i], ei = error[i];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c <= r; ++c) nw[r][c] += wi * row[r] * row[c];
      b[r] += wi * row[r] * ei;
    }
    if (need_unweighted) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c <= r; ++c) nu[r][c] += row[r] * row[c];
      }
    }
    if (column_[i] >= 0) {
      const int k = map[column_[i]];
      for (int c = 0; c < 3; ++c) nw[k][c] += wi * row[c];
      nw[k][k] += wi;
      b[k] += wi * ei;
      if (need_unweighted) {
        for (int c = 0; c < 3; ++c) nu[k][c] += row[c];
        nu[k][k] += 1.0;
      }
    }
  }
  // In-place Cholesky (the normal matrix is symmetric positive definite unless the geometry is
  // singular, which shows as a vanishing pivot relative to the largest diagonal entry).
  double scale = 0;
  for (int r = 0; r < states; ++r) scale = std::max(scale, nw[r][r]);
  if (!cholesky(nw, states, scale)) return out;
  double dx[kMaxStates];
  cholesky_solve(nw, states, b, dx);
  out.ok = true;
  out.error_enu = Eigen::Vector3d(dx[0], dx[1], dx[2]);
  out.error_h_m = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
  out.error_3d_m = out.error_enu.norm();
  if (with_dops) {
    // Only the position block's diagonal of (H^T H)^-1 is needed: three solves.
    double(*f)[kMaxStates] = nw;
    if (need_unweighted) {
      double su = 0;
      for (int r = 0; r < states; ++r) su = std::max(su, nu[r][r]);
      if (!cholesky(nu, states, su)) return out;
      f = nu;
    }
    double q[3];
    for (int k = 0; k < 3; ++k) {
      double e[kMaxStates] = {}, x[kMaxStates];
      e[k] = 1.0;
      cholesky_solve(f, states, e, x);
      q[k] = need_unweighted ? x[k] : x[k] * w0;
    }
    out.hdop = std::sqrt(q[0] + q[1]);
    out.pdop = std::sqrt(q[0] + q[1] + q[2]);
  }
  return out;
}

LinearFix LinearFixer::solve_cached(const std::uint8_t* used, const double* weight,
                                    const double* error, Cache& cache) const {
  if (los_.size() > 64) return solve(used, weight, error);
  std::uint64_t key = 0;
  for (std::size_t i = 0; i < los_.size(); ++i) {
    if (used[i]) key |= std::uint64_t{1} << i;
  }
  auto it = cache.entries_.find(key);
  if (it == cache.entries_.end()) {
    ++cache.misses;
    if (cache.entries_.size() >= cache.max_entries_) cache.entries_.clear();
    Cache::Entry e;
    int map[kMaxStates];
    for (int& m : map) m = -1;
    int states = 3;
    int n_used = 0;
    for (std::size_t i = 0; i < los_.size(); ++i) {
      if (!used[i]) continue;
      ++n_used;
      if (column_[i] >= 0 && map[column_[i]] < 0) map[column_[i]] = states++;
    }
    for (int k = 0; k < kMaxStates; ++k)
      e.map[static_cast<std::size_t>(k)] = static_cast<std::int8_t>(map[k]);
    e.states = states;
    double nw[kMaxStates][kMaxStates] = {}, nu[kMaxStates][kMaxStates] = {};
    for (std::size_t i = 0; i < los_.size(); ++i) {
      if (!used[i]) continue;
      const double row[3] = {-los_[i].x(), -los_[i].y(), -los_[i].z()};
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c <= r; ++c) {
          nw[r][c] += weight[i] * row[r] * row[c];
          nu[r][c] += row[r] * row[c];
        }
      }
      if (column_[i] >= 0) {
        const int k = map[column_[i]];
        for (int c = 0; c < 3; ++c) {
          nw[k][c] += weight[i] * row[c];
          nu[k][c] += row[c];
        }
        nw[k][k] += weight[i];
        nu[k][k] += 1.0;
      }
    }
    double scale = 0, su = 0;
    for (int r = 0; r < states; ++r) {
      scale = std::max(scale, nw[r][r]);
      su = std::max(su, nu[r][r]);
    }
    e.ok = n_used >= states && cholesky(nw, states, scale) && cholesky(nu, states, su);
    if (e.ok) {
      double q[3];
      for (int k = 0; k < 3; ++k) {
        double unit[kMaxStates] = {}, x[kMaxStates];
        unit[k] = 1.0;
        cholesky_solve(nu, states, unit, x);
        q[k] = x[k];
      }
      e.hdop = std::sqrt(q[0] + q[1]);
      e.pdop = std::sqrt(q[0] + q[1] + q[2]);
      for (int r = 0; r < states; ++r) {
        for (int c = 0; c <= r; ++c) e.factor[r][c] = nw[r][c];
      }
    }
    it = cache.entries_.emplace(key, e).first;
  } else {
    ++cache.hits;
  }
  const Cache::Entry& e = it->second;
  LinearFix out;
  out.n_used = __builtin_popcountll(key);
  if (!e.ok) return out;
  double b[kMaxStates] = {};
  for (std::size_t i = 0; i < los_.size(); ++i) {
    if (!used[i]) continue;
    const double we = weight[i] * error[i];
    b[0] -= los_[i].x() * we;
    b[1] -= los_[i].y() * we;
    b[2] -= los_[i].z() * we;
    if (column_[i] >= 0) b[e.map[static_cast<std::size_t>(column_[i])]] += we;
  }
  double dx[kMaxStates];
  cholesky_solve(e.factor, e.states, b, dx);
  out.ok = true;
  out.error_enu = Eigen::Vector3d(dx[0], dx[1], dx[2]);
  out.error_h_m = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
  out.error_3d_m = out.error_enu.norm();
  out.hdop = e.hdop;
  out.pdop = e.pdop;
  return out;
}

}  // namespace canyon::receiver
