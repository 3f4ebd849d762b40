#pragma once
// RAIM-style fault detection and exclusion on a cell's fix: the post-fit residuals' weighted
// sum of squares over sigma^2 is tested against the chi-square threshold for the redundancy
// (satellites - unknowns) at the false-alarm probability; while the test fails and a satellite
// can still be identified (redundancy >= 2), the one with the largest weighted squared
// residual is excluded and the fix recomputed. What a receiver with RAIM does with an NLOS
// signal whose error is large compared with the others.

#include <cstdint>

#include "canyon/receiver/linear_fixer.hpp"
#include "canyon/receiver/receiver_settings.hpp"

namespace canyon::receiver {

struct RaimFix {
  LinearFix fix;
  int excluded = 0;    // satellites removed by the test
  bool alarm = false;  // the test still fails but nothing more can be excluded
};

// The x with P(chi2_dof > x) = p, from the regularised incomplete gamma function (to ~1e-12).
double chi2_threshold(double p, int dof);

// `used` (one flag per satellite) is updated: excluded satellites are cleared.
RaimFix raim_fix(const LinearFixer& fixer, std::uint8_t* used, const double* weight,
                 const double* error, const RaimOptions& options);

}  // namespace canyon::receiver
