#include "validation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "rank_statistics.hpp"
#include "sites_csv.hpp"

namespace canyon::validate {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A site's prediction over the window.
struct SitePrediction {
  std::string status = "ok";  // ok | outside | inside-building
  std::string detail;
  double snapped_m = 0;
  std::vector<double> errors_m;  // horizontal error (with the floor) of every epoch with a fix
  long epochs = 0, nofix = 0;
  double used_sum = 0, nlos_used_sum = 0, cn0_sum = 0;
  long cn0_n = 0;
};

// Linear interpolation between order statistics (Hyndman-Fan type 7, as numpy's default).
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

SitePrediction predict_site(const probe::ProbeWorld& world, const ValidationOptions& o,
                            const Site& site, const std::vector<geo::GpsTime>& epochs) {
  SitePrediction p;
  const auto e = world.model.extent();
  probe::ProbeRequest q = o.probe;
  q.at = geo::Geodetic::from_degrees(site.lat, site.lon, site.height_agl_m);
  q.agl = true;
  const geo::CoordinateTransform to_crs(geo::Crs::wgs84(), world.model.crs);
  const geo::XY xy = to_crs.apply({site.lon, site.lat});
  if (xy.x < e.min_x || xy.x > e.max_x || xy.y < e.min_y || xy.y > e.max_y) {
    p.status = "outside";
    p.detail = "outside the buildings' extent";
    return p;
  }
  try {
    const probe::ProbeSite ps = probe::prepare_site(world, q);
    p.snapped_m = ps.base.snapped_m;
    for (const geo::GpsTime& t : epochs) {
      const probe::ProbeResult r = probe::probe_epoch(world, ps, q, t);
      ++p.epochs;
      if (!r.prediction.fix) {
        ++p.nofix;
        continue;
      }
      p.errors_m.push_back(r.prediction.error_h_m);
      p.used_sum += r.prediction.n_used;
      for (const auto& s : r.satellites) {
        if (!s.outcome.used) continue;
        if (s.cls == raytrace::SignalClass::NLOS) p.nlos_used_sum += 1;
        if (std::isfinite(s.outcome.cn0_dbhz)) p.cn0_sum += s.outcome.cn0_dbhz, ++p.cn0_n;
      }
    }
  } catch (const probe::InsideBuilding& ex) {
    p.status = "inside-building";
    p.detail = ex.what();
  }
  return p;
}

std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

Json agreement_json(const Agreement& a) {
  const auto j = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return {{"n", a.n},
          {"spearman", j(a.spearman)},
          {"kendall", j(a.kendall)},
          {"auc_worst30", j(a.auc_worst)},
          {"worst_sites", a.worst},
          {"bias_m", j(a.bias_m)},
          {"rmse_m", j(a.rmse_m)}};
}

// The prediction column a measured column is compared with: err_<stat>_m -> pred_<stat>_m.
std::string prediction_for(const std::string& measured) {
  for (const char* stat : {"p50", "p95", "mean"})
    if (measured == std::string("err_") + stat + "_m") return std::string("pred_") + stat + "_m";
  return "";
}

}  // namespace

ValidationOutcome run_validation(const ValidationOptions& o, Reporter& reporter) {
  const Sites sites = read_sites(o.sites);
  std::vector<geo::GpsTime> epochs;
  const double span = o.to - o.from;
  for (double s = 0; s <= span + 1e-6; s += o.step_s) epochs.push_back(o.from + s);
  if (epochs.empty()) throw InputError(o.sites, 0, "--to is before --from: no epochs");
  reporter.info("loading buildings and navigation");
  probe::ProbeRequest load = o.probe;
  load.time = o.from;
  const probe::ProbeWorld world = probe::load_probe_world(load);

  std::vector<SitePrediction> pred(sites.sites.size());
  const long n = static_cast<long>(sites.sites.size());
  long done = 0;
  reporter.info(std::to_string(n) + " sites x " + std::to_string(epochs.size()) + " epochs");
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    pred[static_cast<std::size_t>(i)] =
        predict_site(world, o, sites.sites[static_cast<std::size_t>(i)], epochs);
#pragma omp critical
    {
      ++done;
      const std::string detail = std::to_string(done) + "/" + std::to_string(n) + " sites";
      reporter.progress({"canyon validate", static_cast<double>(done), static_cast<double>(n),
                         detail, done == n});
    }
  }

  fs::create_directories(o.out);
  ValidationOutcome out;
  out.sites = sites.sites.size();
  out.epochs = epochs.size();
  // sites.csv, and the prediction columns by name for the comparison.
  std::map<std::string, std::vector<double>> predicted;
  {
    std::ofstream f(o.out + "/sites.csv.part");
    f << "site_id,class,snapped_m,pred_p50_m,pred_p95_m,pred_mean_m,nofix_frac,n_used_mean,"
         "n_nlos_used_mean,pred_cn0_mean_dbhz";
    for (const auto& c : sites.carried_columns) f << ',' << csv::field(c);
    f << ",status\n";
    for (std::size_t i = 0; i < sites.sites.size(); ++i) {
      const Site& s = sites.sites[i];
      const SitePrediction& p = pred[i];
      const double nfix = static_cast<double>(p.errors_m.size());
      const double p50 = percentile(p.errors_m, 0.50), p95 = percentile(p.errors_m, 0.95);
      const double m = mean(p.errors_m);
      predicted["pred_p50_m"].push_back(p50);
      predicted["pred_p95_m"].push_back(p95);
      predicted["pred_mean_m"].push_back(m);
      if (p.status == "ok") ++out.predicted;
      if (p.status != "ok")
        reporter.warn(o.sites + ":" + std::to_string(s.line) + ": site " + s.id + ": " + p.detail);
      f << csv::field(s.id) << ',' << csv::field(s.cls) << ',' << num(p.snapped_m) << ','
        << num(p50) << ',' << num(p95) << ',' << num(m) << ','
        << num(p.epochs ? static_cast<double>(p.nofix) / static_cast<double>(p.epochs) : NAN, 4)
        << ',' << num(nfix > 0 ? p.used_sum / nfix : NAN, 2) << ','
        << num(nfix > 0 ? p.nlos_used_sum / nfix : NAN, 2) << ','
        << num(p.cn0_n ? p.cn0_sum / static_cast<double>(p.cn0_n) : NAN, 2);
      for (const auto& v : s.carried) f << ',' << csv::field(v);
      f << ',' << p.status << '\n';
    }
    f.close();
    if (!f) throw InputError(o.out + "/sites.csv", 0, "cannot write");
    fs::rename(o.out + "/sites.csv.part", o.out + "/sites.csv");
  }

  // summary.json: every measured column with a matching prediction, overall and per class.
  Json measured = Json::object();
  for (std::size_t c = 0; c < sites.carried_columns.size(); ++c) {
    const std::string& name = sites.carried_columns[c];
    const std::string pname = prediction_for(name);
    if (pname.empty()) continue;
    std::vector<double> meas;
    for (const Site& s : sites.sites) {
      const auto v = parse_double(s.carried[c]);
      meas.push_back(v ? *v : NAN);
    }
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
    measured[name] = entry;
  }
  Json settings = Json::object();
  for (const auto& field : receiver::receiver_fields())
    settings[field.key] = field.value_text(o.probe.receiver);
  Json summary = {
      {"sites", {{"file", o.sites}, {"count", out.sites}, {"predicted", out.predicted}}},
      {"window",
       {{"from", geo::format_iso8601(o.from)},
        {"to", geo::format_iso8601(o.to)},
        {"step_s", o.step_s},
        {"epochs", out.epochs}}},
      {"inputs",
       {{"buildings", o.probe.buildings},
        {"terrain", o.probe.load.terrain.dem},
        {"navigation", o.probe.navigation},
        {"engine", o.probe.reference_engine ? "reference" : "fast"},
        {"snap_m", o.probe.snap_m}}},
      {"receiver", {{"profile", o.receiver_profile}, {"settings", settings}}},
      {"statistics",
       "pred_p50_m/pred_p95_m: percentiles (linear interpolation) of the horizontal error "
       "over the window's epochs with a fix; nofix_frac: epochs without one. Spearman: ranks "
       "with ties averaged; Kendall: tau-b; auc_worst30: Mann-Whitney AUC of the prediction "
       "for the 30 % of sites with the largest measured value; bias and RMSE of prediction - "
       "measurement."},
      {"measured", measured}};
  {
    std::ofstream f(o.out + "/summary.json.part");
    f << summary.dump(2) << '\n';
    f.close();
    if (!f) throw InputError(o.out + "/summary.json", 0, "cannot write");
    fs::rename(o.out + "/summary.json.part", o.out + "/summary.json");
  }
  return out;
}

}  // namespace canyon::validate
