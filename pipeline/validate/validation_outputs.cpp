#include "validation_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/store/durable_file.hpp"
#include "rank_statistics.hpp"
#include "session_ceiling.hpp"
#include "summary_json.hpp"

namespace canyon::validate {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

Json agreement_json(const Agreement& a) {
  const auto j = finite_or_null;
  return {{"n", a.n},
          {"spearman", j(a.spearman)},
          {"kendall", j(a.kendall)},
          {"auc_worst30", j(a.auc_worst)},
          {"worst_sites", a.worst},
          {"bias_m", j(a.bias_m)},
          {"rmse_m", j(a.rmse_m)},
          {"spearman_ci95", interval(a.spearman_lo, a.spearman_hi)},
          {"auc_worst30_ci95", interval(a.auc_lo, a.auc_hi)}};
}

// A predictor without metres (a proxy, another measured column): its bias and RMSE against
// metres mean nothing.
Json unitless_agreement(const Agreement& a) {
  Json j = agreement_json(a);
  j["bias_m"] = nullptr;
  j["rmse_m"] = nullptr;
  return j;
}

// The prediction column a measured column is compared with: err_<stat>_m -> pred_<stat>_m.
std::string prediction_for(const std::string& measured) {
  for (const char* stat : {"p50", "p95", "mean"})
    if (measured == std::string("err_") + stat + "_m") return std::string("pred_") + stat + "_m";
  return "";
}

// A carried column read as numbers, once for every comparison that uses it: NaN where empty
// or not a number; `numeric` when every non-empty value is one (not a text column such as a
// note).
struct CarriedNumbers {
  std::vector<double> values;
  bool numeric = true;
};

std::vector<CarriedNumbers> carried_numbers(const Sites& sites) {
  std::vector<CarriedNumbers> out(sites.carried_columns.size());
  for (std::size_t c = 0; c < out.size(); ++c) {
    for (const Site& s : sites.sites) {
      const auto d = s.carried[c].empty() ? std::nullopt : parse_double(s.carried[c]);
      out[c].values.push_back(d ? *d : NAN);
      out[c].numeric = out[c].numeric && (d || s.carried[c].empty());
    }
  }
  return out;
}

// The measurement's own other numeric columns (the receiver's satellites used, C/N0, HDOP, the
// other percentile, ...) as predictors of each measured error column: how far the measured
// sites themselves say their error can be ranked from what was seen there. A prediction that
// ranks a column no better than these adds little to the measurement's own observables; if
// even the same session's p50 hardly ranks its p95, no site-level predictor can rank that p95
// well. Raw columns, not oriented: a "more is better" column (satellites used) ranks an error
// with a negative Spearman and an AUC below 0.5.
Json measured_columns_baseline(const Sites& sites, const std::vector<CarriedNumbers>& numbers,
                               const std::map<std::string, std::vector<double>>& predicted) {
  Json out = Json::object();
  for (std::size_t c = 0; c < sites.carried_columns.size(); ++c) {
    const std::string& name = sites.carried_columns[c];
    const std::string pname = prediction_for(name);
    if (pname.empty() || !numbers[c].numeric) continue;
    const std::vector<double>& meas = numbers[c].values;
    Json by_column = Json::object();
    for (std::size_t o = 0; o < sites.carried_columns.size(); ++o) {
      if (o == c || !numbers[o].numeric) continue;
      const std::vector<double>& other = numbers[o].values;
      by_column[sites.carried_columns[o]] = {
          {"all", unitless_agreement(agreement(other, meas))},
          {"on_predicted_sites",
           unitless_agreement(agreement(on_sites_of(other, predicted.at(pname)), meas))}};
    }
    if (!by_column.empty()) out[name] = by_column;
  }
  return out;
}

// The model's intermediate observables against the receiver's, where the sites file has them
// (the column names of a GnssLogger-derived summary, as in the shared Shibuya file): rank
// agreement, and the bias and RMSE in the quantity's own unit.
Json observables_comparison(const Sites& sites, const std::vector<CarriedNumbers>& numbers,
                            const std::vector<SiteSummary>& rows) {
  struct Pair {
    const char* predicted;
    const char* measured;
    const char* unit;
    double SiteSummary::*value;
  };
  static const Pair kPairs[] = {
      {"n_used_mean", "used_sat_mean", "satellites", &SiteSummary::n_used_mean},
      {"pred_cn0_mean_dbhz", "cn0_mean_dbhz", "dB-Hz", &SiteSummary::cn0_mean_dbhz},
      {"pred_elev_mean_deg", "elev_mean_deg", "degrees", &SiteSummary::elevation_mean_deg}};
  Json out = Json::object();
  for (const Pair& pair : kPairs) {
    const auto it = std::find(sites.carried_columns.begin(), sites.carried_columns.end(),
                              std::string(pair.measured));
    if (it == sites.carried_columns.end()) continue;
    const CarriedNumbers& meas =
        numbers[static_cast<std::size_t>(it - sites.carried_columns.begin())];
    if (!meas.numeric) continue;
    std::vector<double> pred;
    for (const SiteSummary& r : rows) pred.push_back(r.*pair.value);
    // A store has no per-epoch counts: nothing to compare.
    if (std::none_of(pred.begin(), pred.end(), [](double v) { return std::isfinite(v); })) continue;
    const Agreement a = agreement(pred, meas.values);
    // No "worst sites" of an observable: ranks, and bias and RMSE in its own unit.
    Json j = rank_agreement_json(a);
    j["bias"] = finite_or_null(a.bias_m);
    j["rmse"] = finite_or_null(a.rmse_m);
    out[pair.measured] = {{"prediction", pair.predicted}, {"unit", pair.unit}, {"all", j}};
  }
  return out;
}

// The one-session ceiling of a measured column (null without sessions): the prediction's
// figures against one of the model's own sessions per site drawn at random.
Json ceiling_json(const std::vector<SiteSummary>& rows, const std::string& pname,
                  const std::vector<double>& predicted, const std::vector<double>& meas) {
  std::vector<std::vector<double>> sessions;
  bool any_sessions = false;
  for (const SiteSummary& p : rows) {
    sessions.push_back(pname == "pred_p50_m"   ? p.session_p50_m
                       : pname == "pred_p95_m" ? p.session_p95_m
                                               : std::vector<double>{});
    any_sessions = any_sessions || !sessions.back().empty();
  }
  if (!any_sessions) return Json();
  {
    constexpr std::size_t kDraws = 2000;
    const SessionCeiling ceiling =
        session_ceiling(on_sites_of(predicted, meas), sessions, kDraws, 20261223);
    const auto figures = [](const DrawSummary& d) {
      return Json{{"mean", finite_or_null(d.mean)},
                  {"p05", finite_or_null(d.p05)},
                  {"p95", finite_or_null(d.p95)}};
    };
    return {{"draws", ceiling.draws},
            {"n", ceiling.sites},
            {"spearman", figures(ceiling.spearman)},
            {"auc_worst30", figures(ceiling.auc_worst)}};
  }
}

// summary.json's baselines: the sky-view proxy's figures (when a site has a sky-view factor)
// and the measured columns' own.
Json all_baselines_json(bool any_svf, const Json& sky_view, const Json& own) {
  Json all_baselines = Json::object();
  if (any_svf) {
    all_baselines["sky_view"] = {
        {"proxy", "1 - sky_view_factor"},
        {"definition",
         "cosine-weighted share of the sky hemisphere the city model (buildings, raised "
         "structures, terrain) leaves open at the site's receiver point, averaged over its "
         "points when a position uncertainty is given (Johnson & Watson 1984; 1440 "
         "azimuths)"},
        {"measured", sky_view}};
  }
  if (!own.empty()) {
    all_baselines["measured_columns"] = {
        {"definition",
         "each other numeric column of the sites file, as it is (not oriented: a column where "
         "more is better ranks an error negatively), ranked against each measured error "
         "column: how well the measurement's own observables order the sites"},
        {"measured", own}};
  }
  return all_baselines;
}

}  // namespace

std::size_t write_validation_outputs(const std::string& out_dir, const Sites& sites,
                                     const std::vector<SiteSummary>& rows, Json run) {
  fs::create_directories(out_dir);
  std::size_t predicted_sites = 0;
  std::map<std::string, std::vector<double>> predicted;
  std::string csv_text =
      "site_id,class,snapped_m,pred_p50_m,pred_p95_m,pred_mean_m,nofix_frac,n_used_mean,"
      "n_nlos_used_mean,pred_cn0_mean_dbhz";
  for (const auto& c : sites.carried_columns) csv_text += ',' + csv::field(c);
  // (After the carried columns: the columns keep their places.)
  csv_text += ",pred_elev_mean_deg,sky_view_factor,positions,status\n";
  for (std::size_t i = 0; i < sites.sites.size(); ++i) {
    const Site& s = sites.sites[i];
    const SiteSummary& p = rows[i];
    // A site without a fix at any epoch ranks as the worst (rank_statistics.hpp: +infinity).
    const bool nofix = p.status == "nofix";
    predicted["pred_p50_m"].push_back(nofix ? INFINITY : p.p50_m);
    predicted["pred_p95_m"].push_back(nofix ? INFINITY : p.p95_m);
    predicted["pred_mean_m"].push_back(nofix ? INFINITY : p.mean_m);
    if (p.status == "ok" || nofix) ++predicted_sites;
    csv_text += csv::field(s.id) + ',' + csv::field(s.cls) + ',' + num(p.snapped_m) + ',' +
                num(p.p50_m) + ',' + num(p.p95_m) + ',' + num(p.mean_m) + ',' +
                num(p.nofix_frac, 4) + ',' + num(p.n_used_mean, 2) + ',' +
                num(p.n_nlos_used_mean, 2) + ',' + num(p.cn0_mean_dbhz, 2);
    for (const auto& v : s.carried) csv_text += ',' + csv::field(v);
    csv_text += ',' + num(p.elevation_mean_deg, 2) + ',' + num(p.sky_view_factor, 4) + ',' +
                (p.points ? std::to_string(p.points) : "") + ',' + p.status + '\n';
  }
  store::write_file_durably(out_dir + "/sites.csv", csv_text);

  // The proxy: 1 - SVF, larger where less sky is open (NaN without an SVF).
  std::vector<double> proxy;
  bool any_svf = false;
  for (const SiteSummary& p : rows) {
    proxy.push_back(1.0 - p.sky_view_factor);
    any_svf = any_svf || std::isfinite(p.sky_view_factor);
  }
  Json baselines = Json::object();
  const std::vector<CarriedNumbers> numbers = carried_numbers(sites);
  // Every measured column with a matching prediction, overall and per class.
  Json measured = Json::object();
  for (std::size_t c = 0; c < sites.carried_columns.size(); ++c) {
    const std::string& name = sites.carried_columns[c];
    const std::string pname = prediction_for(name);
    if (pname.empty()) continue;
    const std::vector<double>& meas = numbers[c].values;
    Json entry = {{"prediction", pname},
                  {"all", agreement_json(agreement(predicted[pname], meas))}};
    std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> by_class;
    for (std::size_t i = 0; i < sites.sites.size(); ++i) {
      auto& [pp, mm] = by_class[sites.sites[i].cls];
      pp.push_back(predicted[pname][i]);
      mm.push_back(meas[i]);
    }
    Json classes = Json::object();
    for (const auto& [cls, v] : by_class)
      classes[cls.empty() ? "(none)" : cls] = agreement_json(agreement(v.first, v.second));
    entry["by_class"] = classes;
    // With sessions: what one session per site leaves to chance (session_ceiling.hpp).
    if (const Json ceiling = ceiling_json(rows, pname, predicted[pname], meas); !ceiling.is_null())
      entry["session_ceiling"] = ceiling;
    measured[name] = entry;
    if (any_svf) {
      baselines[name] = {{"all", unitless_agreement(agreement(proxy, meas))},
                         {"on_predicted_sites", unitless_agreement(agreement(
                                                    on_sites_of(proxy, predicted[pname]), meas))}};
    }
  }
  run["sites"]["predicted"] = predicted_sites;
  run["statistics"] =
      "pred_p50_m/pred_p95_m: percentiles (linear interpolation) of the statistic (see "
      "\"statistic\") over the epochs with a fix; nofix_frac: epochs without one; a site with "
      "status nofix (no fix at any epoch) ranks as the worst site in every agreement and is "
      "left out of bias and RMSE. Spearman: ranks with ties "
      "averaged; Kendall: tau-b; auc_worst30: Mann-Whitney AUC of the prediction for the 30 % "
      "of sites with the largest measured value; bias and RMSE of prediction - measurement; "
      "*_ci95: approximate 95 % intervals (Spearman: Fisher z with Bonett-Wright's standard "
      "error; AUC: Hanley-McNeil's, on the logit scale; null at a Spearman of +-1 or an AUC "
      "of 0 or 1, where they degenerate to a point). "
      "With window.session_s: pred_p50_m/pred_p95_m are means over every session of that "
      "length in the window of the session's percentile, and session_ceiling gives the "
      "figures of the prediction against one of the model's own sessions per site drawn at "
      "random (mean and 5-95 % range over the draws): what a right model would score against "
      "one session per site.";
  run["measured"] = measured;
  const Json own = measured_columns_baseline(sites, numbers, predicted);
  const Json all_baselines = all_baselines_json(any_svf, baselines, own);
  if (!all_baselines.empty()) run["baselines"] = all_baselines;
  const Json observables = observables_comparison(sites, numbers, rows);
  if (!observables.empty()) run["observables"] = observables;
  store::write_file_durably(out_dir + "/summary.json", run.dump(2) + "\n");
  return predicted_sites;
}

}  // namespace canyon::validate
