#pragma once
// Agreement between a prediction and a measurement over sites: rank correlations (how well the
// prediction orders places by their real error), the AUC of finding the worst sites, and the
// error of the values themselves. Pairs with a missing (NaN) value on either side are left out.
// A prediction of +infinity (a site the model never gives a fix) ranks worse than every other
// (ties among themselves) and is left out of the bias and RMSE only.

#include <cstddef>
#include <vector>

namespace canyon::validate {

struct Agreement {
  std::size_t n = 0;              // pairs used
  double spearman = 0;            // Pearson correlation of the ranks (ties: average ranks)
  double kendall = 0;             // Kendall's tau-b (ties on either side accounted)
  double auc_worst = 0;           // AUC of the prediction for the worst `worst_fraction` sites
  std::size_t worst = 0;          // how many sites count as worst (at least 1)
  double bias_m = 0, rmse_m = 0;  // of prediction - measurement (finite predictions)
  // Approximate 95 % intervals (NaN where undefined), for samples as small as a few dozen
  // sites: Spearman by Fisher's z with Bonett and Wright's standard error sqrt((1 + r^2/2) /
  // (n - 3)) (Psychometrika 65, 2000; n > 3); the AUC by Hanley and McNeil's standard error
  // (Radiology 143, 1982) on the logit scale. None (NaN) where they degenerate to a point: a
  // Spearman of +-1, an AUC of 0 or 1.
  // Measured coverage with 19-20 sites: rank_statistics_test.cpp.
  double spearman_lo = 0, spearman_hi = 0, auc_lo = 0, auc_hi = 0;
};

// Average ranks, 1-based (ties get the mean of the ranks they span).
std::vector<double> average_ranks(const std::vector<double>& v);

// `values` where `where` has a value, NaN elsewhere: a baseline restricted to the sites a
// prediction has, so that both are compared on the same sites.
std::vector<double> on_sites_of(const std::vector<double>& values,
                                const std::vector<double>& where);

// NaN when fewer than 3 pairs (or a side is constant): no correlation to speak of.
Agreement agreement(const std::vector<double>& predicted, const std::vector<double>& measured,
                    double worst_fraction = 0.3);

// The ROC curve of the prediction as a detector of the worst sites (the same worst set as
// agreement()): from (0, 0) to (1, 1), one point per distinct predicted value, highest first;
// predictions tied across both sets give a diagonal segment, so the area under the curve
// (trapezoids) is agreement()'s auc_worst. Empty when there are fewer than 3 pairs.
struct RocPoint {
  double false_positive_rate = 0, true_positive_rate = 0;
};
std::vector<RocPoint> roc_worst(const std::vector<double>& predicted,
                                const std::vector<double>& measured, double worst_fraction = 0.3);

}  // namespace canyon::validate
