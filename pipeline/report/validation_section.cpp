#include "validation_section.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/markup.hpp"
#include "canyon/core/numbers.hpp"
#include "json_document.hpp"
#include "rank_statistics.hpp"
#include "summary_cells.hpp"
#include "svg_plot.hpp"

namespace canyon::report {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Class colours: the report's categorical palette, in first-seen order.
const char* class_colour(std::size_t k) {
  static const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3",
                                   "#e7298a", "#66a61e", "#e6ab02"};
  return kColours[k % 6];
}

}  // namespace

ValidationSection read_validation(const std::string& dir) {
  ValidationSection v;
  v.dir = dir;
  const std::string summary_path = dir + "/summary.json";
  std::ifstream in(summary_path);
  if (!in) throw InputError(summary_path, 0, "cannot open (write it with canyon validate)");
  Json summary;
  summary = planner::parse_json_bounded<Json>(in, summary_path);
  if (!summary.is_object() || !summary.contains("measured") || !summary["measured"].is_object())
    throw InputError(summary_path, 0, "no \"measured\" object: not a canyon validate summary");
  for (const char* k : {"sites", "window", "inputs", "receiver"})
    if (summary.contains(k)) v.run[k] = summary[k];
  if (summary.contains("observables") && summary["observables"].is_object())
    v.observables = summary["observables"];

  const std::string sites_path = dir + "/sites.csv";
  csv::Reader reader(sites_path);
  csv::Record header, rec;
  if (!reader.next(header)) throw InputError(sites_path, 1, "empty file");
  const auto column = [&](const std::string& name) -> long {
    for (std::size_t i = 0; i < header.fields.size(); ++i)
      if (header.fields[i] == name) return static_cast<long>(i);
    return -1;
  };
  const long id_col = column("site_id"), class_col = column("class");
  if (id_col < 0) throw InputError(sites_path, 1, "no site_id column");
  for (const auto& [name, entry] : summary["measured"].items()) {
    ValidationColumn c;
    c.measured = name;
    c.prediction = entry.value("prediction", "");
    if (column(c.measured) < 0 || column(c.prediction) < 0)
      throw InputError(
          sites_path, 1,
          "no " + c.measured + " or " + c.prediction + " column (summary.json has it)");
    c.all = entry.value("all", Json::object());
    if (summary.contains("baselines") && summary["baselines"].contains("sky_view")) {
      const Json& b = summary["baselines"]["sky_view"].value("measured", Json::object());
      if (b.contains(name) && column("sky_view_factor") >= 0) {
        c.proxy_all = b[name].value("all", Json::object());
        c.proxy_same = b[name].value("on_predicted_sites", Json::object());
      }
    }
    if (summary.contains("baselines") && summary["baselines"].contains("measured_columns")) {
      const Json& b = summary["baselines"]["measured_columns"].value("measured", Json::object());
      if (b.contains(name))
        for (const auto& [other, a] : b[name].items())
          c.own.emplace_back(other, a.value("on_predicted_sites", Json::object()));
    }
    if (entry.contains("session_ceiling")) c.ceiling = entry["session_ceiling"];
    if (entry.contains("by_class"))
      for (const auto& [cls, a] : entry["by_class"].items()) c.by_class.emplace_back(cls, a);
    v.columns.push_back(std::move(c));
  }
  while (reader.next(rec)) {
    if (rec.fields.size() != header.fields.size())
      throw InputError(sites_path, rec.line,
                       std::to_string(rec.fields.size()) + " fields, the header has " +
                           std::to_string(header.fields.size()));
    for (ValidationColumn& c : v.columns) {
      const auto number = [&](const std::string& col) {
        const std::string& t = rec.fields[static_cast<std::size_t>(column(col))];
        if (t.empty()) return static_cast<double>(NAN);
        const auto d = parse_double(t);
        if (!d) throw InputError(sites_path, rec.line, col + ": not a number: '" + t + "'");
        return *d;
      };
      c.site.push_back(rec.fields[static_cast<std::size_t>(id_col)]);
      c.cls.push_back(class_col >= 0 ? rec.fields[static_cast<std::size_t>(class_col)] : "");
      c.predicted_m.push_back(number(c.prediction));
      c.measured_m.push_back(number(c.measured));
      if (!c.proxy_all.is_null()) c.proxy.push_back(1.0 - number("sky_view_factor"));
    }
  }
  return v;
}

namespace {

std::string h(const std::string& s) {
  return escape_markup(s);
}

// The scatter of predicted against measured (one series per class) and the ROC of the worst
// 30 %, for one measured column; their figures into `body`.
void write_column_plots(std::ostringstream& body, const ValidationColumn& c,
                        const std::string& out_dir) {
  // Scatter, one series per class, and the 1:1 line over the data's range.
  LineChart scatter;
  scatter.title = "Predicted vs measured (" + c.measured + ")";
  scatter.x_label = "measured " + c.measured + " (log)";
  scatter.y_label = "predicted " + c.prediction + " (log)";
  scatter.log_x = scatter.log_y = true;
  std::vector<std::string> classes;
  for (const auto& k : c.cls)
    if (std::find(classes.begin(), classes.end(), k) == classes.end()) classes.push_back(k);
  double lo = INFINITY, hi = 0;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    Series s;
    s.name = classes[k].empty() ? "(no class)" : classes[k];
    s.colour = class_colour(k);
    s.markers = true;
    for (std::size_t i = 0; i < c.site.size(); ++i) {
      if (c.cls[i] != classes[k]) continue;
      if (!(c.predicted_m[i] > 0) || !(c.measured_m[i] > 0)) continue;
      s.x.push_back(c.measured_m[i]);
      s.y.push_back(c.predicted_m[i]);
      lo = std::min({lo, c.measured_m[i], c.predicted_m[i]});
      hi = std::max({hi, c.measured_m[i], c.predicted_m[i]});
    }
    scatter.series.push_back(std::move(s));
  }
  if (hi > 0) {
    scatter.series.push_back({"1:1", "#888888", {lo, hi}, {lo, hi}, true, false});
    scatter.x_min = scatter.y_min = lo / 1.3;
    scatter.x_max = scatter.y_max = hi * 1.3;
  }
  const std::string base = "plots/validation_" + c.measured;
  write_line_chart_svg((fs::path(out_dir) / (base + "_scatter.svg")).string(), scatter, 520, 460);
  // ROC of the worst 30 %.
  const auto roc = validate::roc_worst(c.predicted_m, c.measured_m);
  LineChart rc;
  rc.title = "ROC: finding the worst 30 % of sites (" + c.measured + ")";
  rc.x_label = "false positive rate";
  rc.y_label = "true positive rate";
  rc.x_min = rc.y_min = 0.0;
  rc.x_max = rc.y_max = 1.0;
  const auto roc_curve = [](std::string name, const char* colour,
                            const std::vector<validate::RocPoint>& points) {
    Series s{std::move(name), colour, {}, {}, false, false};
    for (const auto& p : points) {
      s.x.push_back(p.false_positive_rate);
      s.y.push_back(p.true_positive_rate);
    }
    return s;
  };
  rc.series = {
      roc_curve("prediction (AUC " + json_cell(c.all, "auc_worst30", 2) + ")", "#d73027", roc)};
  if (!c.proxy.empty()) {
    // The proxy on the prediction's sites (the comparison that isolates the model).
    rc.series.push_back(roc_curve(
        "sky-view proxy 1 - SVF (AUC " + json_cell(c.proxy_same, "auc_worst30", 2) + ")", "#4575b4",
        validate::roc_worst(validate::on_sites_of(c.proxy, c.predicted_m), c.measured_m)));
  }
  rc.series.push_back({"chance", "#888888", {0, 1}, {0, 1}, true, false});
  write_line_chart_svg((fs::path(out_dir) / (base + "_roc.svg")).string(), rc, 460, 460);
  body << "<figure><img src=\"" << base << "_scatter.svg\" alt=\"predicted against measured "
       << h(c.measured)
       << "\"><figcaption>Each site: measured (x) and predicted (y), log axes; "
          "dashed: equal.</figcaption></figure>\n"
       << "<figure><img src=\"" << base << "_roc.svg\" alt=\"ROC curve for " << h(c.measured)
       << "\"><figcaption>" << roc.size() << " points"
       << (c.proxy.empty() ? "" : "; blue: the sky-view proxy on the same sites")
       << "; dashed: chance.</figcaption></figure>\n"
       << "</div>\n";
}

// The agreement tables of one measured column: the prediction's, the sky-view proxy's, the
// measurement's own columns' and the one-session ceiling.
void write_column_tables(std::ostringstream& body, const ValidationColumn& c) {
  body << "<table class=\"metrics validation\" data-validation=\"" << h(c.measured)
       << "\"><tr><th class=\"text\">sites</th><th>n</th><th>Spearman</th><th>Kendall</th>"
          "<th>AUC worst 30 %</th><th>bias m</th><th>RMSE m</th><th>Spearman 95 %</th>"
          "<th>AUC 95 %</th></tr>\n";
  const auto row = [&](const std::string& name, const Json& a) {
    body << "<tr><td class=\"text\">" << h(name) << "</td><td>" << json_cell(a, "n", 0)
         << "</td><td>" << json_cell(a, "spearman", 2) << "</td><td>" << json_cell(a, "kendall", 2)
         << "</td><td>" << json_cell(a, "auc_worst30", 2) << "</td><td>"
         << json_cell(a, "bias_m", 1) << "</td><td>" << json_cell(a, "rmse_m", 1) << "</td><td>"
         << json_range_cell(a, "spearman_ci95") << "</td><td>"
         << json_range_cell(a, "auc_worst30_ci95") << "</td></tr>\n";
  };
  row("all", c.all);
  for (const auto& [cls, a] : c.by_class) row(cls, a);
  body << "</table>\n";
  if (!c.proxy.empty()) {
    // Same columns; the proxy has no metres, so no bias or RMSE.
    body << "<p>The plain geometric proxy, 1 &minus; sky-view factor of the city model at each "
            "site, ranked against the same measurements: if the prediction does not beat it "
            "on the same sites, the physics adds nothing to the geometry.</p>\n"
         << "<table class=\"metrics validation-proxy\" data-validation=\"" << h(c.measured)
         << "\"><tr><th class=\"text\">sky-view proxy</th><th>n</th><th>Spearman</th>"
            "<th>Kendall</th><th>AUC worst 30 %</th><th>bias m</th><th>RMSE m</th>"
            "<th>Spearman 95 %</th><th>AUC 95 %</th></tr>\n";
    row("on the prediction's sites", c.proxy_same);
    row("every site with a sky-view factor", c.proxy_all);
    body << "</table>\n";
  }
  if (!c.own.empty()) {
    body << "<p>The measurement's own other columns, as they are, ranked against the same "
            "measured column on the prediction's sites: how well what was measured there "
            "orders the sites (a column where more is better, such as satellites used, ranks "
            "an error negatively, with an AUC below 0.5).</p>\n"
         << "<table class=\"metrics validation-own\" data-validation=\"" << h(c.measured)
         << "\"><tr><th class=\"text\">measured column</th><th>n</th><th>Spearman</th>"
            "<th>Kendall</th><th>AUC worst 30 %</th><th>bias m</th><th>RMSE m</th>"
            "<th>Spearman 95 %</th><th>AUC 95 %</th></tr>\n";
    for (const auto& [other, a] : c.own) row(other, a);
    body << "</table>\n";
  }
  if (c.ceiling.is_object()) {
    body << "<p>One session per site: each of " << json_cell(c.ceiling, "draws", 0)
         << " draws replaces every site's measurement by one of the model's own sessions "
            "there, at random, and scores the prediction against them: what a model that was "
            "right would score against one session per site (under the model's own variation "
            "in time). A real figure below the 5 % point is not bad luck.</p>\n"
         << "<table class=\"metrics validation-ceiling\" data-validation=\"" << h(c.measured)
         << "\"><tr><th class=\"text\">figure</th><th>n</th><th>this run</th><th>ceiling "
            "mean</th><th>5 %</th><th>95 %</th></tr>\n";
    for (const auto& [label, key] :
         {std::pair{"Spearman", "spearman"}, std::pair{"AUC worst 30 %", "auc_worst30"}}) {
      const Json d = c.ceiling.value(key, Json::object());
      body << "<tr><td class=\"text\">" << label << "</td><td>" << json_cell(c.ceiling, "n", 0)
           << "</td><td>" << json_cell(c.all, key, 2) << "</td><td>" << json_cell(d, "mean", 2)
           << "</td><td>" << json_cell(d, "p05", 2) << "</td><td>" << json_cell(d, "p95", 2)
           << "</td></tr>\n";
    }
    body << "</table>\n";
  }
}

// The model's intermediate quantities against the sites file's (satellites, C/N0, elevation).
void write_observables(std::ostringstream& body, const ValidationSection& v) {
  if (v.observables.is_object() && !v.observables.empty()) {
    body << "<h3>What the model sees against what the receiver saw</h3>\n<p>The prediction's "
            "own intermediate quantities per site (mean satellites used, mean C/N0 of the "
            "signals used, mean elevation of the satellites used) against the sites file's: if "
            "they do not agree, the model does not see the sky the receiver saw. Bias: model "
            "&minus; receiver, in the quantity's unit.</p>\n"
         << "<table class=\"metrics validation-observables\"><tr><th class=\"text\">measured "
            "column</th><th class=\"text\">prediction</th><th>n</th><th>Spearman</th>"
            "<th>Kendall</th><th>Spearman 95 %</th><th>bias</th><th>RMSE</th><th "
            "class=\"text\">unit</th></tr>\n";
    for (const auto& [name, o] : v.observables.items()) {
      const Json a = o.value("all", Json::object());
      body << "<tr><td class=\"text\">" << h(name) << "</td><td class=\"text\">"
           << h(o.value("prediction", std::string())) << "</td><td>" << json_cell(a, "n", 0)
           << "</td><td>" << json_cell(a, "spearman", 2) << "</td><td>"
           << json_cell(a, "kendall", 2) << "</td><td>" << json_range_cell(a, "spearman_ci95")
           << "</td><td>" << json_cell(a, "bias", 1) << "</td><td>" << json_cell(a, "rmse", 1)
           << "</td><td class=\"text\">" << h(o.value("unit", std::string())) << "</td></tr>\n";
    }
    body << "</table>\n";
  }
}

}  // namespace

int write_validation_section(std::ostringstream& body, const ValidationSection& v,
                             const std::string& out_dir) {
  int plots = 0;
  body << "<h2 id=\"validation\">Validation against measured errors</h2>\n";
  const Json& run = v.run;
  body << "<p>From <code>" << h(v.dir) << "</code>: ";
  if (run.contains("sites"))
    body << run["sites"].value("predicted", 0) << " of " << run["sites"].value("count", 0)
         << " sites predicted";
  if (run.contains("inputs"))
    body << ", from the " << h(run["inputs"].value("source", std::string("probe")));
  if (run.contains("window"))
    body << ", " << h(run["window"].value("from", std::string())) << " to "
         << h(run["window"].value("to", std::string()));
  if (run.contains("receiver"))
    body << ", receiver <b>" << h(run["receiver"].value("profile", std::string())) << "</b>";
  if (run.contains("window") && run["window"].value("session_s", 0.0) > 0)
    body << "; each predicted percentile is the mean of the "
         << json_cell(run["window"], "session_s", 0)
         << "-s sessions' own, over every such session in the window";
  body << ". Spearman and Kendall: rank agreement of the prediction with the measurement; AUC: "
          "the chance that one of the 30 % of sites with the largest measured error is "
          "predicted worse than another site (0.5: chance); 95 %: approximate intervals (Fisher "
          "z for Spearman, Hanley-McNeil on the logit scale for the AUC): with a few dozen sites "
          "they are wide.</p>\n";
  for (const ValidationColumn& c : v.columns) {
    body << "<h3>" << h(c.prediction) << " against " << h(c.measured)
         << "</h3>\n<div class=\"maps\">\n";
    write_column_plots(body, c, out_dir);
    plots += 2;
    write_column_tables(body, c);
  }
  write_observables(body, v);
  return plots;
}

}  // namespace canyon::report
