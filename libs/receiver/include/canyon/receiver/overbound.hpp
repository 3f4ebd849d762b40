#pragma once
// Gaussian overbounds of measured pseudorange residuals: the error model integrity needs (a
// protection level is only as safe as the sigma it is computed with). Following DeCleene's CDF
// overbounding (ION GPS 2000) in the tails, paired with a bias as in Rife's paired overbounding
// (2004/2006), so a skewed or offset distribution is bounded without inflating sigma for it:
//
//   below: the bound N(-b_lo, sigma) has a CDF at least the true one for every x <= -b_lo;
//   above: the bound N(+b_hi, sigma) has a tail (1 - CDF) at least the true one for x >= b_hi.
//
// The true CDF is not known; what is bounded at each sample is the 95 % Clopper-Pearson upper
// confidence limit of its tail probability (k of n samples at or beyond it), so a small sample
// gets a wider bound and the farthest sample always counts. The bias is the median's offset
// (|median|; for a one-sided bound, as for NLOS signals whose path only ever adds range, the
// median above and none below) plus the envelope's margin at the centre (shrinking as
// 1/sqrt(n)); sigma is then the smallest that bounds every sample of both tails. Beyond the
// farthest sample nothing is measured: the Gaussian shape is the model's assumption there, as in
// every overbound.

#include <vector>

namespace canyon::receiver {

struct OverboundOptions {
  double confidence = 0.95;     // of each tail probability's upper limit
  bool one_sided = false;       // bias only above (NLOS): b_lo = 0
  double sigma_floor_m = 0.01;  // never below (a bin of identical residuals)
};

struct Overbound {
  long n = 0;
  double sigma_m = 0;
  double bias_lo_m = 0, bias_hi_m = 0;  // >= 0; bias_lo_m = bias_hi_m unless one-sided
};

// Throws std::invalid_argument for fewer than 2 samples or a non-finite one.
Overbound fit_overbound(std::vector<double> residuals_m, const OverboundOptions& options = {});

// The worst shortfall of the bound at the samples: max over the tail samples of the
// envelope's tail probability minus the bound's (<= 0: the bound holds at every sample). The
// independent check of fit_overbound() (each sample, the bound's CDF from std::erfc).
double overbound_shortfall(std::vector<double> residuals_m, const Overbound& bound,
                           double confidence = 0.95);

// The one-sided Clopper-Pearson upper limit of a probability with k successes in n trials.
double clopper_pearson_upper(long k, long n, double confidence);

}  // namespace canyon::receiver
