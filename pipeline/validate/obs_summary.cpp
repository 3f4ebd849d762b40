#include "obs_summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "canyon/core/percentile.hpp"
#include "rank_statistics.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;

Json num(double v) {
  return std::isfinite(v) ? Json(v) : Json();
}

bool has_path(const std::string& c) {
  return c == "los" || c == "multipath" || c == "nlos";
}

Json spearman_block(const std::vector<double>& pred, const std::vector<double>& meas) {
  const Agreement a = agreement(pred, meas);
  return {{"n", a.n},
          {"spearman", num(a.spearman)},
          {"spearman_ci95",
           std::isfinite(a.spearman_lo) ? Json::array({a.spearman_lo, a.spearman_hi}) : Json()}};
}

Json distribution(std::vector<double> v) {
  std::vector<double> a;
  for (double x : v) a.push_back(std::abs(x));
  return {{"n", v.size()},
          {"median", num(v.empty() ? NAN : percentile(v, 0.5))},
          {"p05", num(v.empty() ? NAN : percentile(v, 0.05))},
          {"p95", num(v.empty() ? NAN : percentile(v, 0.95))},
          {"abs_median", num(a.empty() ? NAN : percentile(a, 0.5))},
          {"abs_p95", num(a.empty() ? NAN : percentile(a, 0.95))}};
}

Json satellite_block(const std::vector<const SatelliteRow*>& rows) {
  // Visibility: a predicted path (los, multipath, nlos) against tracked.
  long tp = 0, fn = 0, fp = 0, tn = 0;
  std::map<std::string, std::vector<double>> cn0_by_class, residual_by_class;
  std::map<std::string, long> rows_by_class, tracked_by_class;
  std::vector<double> pred_err, meas_res, pred_cn0, meas_cn0, cn0_diff;
  for (const SatelliteRow* r : rows) {
    const bool path = has_path(r->pred_class);
    if (path && r->tracked) ++tp;
    if (path && !r->tracked) ++fn;
    if (!path && r->tracked) ++fp;
    if (!path && !r->tracked) ++tn;
    ++rows_by_class[r->pred_class];
    if (!r->tracked) continue;
    ++tracked_by_class[r->pred_class];
    if (std::isfinite(r->cn0_dbhz)) cn0_by_class[r->pred_class].push_back(r->cn0_dbhz);
    if (std::isfinite(r->residual_m)) residual_by_class[r->pred_class].push_back(r->residual_m);
    if (path && std::isfinite(r->residual_m) && std::isfinite(r->pred_error_m)) {
      pred_err.push_back(r->pred_error_m);
      meas_res.push_back(r->residual_m);
    }
    if (path && std::isfinite(r->cn0_dbhz) && std::isfinite(r->pred_cn0_dbhz)) {
      pred_cn0.push_back(r->pred_cn0_dbhz);
      meas_cn0.push_back(r->cn0_dbhz);
      cn0_diff.push_back(r->pred_cn0_dbhz - r->cn0_dbhz);
    }
  }
  const double tpr = tp + fn ? static_cast<double>(tp) / static_cast<double>(tp + fn) : NAN;
  const double tnr = fp + tn ? static_cast<double>(tn) / static_cast<double>(fp + tn) : NAN;
  Json classes = Json::object();
  for (const char* c : {"los", "multipath", "nlos", "blocked"}) {
    const auto& cn0 = cn0_by_class[c];
    classes[c] = {
        {"rows", rows_by_class[c]},
        {"tracked", tracked_by_class[c]},
        {"tracked_fraction", num(rows_by_class[c] ? static_cast<double>(tracked_by_class[c]) /
                                                        static_cast<double>(rows_by_class[c])
                                                  : NAN)},
        {"cn0_mean_dbhz", num(cn0.empty() ? NAN : mean_of(cn0))},
        {"cn0_median_dbhz", num(cn0.empty() ? NAN : percentile(cn0, 0.5))},
        {"residual_m", distribution(residual_by_class[c])}};
  }
  std::vector<double> abs_diff;
  for (double d : cn0_diff) abs_diff.push_back(std::abs(d));
  return {
      {"rows", rows.size()},
      {"visibility",
       {{"definition",
         "predicted path = los, multipath or nlos; observed = the signal's "
         "pseudorange recorded"},
        {"pred_path_tracked", tp},
        {"pred_path_not_tracked", fn},
        {"pred_blocked_tracked", fp},
        {"pred_blocked_not_tracked", tn},
        {"true_positive_rate", num(tpr)},
        {"true_negative_rate", num(tnr)},
        {"balanced_accuracy", num(0.5 * (tpr + tnr))}}},
      {"classes", classes},
      {"cn0_auc_los_vs_nlos", num(auc(cn0_by_class["los"], cn0_by_class["nlos"]))},
      {"cn0_auc_los_vs_blocked", num(auc(cn0_by_class["los"], cn0_by_class["blocked"]))},
      {"extra_delay",
       {{"definition", "pred_error_m against residual_m, tracked signals with a predicted path"},
        {"agreement", spearman_block(pred_err, meas_res)}}},
      {"cn0_model",
       {{"definition", "pred_cn0_dbhz against cn0_dbhz, tracked signals with a predicted path"},
        {"agreement", spearman_block(pred_cn0, meas_cn0)},
        {"bias_median_db", num(cn0_diff.empty() ? NAN : percentile(cn0_diff, 0.5))},
        {"abs_difference_median_db", num(abs_diff.empty() ? NAN : percentile(abs_diff, 0.5))}}}};
}

Json epoch_block(const std::vector<EpochRow>& epochs, double window_s) {
  Json out = Json::object();
  for (const char* which : {"horizontal", "vertical"}) {
    const bool h = std::string(which) == "horizontal";
    std::vector<double> pred, meas;
    std::map<long, std::pair<std::vector<double>, std::vector<double>>> windows;
    for (const EpochRow& e : epochs) {
      const double p = h ? e.pred_h_m : std::abs(e.pred_v_m);
      const double m = h ? e.meas_h_m : std::abs(e.meas_v_m);
      if (!std::isfinite(p) || !std::isfinite(m)) continue;
      pred.push_back(p);
      meas.push_back(m);
      auto& w = windows[static_cast<long>(std::floor(e.time_s / window_s))];
      w.first.push_back(p);
      w.second.push_back(m);
    }
    std::vector<double> wp, wm;
    for (auto& [k, w] : windows) {
      wp.push_back(mean_of(w.first));
      wm.push_back(mean_of(w.second));
    }
    const Agreement a = agreement(pred, meas);
    out[which] = {{"epochs_with_both_fixes", pred.size()},
                  {"meas_median_m", num(meas.empty() ? NAN : percentile(meas, 0.5))},
                  {"pred_median_m", num(pred.empty() ? NAN : percentile(pred, 0.5))},
                  {"bias_m", num(a.n ? a.bias_m : NAN)},
                  {"rmse_m", num(a.n ? a.rmse_m : NAN)},
                  {"windows", {{"window_s", window_s}, {"agreement", spearman_block(wp, wm)}}}};
  }
  long meas_fix = 0, pred_fix = 0;
  for (const EpochRow& e : epochs) {
    meas_fix += std::isfinite(e.meas_h_m);
    pred_fix += std::isfinite(e.pred_h_m);
  }
  out["epochs"] = epochs.size();
  out["meas_fixes"] = meas_fix;
  out["pred_fixes"] = pred_fix;
  return out;
}

}  // namespace

double auc(const std::vector<double>& high, const std::vector<double>& low) {
  if (high.empty() || low.empty()) return NAN;
  std::vector<double> all = high;
  all.insert(all.end(), low.begin(), low.end());
  const std::vector<double> ranks = average_ranks(all);
  double sum = 0;
  for (std::size_t i = 0; i < high.size(); ++i) sum += ranks[i];
  const double n1 = static_cast<double>(high.size()), n0 = static_cast<double>(low.size());
  return (sum - n1 * (n1 + 1) / 2) / (n1 * n0);
}

nlohmann::ordered_json obs_summary(const std::vector<SatelliteRow>& satellites,
                                   const std::vector<EpochRow>& epochs, double window_s) {
  std::map<char, std::vector<const SatelliteRow*>> by_system;
  std::vector<const SatelliteRow*> all;
  for (const auto& r : satellites) {
    all.push_back(&r);
    by_system[r.system].push_back(&r);
  }
  Json systems = Json::object();
  for (const auto& [letter, rows] : by_system)
    systems[std::string(1, letter)] = satellite_block(rows);
  return {{"satellites", {{"all", satellite_block(all)}, {"by_system", systems}}},
          {"fix_errors", epoch_block(epochs, window_s)}};
}

}  // namespace canyon::validate
