#include "validation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/core/percentile.hpp"
#include "session_statistics.hpp"
#include "sites_csv.hpp"
#include "validation_outputs.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;

// A site's prediction over the window.
struct SitePrediction {
  std::string status = "ok";  // ok | nofix | outside | inside-building
  std::string detail;
  double snapped_m = 0;
  // Per point: the horizontal error (with the floor) of every epoch in time order, NaN where
  // it had no fix; and the fix's east and north offsets from the point (NaN without a fix).
  std::vector<ErrorSeries> series;
  std::vector<std::vector<std::array<double, 2>>> offsets;
  long points = 0;             // receiver points predicted (more than one: the uncertainty)
  double svf_sum = 0;          // their sky-view factors
  long epochs = 0, nofix = 0;  // over every point
  double used_sum = 0, nlos_used_sum = 0, cn0_sum = 0, elevation_sum = 0;
  long cn0_n = 0, used_n = 0;  // signals with a C/N0; satellites used (over the epochs)
};

// One receiver point of a site over the window, added to `p`; returns how far it was snapped
// out of a footprint. Throws InsideBuilding.
// Counts the epochs predicted, over every thread, and reports progress every 1 %: a site of a
// month at 1 s is minutes of work, and a bar per site would stand still that long.
struct EpochProgress {
  Reporter& reporter;
  double total = 0;
  std::atomic<long> done{0};
  std::atomic<long> next_report{0};
  void add(long n) {
    const long now = done += n;
    long due = next_report.load();
    if (now < due ||
        !next_report.compare_exchange_strong(due, now + static_cast<long>(total / 100) + 1))
      return;
#pragma omp critical(validate_progress)
    reporter.progress({"canyon validate", static_cast<double>(now), total,
                       std::to_string(now) + "/" + format_g(total, 12) + " site-epochs", false});
  }
};

double predict_point(const probe::ProbeWorld& world, const probe::ProbeRequest& q,
                     const std::vector<geo::GpsTime>& epochs, SitePrediction& p,
                     EpochProgress& progress) {
  const probe::ProbeSite ps = probe::prepare_site(world, q);
  ++p.points;
  p.svf_sum += ps.base.sky_view_factor;
  ErrorSeries& series = p.series.emplace_back();
  auto& offsets = p.offsets.emplace_back();
  long since = 0;
  for (const geo::GpsTime& t : epochs) {
    if (++since == 256) progress.add(since), since = 0;
    const probe::ProbeResult r = probe::probe_epoch(world, ps, q, t);
    ++p.epochs;
    if (!r.prediction.fix) {
      ++p.nofix;
      series.push_back(NAN);
      offsets.push_back({NAN, NAN});
      continue;
    }
    series.push_back(r.prediction.error_h_m);
    offsets.push_back({r.prediction.error_enu.x(), r.prediction.error_enu.y()});
    p.used_sum += r.prediction.n_used;
    for (const auto& s : r.satellites) {
      if (!s.outcome.used) continue;
      p.elevation_sum += s.el_deg, ++p.used_n;
      if (s.cls == raytrace::SignalClass::NLOS) p.nlos_used_sum += 1;
      if (std::isfinite(s.outcome.cn0_dbhz)) p.cn0_sum += s.outcome.cn0_dbhz, ++p.cn0_n;
    }
  }
  progress.add(since);
  return ps.base.snapped_m;
}

SitePrediction predict_site(const probe::ProbeWorld& world, const ValidationOptions& o,
                            const Site& site, const std::vector<geo::GpsTime>& epochs,
                            EpochProgress& progress) {
  SitePrediction p;
  const auto e = world.model.extent();
  probe::ProbeRequest q = o.probe;
  q.at = geo::Geodetic::from_degrees(site.lat, site.lon, site.height_agl_m);
  q.agl = true;
  const geo::CoordinateTransform to_crs(geo::Crs::wgs84(), world.model.crs);
  const geo::XY xy = to_crs.apply({site.lon, site.lat});
  const auto outside = [&](const geo::XY& v) {
    return v.x < e.min_x || v.x > e.max_x || v.y < e.min_y || v.y > e.max_y;
  };
  if (outside(xy)) {
    p.status = "outside";
    p.detail = "outside the buildings' extent";
    return p;
  }
  try {
    p.snapped_m = predict_point(world, q, epochs, p, progress);
  } catch (const probe::InsideBuilding& ex) {
    p.status = "inside-building";
    p.detail = ex.what();
  }
  const double r = o.position_uncertainty_m;
  if (!(r > 0)) return p;
  // The points around it: a fixed pattern (hexagons at r/2 and r, the outer one turned by 30
  // degrees), each used only where it is free at the receiver's height (no snapping: a point in
  // a building is not where the receiver can have been).
  const geo::CoordinateTransform to_wgs84(world.model.crs, geo::Crs::wgs84());
  probe::ProbeRequest around = q;
  around.snap_m = 0;
  for (int ring = 1; ring <= 2; ++ring) {
    for (int k = 0; k < 6; ++k) {
      const double a = (60.0 * k + (ring == 2 ? 30.0 : 0.0)) * geo::kDegToRad;
      const geo::XY v{xy.x + 0.5 * ring * r * std::cos(a), xy.y + 0.5 * ring * r * std::sin(a)};
      if (outside(v)) continue;
      const geo::XY ll = to_wgs84.apply(v);
      around.at = geo::Geodetic::from_degrees(ll.y, ll.x, site.height_agl_m);
      try {
        predict_point(world, around, epochs, p, progress);
      } catch (const probe::InsideBuilding&) {
      }
    }
  }
  if (p.status == "inside-building" && p.points > 0) {
    // The coordinates are in a building, but the site's uncertainty reaches free points.
    p.status = "ok";
    p.detail.clear();
  }
  return p;
}

// Each point's fixes as distances from that point's median fix (SiteStatistic::Scatter), NaN
// where it had none.
std::vector<ErrorSeries> scatter_series(const SitePrediction& p) {
  std::vector<ErrorSeries> out;
  for (const auto& offsets : p.offsets) {
    std::vector<double> east, north;
    for (const auto& en : offsets)
      if (std::isfinite(en[0])) east.push_back(en[0]), north.push_back(en[1]);
    ErrorSeries& d = out.emplace_back();
    const double me = percentile(east, 0.5), mn = percentile(north, 0.5);
    for (const auto& en : offsets) d.push_back(std::hypot(en[0] - me, en[1] - mn));
  }
  return out;
}

std::vector<geo::GpsTime> epochs_between(geo::GpsTime from, geo::GpsTime to, double step_s) {
  std::vector<geo::GpsTime> epochs;
  const double span = to - from;
  for (double s = 0; s <= span + 1e-6; s += step_s) epochs.push_back(from + s);
  return epochs;
}

// One site's row of sites.csv from its prediction: percentiles over every epoch with a fix
// (or the means of its sessions'), and the model's observables.
SiteSummary summarize_site(const SitePrediction& p, const ValidationOptions& o,
                           std::size_t per_session) {
  SiteSummary r;
  r.status = p.status;
  r.detail = p.detail;
  r.snapped_m = p.snapped_m;
  r.sky_view_factor = p.points ? p.svf_sum / static_cast<double>(p.points) : NAN;
  r.points = p.points;
  // Every epoch with a fix, point after point.
  std::vector<double> fixes;
  for (const ErrorSeries& s : p.series)
    for (double e : s)
      if (!std::isnan(e)) fixes.push_back(e);
  const double nfix = static_cast<double>(fixes.size());
  if (o.session_s > 0) {
    SessionPercentiles sp = session_percentiles(p.series, per_session);
    r.p50_m = sp.p50_m();
    r.p95_m = sp.p95_m();
    r.session_p50_m = std::move(sp.p50_each);
    r.session_p95_m = std::move(sp.p95_each);
  } else {
    r.p50_m = percentile(fixes, 0.50);
    r.p95_m = percentile(fixes, 0.95);
  }
  r.mean_m = mean_of(fixes);
  r.nofix_frac = p.epochs ? static_cast<double>(p.nofix) / static_cast<double>(p.epochs) : NAN;
  r.n_used_mean = nfix > 0 ? p.used_sum / nfix : NAN;
  r.n_nlos_used_mean = nfix > 0 ? p.nlos_used_sum / nfix : NAN;
  r.cn0_mean_dbhz = p.cn0_n ? p.cn0_sum / static_cast<double>(p.cn0_n) : NAN;
  r.elevation_mean_deg = p.used_n ? p.elevation_sum / static_cast<double>(p.used_n) : NAN;
  return r;
}

// summary.json's "run": the window, the inputs, the statistic and the receiver.
Json run_json(const ValidationOptions& o, const ValidationOutcome& out, std::size_t own_windows,
              std::size_t total_epochs, std::size_t per_session) {
  Json settings = Json::object();
  for (const auto& field : receiver::receiver_fields())
    settings[field.key] = field.value_text(o.probe.receiver);
  const std::string per_site = "per site (the sites file's from, to)";
  return {
      {"sites", {{"file", o.sites}, {"count", out.sites}}},
      {"window",
       {{"from", o.from ? geo::format_iso8601(*o.from) : per_site},
        {"to", o.to ? geo::format_iso8601(*o.to) : per_site},
        {"sites_on_own_window", own_windows},
        {"step_s", o.step_s},
        {"epochs", out.epochs},
        {"epochs_total", total_epochs},
        {"session_s", o.session_s},
        {"epochs_per_session",
         o.session_s > 0 ? Json(std::min(per_session, out.epochs)) : Json()}}},
      {"inputs",
       {{"source", "probe"},
        {"buildings", o.probe.buildings},
        {"terrain", o.probe.load.terrain.dem},
        {"navigation", o.probe.navigation},
        {"extrapolate_h", o.probe.extrapolate_h},
        {"engine", o.probe.reference_engine ? "reference" : "fast"},
        {"snap_m", o.probe.snap_m},
        {"position_uncertainty_m", o.position_uncertainty_m}}},
      {"statistic",
       {{"name", o.statistic == SiteStatistic::Scatter ? "scatter" : "error"},
        {"definition", o.statistic == SiteStatistic::Scatter
                           ? "horizontal distance of each epoch's fix from the median fix of "
                             "the site's window (component-wise median of east and north), no "
                             "open-sky floor"
                           : "horizontal error of each epoch's fix against the site point, "
                             "with the receiver's open-sky floor"},
        {"code_noise_seed", o.probe.code_noise_seed ? Json(*o.probe.code_noise_seed) : Json()}}},
      {"receiver", {{"profile", o.receiver_profile}, {"settings", settings}}}};
}

}  // namespace

ValidationOutcome run_validation(const ValidationOptions& o, Reporter& reporter) {
  const Sites sites = read_sites(o.sites);
  // Each site's epochs: its own window (from, to columns), else the common one.
  std::vector<std::vector<geo::GpsTime>> site_epochs;
  std::optional<geo::GpsTime> earliest;
  std::size_t own_windows = 0, total_epochs = 0;
  for (const Site& site : sites.sites) {
    if (!site.from && !o.from)
      throw InputError(o.sites, site.line,
                       "site " + site.id +
                           " has no window of its own (from, to columns) and no --from/--to "
                           "was given");
    const geo::GpsTime from = site.from ? *site.from : *o.from;
    const geo::GpsTime to = site.from ? *site.to : *o.to;
    own_windows += site.from.has_value();
    site_epochs.push_back(epochs_between(from, to, o.step_s));
    if (site_epochs.back().empty())
      throw InputError(o.sites, site.line, "site " + site.id + ": its window has no epochs");
    total_epochs += site_epochs.back().size();
    if (!earliest || from - *earliest < 0) earliest = from;
  }
  // Each site is predicted at 13 points with a position uncertainty.
  const double points = o.position_uncertainty_m > 0 ? 13.0 : 1.0;
  const double work = static_cast<double>(total_epochs) * points;
  if (work > o.max_site_epochs && !o.yes)
    throw InputError(o.sites, 0,
                     "the run needs " + format_g(work, 12) + " site-epochs (sites x epochs" +
                         (points > 1 ? " x 13 points" : "") + "), more than " +
                         format_g(o.max_site_epochs, 12) +
                         ": a larger --step-s or shorter windows, or --yes to go ahead");
  reporter.info("loading buildings and navigation");
  probe::ProbeRequest load = o.probe;
  load.time = *earliest;
  const probe::ProbeWorld world = probe::load_probe_world(load);

  std::vector<SitePrediction> pred(sites.sites.size());
  const long n = static_cast<long>(sites.sites.size());
  long done = 0;
  EpochProgress progress{reporter, work};
  reporter.info(std::to_string(n) + " sites, " + std::to_string(total_epochs) + " site-epochs" +
                (own_windows ? " (" + std::to_string(own_windows) + " sites on their own window)"
                             : std::string()));
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    pred[k] = predict_site(world, o, sites.sites[k], site_epochs[k], progress);
#pragma omp critical(validate_progress)
    {
      ++done;
      if (done == n)
        reporter.progress({"canyon validate", work, work,
                           std::to_string(n) + "/" + std::to_string(n) + " sites", true});
    }
  }

  ValidationOutcome out;
  out.sites = sites.sites.size();
  std::size_t fewest = total_epochs;
  for (const auto& e : site_epochs) fewest = std::min(fewest, e.size());
  out.epochs = fewest;
  std::vector<SiteSummary> rows;
  const std::size_t per_session = epochs_per_session(o.session_s, o.step_s);
  if (o.session_s > 0 && std::min(per_session, fewest) < 5) {
    // A percentile over so few epochs is about their worst (p95) or their middle one (p50).
    reporter.warn("a session of " + format_g(o.session_s, 6) + " s spans only " +
                  std::to_string(std::min(per_session, fewest)) + " epoch(s) at --step-s " +
                  format_g(o.step_s, 6) +
                  ": its percentiles are those of so few values; a --step-s of at most " +
                  format_g(o.session_s / 10, 6) + " s gives each session 11 or more");
  }
  for (std::size_t i = 0; i < sites.sites.size(); ++i) {
    SitePrediction& p = pred[i];
    if (p.status == "ok" && p.epochs > 0 && p.nofix == p.epochs) {
      // Predicted, but never a fix: the worst a site can be (ranked so, not dropped).
      p.status = "nofix";
      p.detail = "no fix at any of its " + std::to_string(p.epochs) + " epochs";
    }
    if (o.statistic == SiteStatistic::Scatter) p.series = scatter_series(p);
    const SiteSummary r = summarize_site(p, o, per_session);
    if (p.status != "ok")
      reporter.warn(o.sites + ":" + std::to_string(sites.sites[i].line) + ": site " +
                    sites.sites[i].id + ": " + p.detail);
    rows.push_back(r);
  }
  const Json run = run_json(o, out, own_windows, total_epochs, per_session);
  out.predicted = write_validation_outputs(o.out, sites, rows, run);
  return out;
}

}  // namespace canyon::validate
