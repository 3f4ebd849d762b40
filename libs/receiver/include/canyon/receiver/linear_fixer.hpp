#pragma once
// Fast fixes for map cells. A cell's simulated pseudoranges differ from the true ranges by
// metres while the ranges are 20,000 km, so one Gauss-Newton step from the truth is exact to
// ~ eps^2 / range (1e-5 m for eps = 50 m): the fix error is the linear solution
//   dx = (H^T W H)^-1 H^T W eps,
// with H built from line-of-sight unit vectors in ENU. Those are shared by every cell of a layer
// at one epoch (the parallax across a 1 km area changes them by 5e-5 rad, i.e. 1 mm of error for
// a 20 m pseudorange error), so a LinearFixer is built once per (layer, epoch) and solve() only
// accumulates the normal equations of the satellites a cell uses. Stack-sized matrices: no
// allocation per fix. Immutable after construction: thread-safe.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "canyon/receiver/position_fix.hpp"

namespace canyon::receiver {

struct LinearFix {
  bool ok = false;
  Eigen::Vector3d error_enu{0, 0, 0};
  double error_h_m = 0, error_3d_m = 0, hdop = 0, pdop = 0;
  int n_used = 0;
  int states = 0;  // unknowns solved for: 3 + one clock per constellation used (estimated mode)
};

class LinearFixer {
 public:
  static constexpr int kMaxSystems = 7;

  // `los_enu[i]`: unit vector receiver -> satellite i in ENU; `system[i]`: constellation key.
  LinearFixer(const std::vector<Eigen::Vector3d>& los_enu, const std::vector<int>& system,
              ClockMode clock);

  // `used[i]` non-zero for satellites in the fix, with weight w[i] and pseudorange error e[i].
  // `with_dops` adds HDOP/PDOP (a second factorisation when weights are not all equal).
  LinearFix solve(const std::uint8_t* used, const double* weight, const double* error,
                  bool with_dops = true) const;

  std::size_t satellites() const { return los_.size(); }

  // Per-thread memo of factorised normal matrices keyed by the set of used satellites. Exact
  // reuse: with weights that depend on the satellite only (1, or its elevation, the same for
  // every cell of a layer), the normal matrix and the DOPs depend on nothing but the set.
  class Cache {
   public:
    explicit Cache(std::size_t max_entries = 4096) : max_entries_(max_entries) {}
    std::size_t hits = 0, misses = 0;

   private:
    friend class LinearFixer;
    struct Entry {
      bool ok = false;
      int states = 0;
      std::array<std::int8_t, 3 + kMaxSystems> map{};
      double factor[3 + kMaxSystems][3 + kMaxSystems] = {};  // Cholesky factor, solver layout
      double hdop = 0, pdop = 0;
    };
    std::size_t max_entries_;
    std::unordered_map<std::uint64_t, Entry> entries_;
  };

  // As solve(), for at most 64 satellites with per-satellite weights `weight` fixed for the
  // layer; factorisations are memoised in `cache` (one per thread).
  // With `residuals` (one per satellite), the used satellites' post-fit residuals
  // e_i - H_i dx are written there (for RAIM).
  LinearFix solve_cached(const std::uint8_t* used, const double* weight, const double* error,
                         Cache& cache, double* residuals = nullptr) const;

 private:
  std::vector<Eigen::Vector3d> los_;
  std::vector<int> column_;  // clock column of each satellite's system (3..), or -1
  int n_clock_columns_ = 0;
  ClockMode clock_;
};

}  // namespace canyon::receiver
