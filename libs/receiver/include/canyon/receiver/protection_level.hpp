#pragma once
// Horizontal protection levels of a weighted least-squares fix, ARAIM-style (the EU-US
// Working Group C ARAIM reference algorithm's multiple-hypothesis solution separation, as in
// Blanch et al., "Baseline advanced RAIM user algorithm and possible improvements", IEEE TAES
// 2015), for the horizontal axes only:
//
//   per axis q (east, north), HPL_q solves
//     2 Q((HPL_q - b_q0) / s_q0) + sum_k p_k Q((HPL_q - T_qk - b_qk) / s_qk) = P_q,
//   with s_qk, b_qk the standard deviation and bias bound of the subset solution without fault
//   mode k (one satellite; or one constellation), T_qk = K_fa s_ss,qk its solution-separation
//   threshold (K_fa = Q^-1(p_fa / (4 N_modes))), and P_q = (p_hmi - p_not_monitored) / 2;
//   HPL = sqrt(HPL_east^2 + HPL_north^2).
//
// Fault modes whose subset cannot be solved (too few satellites left) are not monitored: their
// prior probability is taken from the integrity budget; when it exceeds it, no protection
// level exists (unavailable). Fault-free only (p_sat = p_const = 0): HPL_q = b_q0 + s_q0
// Q^-1(P_q / 2), the closed form the tests check.
//
// The errors' sigma and bias come from the error model (receiver/error_model.hpp); the same
// sigma serves integrity and accuracy (canyon has no separate continuity model).

#include <string>
#include <vector>

namespace canyon::receiver {

struct IntegrityBudget {
  double p_hmi = 1e-7;    // horizontal integrity risk per epoch
  double p_fa = 1e-5;     // horizontal false-alarm (continuity) allocation
  double p_sat = 1e-5;    // prior probability of one satellite's fault
  double p_const = 1e-4;  // prior probability of one constellation's fault (>= 2 constellations)
};

struct IntegritySignal {
  double az_rad = 0, el_rad = 0;
  int system = 0;      // receiver clock column (any ids; equal ids share a clock)
  double sigma_m = 1;  // overbounding sigma of its pseudorange error
  double bias_m = 0;   // bias bound (the larger of the overbound's biases)
};

struct ProtectionLevel {
  bool available = false;
  double hpl_m = 0;                            // the solution-separation HPL
  double hpl_east_m = 0, hpl_north_m = 0;      // its axes'
  double hpl_ff_m = 0;                         // the fault-free HPL (no fault modes)
  double sigma_east_m = 0, sigma_north_m = 0;  // all-in-view solution's
  int modes = 0;                               // fault modes monitored
  double p_not_monitored = 0;
  std::string reason;  // why unavailable
};

ProtectionLevel horizontal_protection_level(const std::vector<IntegritySignal>& signals,
                                            const IntegrityBudget& budget);

// Q(x) = P(N(0,1) > x) and its inverse.
double gaussian_tail(double x);
double gaussian_tail_inverse(double p);

}  // namespace canyon::receiver
