#include "obs_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>

#include "canyon/core/percentile.hpp"
#include "rank_statistics.hpp"
#include "summary_json.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;

Json num(double v) {
  return finite_or_null(v);
}

Json spearman_block(const std::vector<double>& pred, const std::vector<double>& meas) {
  return rank_agreement_json(agreement(pred, meas));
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

// A prediction of whether the receiver tracks a signal against whether it did. The condition is
// what the receiver did, the test what the model predicts: the true positive rate is the share
// of the tracked signals predicted (sensitivity), the true negative rate the share of the
// untracked ones predicted not to be (specificity).
struct Confusion {
  long tp = 0, fn = 0, fp = 0, tn = 0;  // predicted x observed
  void add(bool predicted, bool tracked) {
    ++(predicted ? (tracked ? tp : fn) : (tracked ? fp : tn));
  }
  // `yes` / `no` name the prediction in the keys: "<yes>_tracked", "<no>_not_tracked", ...
  Json json(const char* definition, const std::string& yes, const std::string& no) const {
    const auto rate = [](long hit, long miss) {
      return hit + miss ? static_cast<double>(hit) / static_cast<double>(hit + miss) : NAN;
    };
    const double tpr = rate(tp, fp), tnr = rate(tn, fn);
    return {{"definition", definition},       {yes + "_tracked", tp},
            {yes + "_not_tracked", fn},       {no + "_tracked", fp},
            {no + "_not_tracked", tn},        {"true_positive_rate", num(tpr)},
            {"true_negative_rate", num(tnr)}, {"balanced_accuracy", num(0.5 * (tpr + tnr))}};
  }
};

Json satellite_block(const std::vector<const SatelliteRow*>& rows) {
  // Visibility: a predicted path (los, multipath, nlos, diffracted) against tracked.
  // Reception: the model's own tracking prediction (the path and its C/N0) against tracked.
  Confusion visibility, reception;
  struct ClassFigures {
    long rows = 0, tracked = 0;
    std::vector<double> cn0, residual;  // of the tracked signals
  };
  std::array<ClassFigures, std::size(kPredictedClasses)> by_class;
  std::vector<double> pred_err, meas_res, pred_cn0, meas_cn0, cn0_diff;
  for (const SatelliteRow* r : rows) {
    const PredictedClass cls = predicted_class(*r);
    const bool path = cls != PredictedClass::BLOCKED;
    visibility.add(path, r->tracked);
    reception.add(r->pred_tracked, r->tracked);
    ClassFigures& c = by_class[static_cast<std::size_t>(cls)];
    ++c.rows;
    if (!r->tracked) continue;
    ++c.tracked;
    if (std::isfinite(r->cn0_dbhz)) c.cn0.push_back(r->cn0_dbhz);
    if (std::isfinite(r->residual_m)) c.residual.push_back(r->residual_m);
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
  Json classes = Json::object();
  for (const PredictedClass cls : kPredictedClasses) {
    const ClassFigures& c = by_class[static_cast<std::size_t>(cls)];
    classes[class_name(cls)] = {
        {"rows", c.rows},
        {"tracked", c.tracked},
        {"tracked_fraction",
         num(c.rows ? static_cast<double>(c.tracked) / static_cast<double>(c.rows) : NAN)},
        {"cn0_mean_dbhz", num(c.cn0.empty() ? NAN : mean_of(c.cn0))},
        {"cn0_median_dbhz", num(c.cn0.empty() ? NAN : percentile(c.cn0, 0.5))},
        {"residual_m", distribution(c.residual)}};
  }
  const auto& los = by_class[static_cast<std::size_t>(PredictedClass::LOS)].cn0;
  std::vector<double> abs_diff;
  for (double d : cn0_diff) abs_diff.push_back(std::abs(d));
  return {
      {"rows", rows.size()},
      {"visibility", visibility.json("predicted path = los, multipath, nlos or diffracted; "
                                     "observed = the signal's pseudorange recorded",
                                     "pred_path", "pred_blocked")},
      {"reception",
       reception.json("predicted tracked = a predicted path at a C/N0 at or above the receiver's "
                      "tracking threshold; observed = the signal's pseudorange recorded",
                      "pred_tracked", "pred_untracked")},
      {"classes", classes},
      {"cn0_auc_los_vs_nlos",
       num(auc(los, by_class[static_cast<std::size_t>(PredictedClass::NLOS)].cn0))},
      {"cn0_auc_los_vs_blocked",
       num(auc(los, by_class[static_cast<std::size_t>(PredictedClass::BLOCKED)].cn0))},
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

PredictedClass predicted_class(const SatelliteRow& row) {
  switch (row.cls) {
    case raytrace::SignalClass::LOS:
      return PredictedClass::LOS;
    case raytrace::SignalClass::MULTIPATH:
      return PredictedClass::MULTIPATH;
    case raytrace::SignalClass::NLOS:
    case raytrace::SignalClass::BLOCKED:
      break;
  }
  if (row.cls == raytrace::SignalClass::NLOS && !row.diffracted) return PredictedClass::NLOS;
  return row.diffracted ? PredictedClass::DIFFRACTED : PredictedClass::BLOCKED;
}

const char* class_name(PredictedClass c) {
  switch (c) {
    case PredictedClass::LOS:
      return "los";
    case PredictedClass::MULTIPATH:
      return "multipath";
    case PredictedClass::NLOS:
      return "nlos";
    case PredictedClass::DIFFRACTED:
      return "diffracted";
    case PredictedClass::BLOCKED:
      return "blocked";
  }
  return "blocked";
}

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
