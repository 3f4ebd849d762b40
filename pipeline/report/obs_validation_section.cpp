#include "obs_validation_section.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/markup.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/core/percentile.hpp"
#include "canyon/geo/time.hpp"
#include "json_document.hpp"
#include "summary_cells.hpp"
#include "svg_plot.hpp"

namespace canyon::report {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// The predicted classes in the order canyon writes them, and their colours: green for a direct
// path, through orange and red to grey for no path at all. The C/N0 plot uses the same hues
// from strong to weak, so the two sky plots can be read against each other.
const std::vector<std::pair<std::string, std::string>>& class_colours() {
  static const std::vector<std::pair<std::string, std::string>> k = {{"los", "#1a9850"},
                                                                     {"multipath", "#fdae61"},
                                                                     {"nlos", "#d73027"},
                                                                     {"diffracted", "#8073ac"},
                                                                     {"blocked", "#525252"}};
  return k;
}

std::string colour_of_class(const std::string& cls) {
  for (const auto& [name, colour] : class_colours())
    if (name == cls) return colour;
  return "#9e9e9e";
}

struct Cn0Bin {
  double from;  // dB-Hz, inclusive
  const char* label;
  const char* colour;
};
const Cn0Bin kCn0Bins[] = {{45, "\u2265 45 dB-Hz", "#1a9850"}, {40, "40\u201345", "#91cf60"},
                           {35, "35\u201340", "#d9ef8b"},      {30, "30\u201335", "#fee08b"},
                           {25, "25\u201330", "#fc8d59"},      {-1e9, "< 25", "#d73027"}};
const char* kNotTracked = "#d0d0d0";

std::string colour_of_cn0(const ObsSatelliteRow& r) {
  if (!r.tracked || !std::isfinite(r.cn0_dbhz)) return kNotTracked;
  for (const Cn0Bin& b : kCn0Bins)
    if (r.cn0_dbhz >= b.from) return b.colour;
  return kNotTracked;
}

const Json& member(const Json& j, const char* key) {
  static const Json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

// Every `stride`-th element, so that a plot of n points draws at most about `limit`: SVG files
// of a few hundred kilobytes that a browser opens at once. Deterministic, so reports reproduce.
std::size_t stride_for(std::size_t n, std::size_t limit) {
  return std::max<std::size_t>(1, (n + limit - 1) / limit);
}

}  // namespace

namespace {

// Each satellite's first signal in the file (the profile's primary one: the L1-band signal the
// model predicts C/N0 for), thinned to about 120 points per track.
std::vector<const ObsSatelliteRow*> track_rows(const ObsValidationSection& v) {
  std::map<std::string, std::string> primary;
  std::map<std::string, std::size_t> count;
  for (const auto& r : v.satellites) primary.emplace(r.sat, r.signal);
  for (const auto& r : v.satellites)
    if (primary[r.sat] == r.signal) ++count[r.sat];
  std::map<std::string, std::size_t> seen;
  std::vector<const ObsSatelliteRow*> out;
  for (const auto& r : v.satellites) {
    if (primary[r.sat] != r.signal) continue;
    const std::size_t k = seen[r.sat]++, n = count[r.sat];
    if (k % stride_for(n, 60) == 0 || k + 1 == n) out.push_back(&r);
  }
  return out;
}

void sky_plots(const ObsValidationSection& v, const std::string& out_dir) {
  const auto rows = track_rows(v);
  std::map<std::string, const ObsSatelliteRow*> last;
  for (const auto* r : rows) last[r->sat] = r;
  std::vector<SkyPoint> by_class, by_cn0;
  for (const auto* r : rows) {
    const bool label = last[r->sat] == r;  // the track's end carries its name
    by_class.push_back({label ? r->sat : "", r->az_deg, r->el_deg, colour_of_class(r->cls), 3.0});
    by_cn0.push_back({label ? r->sat : "", r->az_deg, r->el_deg, colour_of_cn0(*r), 3.0});
  }
  std::vector<SkyLegend> class_legend, cn0_legend;
  for (const auto& [name, colour] : class_colours()) class_legend.push_back({name, colour});
  for (const Cn0Bin& b : kCn0Bins) cn0_legend.push_back({b.label, b.colour});
  cn0_legend.push_back({"not tracked", kNotTracked});
  write_sky_plot_svg((fs::path(out_dir) / "plots/obs_sky_class.svg").string(),
                     "Predicted class (primary signal)", by_class, v.mask_deg, 440, class_legend);
  write_sky_plot_svg((fs::path(out_dir) / "plots/obs_sky_cn0.svg").string(),
                     "Measured C/N0 (same signal)", by_cn0, v.mask_deg, 440, cn0_legend);
}

// Predicted against measured per class, with the 1:1 line; rows where `use` holds. The y axis is
// cut at the 1st and 99th percentile of the measured values (a few hundred-metre residuals
// would otherwise flatten the rest), and says so.
struct ScatterSpec {
  std::string file, title, x_label, y_label;
  double (*x)(const ObsSatelliteRow&);
  double (*y)(const ObsSatelliteRow&);
  bool trim_y = false;
};

long scatter_plot(const ObsValidationSection& v, const ScatterSpec& s, const std::string& out_dir) {
  std::vector<const ObsSatelliteRow*> use;
  std::vector<double> ys;
  for (const auto& r : v.satellites)
    if (r.tracked && std::isfinite(s.x(r)) && std::isfinite(s.y(r))) {
      use.push_back(&r);
      ys.push_back(s.y(r));
    }
  LineChart c;
  c.title = s.title;
  c.x_label = s.x_label;
  c.y_label = s.y_label;
  const std::size_t stride = stride_for(use.size(), 4000);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [name, colour] : class_colours()) {
    Series series{name, colour, {}, {}, false, true, 2.0};
    for (std::size_t i = 0; i < use.size(); i += stride) {
      if (use[i]->cls != name) continue;
      series.x.push_back(s.x(*use[i]));
      series.y.push_back(s.y(*use[i]));
      lo = std::min({lo, series.x.back()});
      hi = std::max({hi, series.x.back()});
    }
    if (!series.x.empty()) c.series.push_back(std::move(series));
  }
  if (hi > lo) c.x_max = hi + 0.04 * (hi - lo);
  if (hi > lo) c.x_min = lo - 0.04 * (hi - lo);
  if (s.trim_y && ys.size() > 10) {
    c.y_min = percentile(ys, 0.01);
    c.y_max = percentile(ys, 0.99);
    lo = std::max(lo, *c.y_min);
    hi = std::min(hi, *c.y_max);
  }
  if (hi > lo) c.series.push_back({"1:1", "#888888", {lo, hi}, {lo, hi}, true, false});
  write_line_chart_svg((fs::path(out_dir) / s.file).string(), c, 560, 440);
  return static_cast<long>(use.size());
}

// The Stanford diagram of --error-model runs: each epoch's integrity-fix horizontal error (x)
// against its HPL (y), log axes, with the line error = HPL (below it: misleading information)
// and the alert limit. Returns the epochs drawn (0: no integrity columns, no plot).
struct StanfordCounts {
  long epochs = 0, normal = 0, misleading = 0, hazardous = 0, unavailable = 0;
};

StanfordCounts stanford_plot(const ObsValidationSection& v, double alert_limit,
                             const std::string& out_dir) {
  StanfordCounts n;
  Series ok{"HPL >= error", "#1a9850", {}, {}, false, true, 2.0};
  Series mi{"misleading: error > HPL", "#d73027", {}, {}, false, true, 3.0};
  double lo = INFINITY, hi = 0;
  for (const auto& e : v.epochs) {
    if (!(e.hpl_m > 0) || !(e.int_h_m >= 0)) continue;
    ++n.epochs;
    const double err = std::max(e.int_h_m, 0.01);  // log axis
    const bool misleading = e.int_h_m > e.hpl_m;
    n.misleading += misleading;
    n.hazardous += misleading && e.hpl_m <= alert_limit;
    n.unavailable += e.hpl_m > alert_limit;
    n.normal += !misleading && e.hpl_m <= alert_limit;
    Series& s = misleading ? mi : ok;
    s.x.push_back(err);
    s.y.push_back(e.hpl_m);
    lo = std::min({lo, err, e.hpl_m});
    hi = std::max({hi, err, e.hpl_m});
  }
  if (!n.epochs) return n;
  lo = std::min(lo, alert_limit) / 1.5;
  hi = std::max(hi, alert_limit) * 1.5;
  LineChart c;
  c.title = "Stanford diagram: horizontal error against protection level";
  c.x_label = "horizontal error of the integrity fix int_h_error_m (m, log)";
  c.y_label = "horizontal protection level hpl_m (m, log)";
  c.log_x = c.log_y = true;
  c.x_min = c.y_min = lo;
  c.x_max = c.y_max = hi;
  c.series.push_back(std::move(ok));
  if (!mi.x.empty()) c.series.push_back(std::move(mi));
  c.series.push_back({"error = HPL", "#555555", {lo, hi}, {lo, hi}, true, false});
  c.series.push_back({"alert limit", "#4575b4", {lo, hi}, {alert_limit, alert_limit}, true, false});
  write_line_chart_svg((fs::path(out_dir) / "plots/obs_stanford.svg").string(), c, 520, 460);
  return n;
}

void error_plot(const ObsValidationSection& v, bool horizontal, const std::string& out_dir) {
  LineChart c;
  c.title = horizontal ? "Horizontal fix error over time" : "Vertical fix error over time";
  c.x_label = "seconds since " + v.first_epoch;
  c.y_label = horizontal ? "horizontal error (m)" : "vertical error, up positive (m)";
  Series meas{"measured (the recording's pseudoranges)", "#d73027", {}, {}, false, false};
  Series pred{"predicted (the model at the truth)", "#4575b4", {}, {}, false, false};
  for (const auto& e : v.epochs) {
    meas.x.push_back(e.t_s);
    pred.x.push_back(e.t_s);
    meas.y.push_back(horizontal ? e.meas_h_m : e.meas_v_m);
    pred.y.push_back(horizontal ? e.pred_h_m : e.pred_v_m);
  }
  c.series = {std::move(meas), std::move(pred)};
  if (!horizontal) {
    double lo = 0;
    for (const auto& s : c.series)
      for (double y : s.y)
        if (std::isfinite(y)) lo = std::min(lo, y);
    c.y_min = lo * 1.05;
  }
  write_line_chart_svg(
      (fs::path(out_dir) / (horizontal ? "plots/obs_error_h.svg" : "plots/obs_error_v.svg"))
          .string(),
      c, 720, 340);
}

void visibility_row(std::ostringstream& body, const std::string& name, const Json& s) {
  const Json& vis = member(s, "visibility");
  body << "<tr><td class=\"text\">" << escape_markup(name) << "</td><td>" << json_cell(s, "rows", 0)
       << "</td><td>" << json_cell(vis, "pred_path_tracked", 0) << "</td><td>"
       << json_cell(vis, "pred_path_not_tracked", 0) << "</td><td>"
       << json_cell(vis, "pred_blocked_tracked", 0) << "</td><td>"
       << json_cell(vis, "pred_blocked_not_tracked", 0) << "</td><td>"
       << json_cell(vis, "true_positive_rate", 3) << "</td><td>"
       << json_cell(vis, "true_negative_rate", 3) << "</td><td>"
       << json_cell(vis, "balanced_accuracy", 3) << "</td><td>"
       << json_cell(member(s, "reception"), "balanced_accuracy", 3) << "</td><td>"
       << json_cell(s, "cn0_auc_los_vs_nlos", 3) << "</td><td>"
       << json_cell(member(member(s, "cn0_model"), "agreement"), "spearman", 2) << "</td><td>"
       << json_cell(member(s, "cn0_model"), "abs_difference_median_db", 1) << "</td><td>"
       << json_cell(member(member(s, "extra_delay"), "agreement"), "spearman", 2) << "</td></tr>\n";
}

// The class table (rows, tracking, C/N0 and residuals per predicted class) and the fix-error
// table (measured against predicted, epoch by epoch and by windows).
void class_and_fix_tables(std::ostringstream& body, const Json& sum) {
  const auto h = [](const std::string& s) { return escape_markup(s); };
  const Json& all = member(member(sum, "satellites"), "all");
  const Json& fix = member(sum, "fix_errors");
  body << "<table class=\"metrics obs-classes\"><tr><th class=\"text\">predicted class</th>"
          "<th>rows</th><th>tracked</th><th>tracked share</th><th>C/N0 mean</th><th>C/N0 "
          "median</th><th>residuals</th><th>residual median m</th><th>p05 m</th><th>p95 "
          "m</th><th>|residual| p95 m</th></tr>\n";
  const Json& classes = member(all, "classes");
  if (classes.is_object())
    for (const auto& [name, c] : classes.items()) {
      const Json& r = member(c, "residual_m");
      body << "<tr><td class=\"text\">" << h(name) << "</td><td>" << json_cell(c, "rows", 0)
           << "</td><td>" << json_cell(c, "tracked", 0) << "</td><td>"
           << json_cell(c, "tracked_fraction", 3) << "</td><td>" << json_cell(c, "cn0_mean_dbhz", 1)
           << "</td><td>" << json_cell(c, "cn0_median_dbhz", 1) << "</td><td>"
           << json_cell(r, "n", 0) << "</td><td>" << json_cell(r, "median", 2) << "</td><td>"
           << json_cell(r, "p05", 2) << "</td><td>" << json_cell(r, "p95", 2) << "</td><td>"
           << json_cell(r, "abs_p95", 2) << "</td></tr>\n";
    }
  body << "</table>\n";

  body << "<table class=\"metrics obs-fix\"><tr><th class=\"text\">fix error</th>"
          "<th>epochs</th><th>measured median m</th><th>predicted median m</th><th>bias "
          "m</th><th>RMSE m</th><th>windows</th><th>window Spearman</th><th>Spearman 95 "
          "%</th></tr>\n";
  for (const char* axis : {"horizontal", "vertical"}) {
    const Json& a = member(fix, axis);
    const Json& w = member(member(a, "windows"), "agreement");
    const std::string ci = json_range_cell(w, "spearman_ci95");
    body << "<tr><td class=\"text\">" << axis << "</td><td>"
         << json_cell(a, "epochs_with_both_fixes", 0) << "</td><td>"
         << json_cell(a, "meas_median_m", 2) << "</td><td>" << json_cell(a, "pred_median_m", 2)
         << "</td><td>" << json_cell(a, "bias_m", 2) << "</td><td>" << json_cell(a, "rmse_m", 2)
         << "</td><td>" << json_cell(w, "n", 0) << " of "
         << json_cell(member(a, "windows"), "window_s", 0) << " s</td><td>"
         << json_cell(w, "spearman", 2) << "</td><td>" << ci << "</td></tr>\n";
  }
  body << "</table>\n";
}

}  // namespace

int write_obs_validation_section(std::ostringstream& body, const ObsValidationSection& v,
                                 const std::string& out_dir) {
  const auto h = [](const std::string& s) { return escape_markup(s); };
  const Json& sum = v.summary;
  const Json& obs = member(sum, "observations");
  const Json& all = member(member(sum, "satellites"), "all");
  body << "<h2 id=\"validation\">Validation against a receiver recording</h2>\n<p>From <code>"
       << h(v.dir) << "</code>: <code>" << h(obs.value("file", std::string())) << "</code>, "
       << json_cell(obs, "epochs_used", 0) << " of " << json_cell(obs, "epochs_read", 0)
       << " epochs, receiver profile <b>"
       << h(member(sum, "receiver").value("profile", std::string())) << "</b>, truth from "
       << h(member(sum, "truth").value("source", std::string())) << " ("
       << h(member(sum, "truth").value("vertical", std::string())) << " heights); "
       << v.satellites.size() << " satellite-signal-epochs above the mask, "
       << json_cell(obs, "satellite_epochs_without_orbit", 0)
       << " observed satellite-epochs without an orbit left out. Classes are the model's at "
          "the truth position: <i>los</i> direct only, <i>multipath</i> direct and a "
          "reflection, <i>nlos</i> a reflection only (off two walls in turn with "
          "--double-reflection), <i>diffracted</i> a path over the roof edges "
          "(with --diffraction), <i>blocked</i> no path.</p>\n";

  sky_plots(v, out_dir);
  body << "<div class=\"maps\">\n<figure class=\"plot\"><img src=\"plots/obs_sky_class.svg\" "
          "alt=\"sky plot "
          "coloured by predicted class\"><figcaption>Each satellite's track (its primary "
          "signal), coloured by the class the model predicts; the name sits at the track's "
          "end.</figcaption></figure>\n<figure class=\"plot\"><img src=\"plots/obs_sky_cn0.svg\" "
          "alt=\"sky plot "
          "coloured by measured C/N0\"><figcaption>The same tracks coloured by the C/N0 the "
          "receiver measured on that signal; grey: not tracked.</figcaption></figure>\n</div>\n";

  const long residual_points = scatter_plot(
      v,
      {"plots/obs_residual.svg", "Measured residual against predicted error",
       "predicted pseudorange error pred_error_m (m)", "measured residual residual_m (m)",
       [](const ObsSatelliteRow& r) { return r.pred_error_m; },
       [](const ObsSatelliteRow& r) { return r.residual_m; }, true},
      out_dir);
  const long cn0_points = scatter_plot(
      v,
      {"plots/obs_cn0.svg", "Measured against predicted C/N0", "predicted C/N0 (dB-Hz)",
       "measured C/N0 (dB-Hz)", [](const ObsSatelliteRow& r) { return r.pred_cn0_dbhz; },
       [](const ObsSatelliteRow& r) { return r.cn0_dbhz; }, false},
      out_dir);
  body << "<div class=\"maps\">\n<figure class=\"plot\"><img src=\"plots/obs_residual.svg\" "
          "alt=\"residual "
          "against predicted error\"><figcaption>"
       << residual_points
       << " tracked signals with a residual (at most 4,000 drawn, evenly); y cut at the 1st "
          "and 99th percentile; dashed: equal. Blocked signals have no predicted error: "
          "they are not drawn (their residuals are in the class table "
          "below).</figcaption></figure>\n"
       << "<figure class=\"plot\"><img src=\"plots/obs_cn0.svg\" alt=\"measured against predicted "
          "C/N0\"><figcaption>"
       << cn0_points
       << " tracked signals (at most 4,000 drawn); dashed: equal. Blocked signals have no "
          "predicted C/N0 and are not drawn.</figcaption></figure>\n"
       << "</div>\n";

  error_plot(v, true, out_dir);
  error_plot(v, false, out_dir);
  body << "<figure><img src=\"plots/obs_error_h.svg\" alt=\"horizontal error over time\">"
          "<figcaption>Red: canyon's least-squares fix from the recorded pseudoranges against "
          "the truth; blue: the model's fix at the truth position and time. Gaps: no "
          "fix.</figcaption></figure>\n"
       << "<figure><img src=\"plots/obs_error_v.svg\" alt=\"vertical error over "
          "time\"><figcaption>The same, vertical (up positive).</figcaption></figure>\n";
  int plots = 6;
  const Json& integrity = member(sum, "integrity");
  if (integrity.is_object()) {
    const double al = integrity.value("alert_limit_m", 50.0);
    const StanfordCounts n = stanford_plot(v, al, out_dir);
    if (n.epochs) {
      ++plots;
      body << "<h3>Integrity</h3>\n<figure><img src=\"plots/obs_stanford.svg\" alt=\"Stanford "
              "diagram\"><figcaption>"
           << n.epochs << " epochs with a protection level (error model <code>"
           << h(integrity.value("error_model", std::string())) << "</code>, alert limit "
           << json_cell(integrity, "alert_limit_m", 0) << " m): " << n.normal
           << " normal operation, " << n.unavailable << " unavailable (HPL above the limit), "
           << n.misleading << " misleading (error above the HPL), " << n.hazardous
           << " hazardous (misleading with the HPL within the limit).</figcaption></figure>\n";
    }
  }

  body << "<h3>Visibility, C/N0 and delays</h3>\n<p>Visibility: a predicted path (los, "
          "multipath, nlos or diffracted) against the signal's pseudorange being recorded; "
          "reception: the same with the model's own tracking prediction (a path at a C/N0 at or "
          "above the receiver's tracking threshold). AUC: how well "
          "the measured C/N0 separates predicted LOS from predicted NLOS signals (0.5: "
          "chance). C/N0 Spearman and median |difference|: predicted against measured C/N0 of "
          "the tracked signals with a predicted path; delay Spearman: predicted error against "
          "the measured residual.</p>\n"
       << "<table class=\"metrics obs-visibility\"><tr><th class=\"text\">system</th>"
          "<th>rows</th><th>path, tracked</th><th>path, not tracked</th><th>blocked, "
          "tracked</th><th>blocked, not tracked</th><th>TPR</th><th>TNR</th><th>balanced "
          "accuracy</th><th>reception balanced accuracy</th><th>C/N0 AUC LOS vs NLOS</th><th>C/N0 "
          "Spearman</th><th>C/N0 median "
          "|diff| dB</th><th>delay Spearman</th></tr>\n";
  visibility_row(body, "all", all);
  const Json& by_system = member(member(sum, "satellites"), "by_system");
  if (by_system.is_object())
    for (const auto& [letter, s] : by_system.items()) visibility_row(body, letter, s);
  body << "</table>\n";

  class_and_fix_tables(body, sum);
  const Json& chain = member(sum, "residual_chain");
  if (chain.is_object())
    body << "<p>Residual chain: troposphere " << h(chain.value("troposphere", std::string()))
         << "; ionosphere " << h(chain.value("ionosphere", std::string())) << "; receiver clock "
         << h(chain.value("receiver_clock", std::string())) << ".</p>\n";
  return plots;
}

}  // namespace canyon::report
