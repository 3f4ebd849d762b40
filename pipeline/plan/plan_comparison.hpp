#pragma once
// Comparisons that isolate the planner (the plan stage's comparison.csv and paired.csv): the
// planners on the same requests, either at one height layer (every layer in turn, the paper's
// Table 3) or each at the height its own selection rule chose (Table 4: P(h) for every
// planner by default, --baseline-height). Means are over the requests every compared planner
// solved on that basis; the others are counted as excluded, never silently dropped. Paired
// differences of each planner against the conventional one carry percentile-bootstrap 95 %
// intervals over the requests (2,000 resamples, fixed seed: the same inputs give the same
// file).

#include <string>
#include <vector>

#include "planner_kind.hpp"
#include "route_planner.hpp"

namespace canyon::planner {

// What a comparison needs of one route.
struct RouteFigures {
  PlannerKind planner = PlannerKind::Proposed;
  double height_m = 0;
  bool found = false, chosen = false;
  double distance_m = 0, mean_error_m = 0, mean_cp = 0, p = 0;
  double mean_availability = NAN;  // with an alert limit (route_planner.hpp)
};

// One request's routes (all planners, all heights) in compact form.
struct RequestFigures {
  std::string id;
  std::vector<RouteFigures> routes;
};
RequestFigures figures_of(const RequestResult& result);

// A mean with its 95 % interval.
struct Estimate {
  double value = 0, low = 0, high = 0;
};

// Percentile-bootstrap interval of the mean of `x` (NaN interval for fewer than 2 values).
Estimate bootstrap_mean(const std::vector<double>& x, int resamples = 2000,
                        unsigned long long seed = 20261218);
// Of mean(a) / mean(b) - 1 over paired values (resampling the pairs together), in percent.
Estimate bootstrap_relative(const std::vector<double>& a, const std::vector<double>& b,
                            int resamples = 2000, unsigned long long seed = 20261218);

// One row of comparison.csv: a planner's means on a basis ("height" at height_m, or
// "chosen"), over the requests every compared planner solved there.
struct ComparisonRow {
  std::string basis;      // "height" | "chosen"
  double height_m = NAN;  // the layer (basis height); NaN for chosen
  PlannerKind planner = PlannerKind::Proposed;
  long n = 0, excluded = 0;
  double mean_distance_m = NAN, mean_error_m = NAN, mean_cp = NAN, mean_height_m = NAN,
         mean_p = NAN, mean_availability = NAN;
};

// One row of paired.csv: planner - conventional on the same requests, for one metric.
struct PairedRow {
  std::string basis;
  double height_m = NAN;
  PlannerKind planner = PlannerKind::Proposed;
  std::string metric;  // distance_m | mean_error_m | mean_cp
  long n = 0;
  Estimate difference, relative_pct;
};

struct Comparison {
  std::vector<ComparisonRow> rows;
  std::vector<PairedRow> paired;
};

// The comparisons over a batch's requests, for the planners that were run (proposed-3d is
// not compared: it has no single height).
Comparison compare(const std::vector<RequestFigures>& requests,
                   const std::vector<PlannerKind>& planners);

// With `availability` (planned with an alert limit) a last column mean_availability.
std::string comparison_csv(const Comparison& c, bool availability = false);
std::string paired_csv(const Comparison& c);

}  // namespace canyon::planner
