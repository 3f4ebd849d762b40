#pragma once
// The validation stage (`canyon validate`): the per-point prediction of `canyon probe` at every
// site and every epoch of a window, summarised like a measurement (percentiles of the
// horizontal error over the epochs, the fraction without a fix), then compared with the
// measured columns of the sites file (rank_statistics.hpp).
//   DIR/sites.csv     one row per site: predictions, then the carried (measured) columns
//   DIR/summary.json  per measured column: agreement overall and per class; inputs, settings

#include <optional>
#include <string>
#include <vector>

#include "canyon/core/reporter.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/store/slot_choice.hpp"
#include "point_probe.hpp"

namespace canyon::validate {

// What pred_p50_m / pred_p95_m / pred_mean_m are statistics of, per epoch with a fix.
enum class SiteStatistic {
  // The horizontal error against the site point, with the receiver's open-sky floor.
  Error,
  // The horizontal distance of the fix from the median fix of the window (the component-wise
  // median of east and north, per receiver point): the scatter a measurement around its own
  // median reports, in which a constant bias does not show. No floor: the fix's wander comes
  // from the model (code noise, multipath phase, paths that come and go).
  Scatter,
};

struct ValidationOptions {
  std::string sites;
  probe::ProbeRequest probe;     // buildings, load, navigation, receiver, snap_m, engine
  std::string receiver_profile;  // as named, for the summary
  // The window of every site without its own (the sites file's from, to); none: every site
  // must have its own.
  std::optional<geo::GpsTime> from, to;
  double step_s = 60;
  SiteStatistic statistic = SiteStatistic::Error;
  // How far the site's true position may be from its coordinates against the city model
  // (surveyed point vs footprints), metres. Above 0 a site is predicted at the point and at 12
  // more around it (6 at half this radius, 6 at it) that are outside every building at the
  // receiver's height, and its statistics are over all of them and every epoch: what the
  // measurement's error distribution is when its position is known only to this radius.
  double position_uncertainty_m = 0;
  // The length of one measurement session, seconds (0: the whole window). Above 0, pred_p50_m
  // and pred_p95_m are the means over every session of this length in the window of the
  // session's percentiles (session_statistics.hpp): what a site measured once, at an unknown
  // time of the window, for this long reports.
  double session_s = 0;
  // A guard like map's --max-pairs: runs of more site-epochs than this are refused unless
  // `yes`. A site-epoch costs ~6.6 ms of CPU (the Shibuya scatter run: 7,282 in 47.9 s), so
  // 1 million is about 2 hours; a month at 1 s (2.6 million per site, Issue 38's example) is
  // refused, the documented runs (at most ~240,000) are not.
  double max_site_epochs = 1e6;
  bool yes = false;
  std::string out;
};

struct ValidationOutcome {
  std::size_t sites = 0, predicted = 0, epochs = 0;
};

// Throws InputError for bad inputs (the sites file, buildings, navigation; a site with no window
// of its own when no common one is given).
ValidationOutcome run_validation(const ValidationOptions& options, Reporter& reporter);

// The same comparison from a map store (`canyon validate --store`): each site read from one
// published slot's bands (error_p50_m, error_p95_m, error_mean_m, nofix_frac) at the height
// layer nearest its height_agl_m, snapped out of obstacle cells as `canyon sample` does.
struct StoreValidationOptions {
  std::string sites, store;
  // The slot (its id or an instant in it); none: the store's only published slot.
  std::optional<store::SlotChoice> slot;
  double snap_m = 3;
  std::string out;
};
// Throws InputError for a bad sites file, std::runtime_error for a store without the bands or
// the slot.
ValidationOutcome run_store_validation(const StoreValidationOptions& options, Reporter& reporter);

}  // namespace canyon::validate
