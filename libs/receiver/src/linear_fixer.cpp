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

namespace {

// The state layout of one satellite set: position (0-2), then one clock column per constellation
// that has a used satellite, in order of first use.
struct Layout {
  int map[kMaxStates];  // clock column of the fixer -> state index, -1 if unused
  int states = 3;
  int n_used = 0;
};

Layout make_layout(const std::vector<int>& column, const std::uint8_t* used) {
  Layout layout;
  for (int& m : layout.map) m = -1;
  for (std::size_t i = 0; i < column.size(); ++i) {
    if (!used[i]) continue;
    ++layout.n_used;
    if (column[i] >= 0 && layout.map[column[i]] < 0) layout.map[column[i]] = layout.states++;
  }
  return layout;
}

// Normal equations (lower triangles) of the used satellites: weighted `nw` and right-hand side
// `b`; when `nu` is given also the unweighted matrix for the DOPs.
void accumulate(const std::vector<Eigen::Vector3d>& los, const std::vector<int>& column,
                const Layout& layout, const std::uint8_t* used, const double* weight,
                const double* error, double (*nw)[kMaxStates], double* b,
                double (*nu)[kMaxStates]) {
  for (std::size_t i = 0; i < los.size(); ++i) {
    if (!used[i]) continue;
    const double row[3] = {-los[i].x(), -los[i].y(), -los[i].z()};
    const double wi = weight[i], wei = error ? weight[i] * error[i] : 0.0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c <= r; ++c) nw[r][c] += wi * row[r] * row[c];
      if (b) b[r] += row[r] * wei;
      if (nu) {
        for (int c = 0; c <= r; ++c) nu[r][c] += row[r] * row[c];
      }
    }
    if (column[i] >= 0) {
      const int k = layout.map[column[i]];
      for (int c = 0; c < 3; ++c) nw[k][c] += wi * row[c];
      nw[k][k] += wi;
      if (b) b[k] += wei;
      if (nu) {
        for (int c = 0; c < 3; ++c) nu[k][c] += row[c];
        nu[k][k] += 1.0;
      }
    }
  }
}

// Factorises in place; false for a singular geometry (see cholesky()).
bool factorise(double (*a)[kMaxStates], int states) {
  double scale = 0;
  for (int r = 0; r < states; ++r) scale = std::max(scale, a[r][r]);
  return cholesky(a, states, scale);
}

// HDOP and PDOP from the factor of H^T W H scaled by `w` (1 / weight for equal weights, so the
// result is the unweighted geometry): only the position block's diagonal, three solves.
void position_dops(const double (*factor)[kMaxStates], int states, double w, double& hdop,
                   double& pdop) {
  double q[3];
  for (int k = 0; k < 3; ++k) {
    double unit[kMaxStates] = {}, x[kMaxStates];
    unit[k] = 1.0;
    cholesky_solve(factor, states, unit, x);
    q[k] = x[k] * w;
  }
  hdop = std::sqrt(q[0] + q[1]);
  pdop = std::sqrt(q[0] + q[1] + q[2]);
}

void finish(const double* dx, LinearFix& out) {
  out.ok = true;
  out.error_enu = Eigen::Vector3d(dx[0], dx[1], dx[2]);
  out.error_h_m = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
  out.error_3d_m = out.error_enu.norm();
}

}  // namespace

LinearFix LinearFixer::solve(const std::uint8_t* used, const double* weight, const double* error,
                             bool with_dops) const {
  LinearFix out;
  const Layout layout = make_layout(column_, used);
  out.n_used = layout.n_used;
  if (out.n_used < layout.states) return out;
  bool equal_weights = true;
  double w0 = -1;
  for (std::size_t i = 0; i < los_.size(); ++i) {
    if (!used[i]) continue;
    if (w0 < 0) w0 = weight[i];
    equal_weights = equal_weights && weight[i] == w0;
  }
  const bool need_unweighted = with_dops && !equal_weights;
  double nw[kMaxStates][kMaxStates] = {}, nu[kMaxStates][kMaxStates] = {}, b[kMaxStates] = {};
  accumulate(los_, column_, layout, used, weight, error, nw, b, need_unweighted ? nu : nullptr);
  if (!factorise(nw, layout.states)) return out;
  double dx[kMaxStates];
  cholesky_solve(nw, layout.states, b, dx);
  finish(dx, out);
  out.states = layout.states;
  if (with_dops) {
    if (need_unweighted) {
      if (!factorise(nu, layout.states)) return out;
      position_dops(nu, layout.states, 1.0, out.hdop, out.pdop);
    } else {
      position_dops(nw, layout.states, w0, out.hdop, out.pdop);
    }
  }
  return out;
}

LinearFix LinearFixer::solve_cached(const std::uint8_t* used, const double* weight,
                                    const double* error, Cache& cache, double* residuals) const {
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
    const Layout layout = make_layout(column_, used);
    for (int k = 0; k < kMaxStates; ++k) {
      e.map[static_cast<std::size_t>(k)] = static_cast<std::int8_t>(layout.map[k]);
    }
    e.states = layout.states;
    double nu[kMaxStates][kMaxStates] = {};
    accumulate(los_, column_, layout, used, weight, nullptr, e.factor, nullptr, nu);
    e.ok =
        layout.n_used >= layout.states && factorise(e.factor, e.states) && factorise(nu, e.states);
    if (e.ok) position_dops(nu, e.states, 1.0, e.hdop, e.pdop);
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
  finish(dx, out);
  out.states = e.states;
  out.hdop = e.hdop;
  out.pdop = e.pdop;
  if (residuals) {
    // Row i of H is (-los_i, +1 in its clock column): residual = e_i + los_i . dx - clock.
    for (std::size_t i = 0; i < los_.size(); ++i) {
      if (!used[i]) continue;
      double r = error[i] + los_[i].x() * dx[0] + los_[i].y() * dx[1] + los_[i].z() * dx[2];
      if (column_[i] >= 0) r -= dx[e.map[static_cast<std::size_t>(column_[i])]];
      residuals[i] = r;
    }
  }
  return out;
}

}  // namespace canyon::receiver
