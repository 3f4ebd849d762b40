#pragma once
// Fast fixes for map cells. A cell's simulated pseudoranges differ from the true ranges by
// metres while the ranges are 20,000 km, so one Gauss-Newton step from the truth is exact to
// ~ eps^2 / range (1e-5 m for eps = 50 m): the fix error is the linear solution
//   dx = (H^T W H)^-1 H^T W eps,
// with H built from line-of-sight unit vectors in ENU. Those are shared by every cell of a layer
// at one epoch (the parallax across a 1 km area changes them by 5e-5 rad, i.e. 1 mm of error for
// a 20 m pseudorange error), so a LinearFixer is built once per (layer, epoch) and solve() only
// accumulates the normal equations of the satellites a cell uses, with the clocks eliminated in
// closed form (one 3 x 3 system per cell; see linear_fixer.cpp). Stack-sized: no allocation per
// fix. Immutable after construction: thread-safe.

#include <Eigen/Core>
#include <array>
#include <cstdint>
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
  // `with_dops` adds HDOP/PDOP (a second accumulation when weights are not all equal). With
  // `residuals` (one per satellite), the used satellites' post-fit residuals e_i - H_i dx are
  // written there (for RAIM).
  LinearFix solve(const std::uint8_t* used, const double* weight, const double* error,
                  bool with_dops = true, double* residuals = nullptr) const;

  std::size_t satellites() const { return sorted_.size(); }

  struct Sums;  // normal-equation sums of one satellite set (opaque: linear_fixer.cpp)

 private:
  // One satellite's design row: u = -line of sight (ENU), and its clock slot (kMaxSystems when
  // no clock is estimated for it).
  struct Row {
    double u[3];
    int system;
  };
  template <bool kWithGeometry>
  void accumulate(const std::uint8_t* used, const double* weight, const double* error, Sums& z,
                  Sums* geometry) const;
  void write_residuals(const Sums& z, const double* dp, const std::uint8_t* used,
                       const double* error, double* residuals) const;

  std::vector<Row> sorted_;               // the satellites' rows grouped by constellation
  std::vector<int> order_;                // sorted_[j] is the caller's satellite order_[j]
  std::vector<std::size_t> group_begin_;  // constellation groups of sorted_, plus the end
};

}  // namespace canyon::receiver
