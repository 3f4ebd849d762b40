#include "comparison_section.hpp"

#include <cmath>
#include <filesystem>

#include "canyon/core/markup.hpp"
#include "canyon/core/numbers.hpp"
#include "svg_plot.hpp"

namespace canyon::report {
namespace {

namespace fs = std::filesystem;

std::string h(const std::string& s) {
  return escape_markup(s);
}

std::string get(const std::map<std::string, std::string>& row, const char* key) {
  const auto it = row.find(key);
  return it == row.end() ? std::string() : it->second;
}

// A paired difference as the report shows it: the absolute change of the mean with its interval
// (paired.csv's mean_difference, difference_low, difference_high) and, where the reference mean
// is at least as large as the change (|relative| <= 100 %), the relative change too. Beyond that
// the reference is near zero and a relative figure ("+429 % [+173, +1362]") says nothing.
std::string difference(const std::map<std::string, std::string>& row, const char* unit) {
  const std::string d = get(row, "mean_difference");
  if (d.empty()) return "&ndash;";
  const auto sign = [](const std::string& s) { return s.empty() || s[0] == '-' ? s : "+" + s; };
  const auto bound = [&](const char* key) {
    const std::string b = get(row, key);
    return b.empty() ? std::string("&ndash;") : sign(b);
  };
  std::string out =
      sign(d) + unit + " [" + bound("difference_low") + ", " + bound("difference_high") + "]";
  const std::string rel = get(row, "relative_pct");
  const auto r = parse_double(rel);
  if (r && std::abs(*r) <= 100.0) out += " (" + sign(rel) + " %)";
  return out;
}

void comparison_table(std::ostringstream& body, const CsvRows& comparison, const CsvRows& paired,
                      const std::string& basis) {
  body << "<table class=\"comparison\" data-basis=\"" << basis << "\"><tr>"
       << (basis == "height" ? "<th>height (m)</th>" : "")
       << "<th class=\"text\">planner</th><th>requests</th><th>excluded</th><th>distance (m)</th>"
          "<th>mean error (m)</th><th>mean CP</th>"
       << (basis == "chosen" ? "<th>mean height (m)</th>" : "")
       << "<th>distance vs conventional</th><th>error vs conventional</th>"
          "<th>CP vs conventional</th></tr>\n";
  for (const auto& r : comparison) {
    if (get(r, "basis") != basis) continue;
    const std::string planner = get(r, "planner");
    const auto diff = [&](const char* metric) {
      for (const auto& p : paired) {
        if (get(p, "basis") == basis && get(p, "height_m") == get(r, "height_m") &&
            get(p, "planner") == planner && get(p, "metric") == metric)
          return difference(p, std::string(metric) == "mean_cp" ? "" : " m");
      }
      return std::string(planner == "conventional" ? "(reference)" : "&ndash;");
    };
    body << "<tr data-planner=\"" << h(planner) << "\" data-height=\"" << h(get(r, "height_m"))
         << "\">";
    if (basis == "height") body << "<td data-col=\"height_m\">" << h(get(r, "height_m")) << "</td>";
    body << "<td class=\"text\">" << h(planner) << "</td>";
    for (const char* col : {"n", "excluded", "mean_distance_m", "mean_error_m", "mean_cp"})
      body << "<td data-col=\"" << col << "\">" << h(get(r, col)) << "</td>";
    if (basis == "chosen")
      body << "<td data-col=\"mean_height_m\">" << h(get(r, "mean_height_m")) << "</td>";
    body << "<td>" << diff("distance_m") << "</td><td>" << diff("mean_error_m") << "</td><td>"
         << diff("mean_cp") << "</td></tr>\n";
  }
  body << "</table>\n";
}

}  // namespace

int write_comparison_section(std::ostringstream& body, const CsvRows& comparison,
                             const CsvRows& paired, const CsvRows& ka_sweep,
                             const std::string& out_dir) {
  if (comparison.empty()) return 0;
  body << "<h3>Same height (the paper's Table 3): every planner on the requests all of them "
          "solved at that height</h3>\n"
          "<p class=\"note\">Means over the requests every planner solved at the height; the "
          "others are counted as excluded. Differences against conventional A* are changes of "
          "the means with percentile-bootstrap 95 % intervals over the requests (paired.csv), "
          "and the relative change in parentheses where the reference mean is at least as "
          "large as the change.</p>\n";
  comparison_table(body, comparison, paired, "height");
  body << "<h3>Each planner at its chosen height (Table 4's rule)</h3>\n";
  comparison_table(body, comparison, paired, "chosen");
  if (ka_sweep.empty()) return 0;
  body << "<h3>The weight of CP (the paper's Table 5): the proposed planner at ka = 0 &hellip; "
          "1</h3>\n<table class=\"ka-sweep\"><tr><th>ka</th><th>mu</th><th>requests</th>"
          "<th>excluded</th><th>distance (m)</th><th>mean error (m)</th><th>mean CP</th>"
          "<th>mean height (m)</th></tr>\n";
  LineChart chart;
  chart.title = "Trade-off over ka (proposed planner, P(h) height)";
  chart.x_label = "mean distance d(h) (m)";
  chart.y_label = "mean error along the route (m)";
  Series s{"ka = 0 ... 1", "#d62728", {}, {}, false, false};
  for (const auto& r : ka_sweep) {
    body << "<tr>";
    for (const char* col : {"ka", "mu", "n", "excluded", "mean_distance_m", "mean_error_m",
                            "mean_cp", "mean_height_m"})
      body << "<td data-col=\"" << col << "\">" << h(get(r, col)) << "</td>";
    body << "</tr>\n";
    const auto d = parse_double(get(r, "mean_distance_m"));
    const auto e = parse_double(get(r, "mean_error_m"));
    if (d && e) {  // an empty cell: no point
      s.x.push_back(*d);
      s.y.push_back(*e);
    }
  }
  body << "</table>\n";
  Series points = s;
  points.name = "each ka (0 = conventional A*)";
  points.markers = true;
  chart.series = {s, points};
  fs::create_directories(fs::path(out_dir) / "plots");
  write_line_chart_svg((fs::path(out_dir) / "plots" / "ka_sweep.svg").string(), chart, 560, 360);
  body << "<figure><img src=\"plots/ka_sweep.svg\" alt=\"mean error against mean distance over "
          "ka\"></figure>\n";
  return 1;
}

}  // namespace canyon::report
