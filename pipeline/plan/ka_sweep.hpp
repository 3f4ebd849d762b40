#pragma once
// The paper's Table 5: the proposed planner over a batch at each of several ka (mu fixed),
// every request at that ka (the manifest's own ka ignored), height by P(h); per ka the mean
// distance, error, CP and height of the chosen routes over the requests solved at every ka
// (the others counted as excluded). Written to ka_sweep.csv in the batch's output directory;
// each ka's own outputs go to a scratch directory that is removed afterwards.

#include <string>
#include <vector>

#include "canyon/core/reporter.hpp"
#include "plan_batch.hpp"

namespace canyon::planner {

struct KaSweepRow {
  double ka = 0;
  long n = 0, excluded = 0;
  double mean_distance_m = NAN, mean_error_m = NAN, mean_cp = NAN, mean_height_m = NAN;
};

// 0, 0.1, ..., 1.
std::vector<double> default_ka_sweep();

// Plans the batch of `options` (planners and ka replaced) once per ka; writes ka_sweep.csv
// into options.out and returns its rows.
std::vector<KaSweepRow> run_ka_sweep(const PlanBatchOptions& options,
                                     const std::vector<double>& kas, Reporter& reporter);

std::string ka_sweep_csv(const std::vector<KaSweepRow>& rows, double mu);

}  // namespace canyon::planner
