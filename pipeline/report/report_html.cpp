#include "report_html.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "canyon/core/markup.hpp"
#include "canyon/store/durable_file.hpp"
#include "comparison_section.hpp"
#include "planner_kind.hpp"
#include "route_planner.hpp"
#include "style_classes.hpp"

namespace canyon::report {
namespace {
namespace fs = std::filesystem;

using planner::PlannerKind;

std::string planner_colour(const std::string& name) {
  try {
    switch (planner::planner_from_string(name)) {
      case PlannerKind::Proposed:
        return "#1f3fff";
      case PlannerKind::Conventional:
        return "#6a3d9a";
      case PlannerKind::Potential:
        return "#e7298a";
      case PlannerKind::Proposed3d:
        break;
    }
  } catch (const std::invalid_argument&) {
  }
  return "#444444";
}

// Baselines are drawn dashed.
bool dashed(const std::string& name) {
  return name == to_string(PlannerKind::Conventional);
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "&ndash;";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// As metrics.csv writes a number (empty when there is none).
std::string csv_text(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string h(const std::string& s) {
  return escape_markup(s);
}

// File-name-safe version of a request id (ids are free text in manifests).
std::string safe_name(const std::string& id) {
  std::string out;
  for (char c : id) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return out.empty() ? "request" : out;
}

std::string legend_html(const std::string& variable) {
  std::ostringstream o;
  o << "<ul class=\"legend\">";
  for (const auto& c : gis::style_classes(variable)) {
    o << "<li><span class=\"swatch\" style=\"background:" << c.colour << "\"></span>" << h(c.label)
      << "</li>";
  }
  o << "<li><span class=\"swatch\" style=\"background:" << gis::kObstacleColour
    << "\"></span>obstacle</li><li><span class=\"swatch\" style=\"background:" << gis::kNoFixColour
    << "\"></span>no fix</li></ul>";
  return o.str();
}

std::string planner_legend_html(const std::set<std::string>& planners) {
  std::ostringstream o;
  o << "<ul class=\"legend\">";
  for (const PlannerKind k : planner::batch_planners()) {
    const std::string p = to_string(k);
    if (!planners.count(p)) continue;
    o << "<li><span class=\"line\" style=\"background:" << planner_colour(p) << "\"></span>" << p
      << " route</li>";
  }
  o << "<li>&#9679; start, &#9675; destination; thin grey outlines: building footprints</li></ul>";
  return o.str();
}

const char* kStyle = R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #1b1b1b; max-width: 1500px; }
h1 { font-size: 22px; } h2 { font-size: 18px; border-bottom: 1px solid #ccc; padding-bottom: 4px; margin-top: 36px; }
h3 { font-size: 15px; margin-bottom: 6px; }
table { border-collapse: collapse; font-size: 13px; margin: 8px 0 16px 0; }
th, td { border: 1px solid #d0d0d0; padding: 3px 8px; text-align: right; }
th { background: #f0f0f0; } td.text, th.text { text-align: left; }
tr.chosen td { background: #e6f2ff; font-weight: bold; }
tr.failed td { color: #a00000; }
.maps { display: flex; flex-wrap: wrap; gap: 16px; }
.maps figure.plot { max-width: 580px; }
figure { margin: 0; } figcaption { font-size: 13px; margin: 4px 0; }
figure img { border: 1px solid #bbb; max-width: 100%; }
.legend { list-style: none; padding: 0; margin: 4px 0; font-size: 12px; display: flex; flex-wrap: wrap; gap: 10px; }
.swatch { display: inline-block; width: 14px; height: 14px; border: 1px solid #888; vertical-align: middle; margin-right: 4px; }
.line { display: inline-block; width: 22px; height: 4px; vertical-align: middle; margin-right: 4px; }
.note { background: #fff6d5; border: 1px solid #e0c860; padding: 6px 10px; font-size: 13px; }
.request { display: flex; flex-wrap: wrap; gap: 24px; align-items: flex-start; }
nav a { margin-right: 14px; }
code { font-size: 12px; }
)";

// Writes the report's files as it renders them, counting them.
struct Renderer {
  const ReportData& d;
  const ReportOptions& o;
  ReportOutcome& out;

  std::string path(const std::string& rel) const { return (fs::path(o.out_dir) / rel).string(); }

  void maps(std::ostringstream& body) {
    const auto& layers = d.layers;
    const int cols = layers.layers.empty() ? 0 : layers.layers.front().grid.width;
    const int rows = layers.layers.empty() ? 0 : layers.layers.front().grid.height;
    body << "<h2 id=\"maps\">Predicted error and contact points per height layer</h2>\n"
         << "<p>95th percentile of the horizontal positioning error over the slot's epochs "
            "(<code>error_p95_m</code>) and contact points (<code>cp</code>: buildings taller "
            "than the layer whose walls lie within the error radius), as mapped for slot <b>"
         << h(d.slot.slot.id) << "</b> (" << h(d.slot.slot.start_utc) << " to "
         << h(d.slot.slot.end_utc)
         << "). Colours are those of the store's QGIS styles. Routes are drawn on the layer they "
            "cruise at.</p>\n";
    if (!d.routes.empty()) body << planner_legend_html(d.planners_seen) << '\n';
    for (std::size_t k = 0; k < layers.layers.size(); ++k) {
      const auto& layer = layers.layers[k];
      const std::string label =
          k < d.heights.size() ? d.heights[k].label : "h" + fixed(layer.height_m, 1) + "m";
      std::vector<MapRoute> on_layer;
      for (const auto& rx : d.routes) {
        if (std::abs(rx.route->height_m - layer.height_m) > 1e-6) continue;
        on_layer.push_back({rx.xy, planner_colour(rx.route->planner), dashed(rx.route->planner)});
      }
      body << "<h3>" << fixed(layer.height_m, 1) << " m above ground (" << h(label) << ")"
           << (on_layer.empty() ? std::string()
                                : ", " + std::to_string(on_layer.size()) + " route(s)")
           << "</h3>\n<div class=\"maps\">\n";
      std::vector<std::string> variables = {"error_p95_m", "cp"};
      if (!layer.availability.empty()) variables.push_back("availability");
      for (const std::string& variable : variables) {
        const std::string file = "maps/" + safe_name(label) + "_" + variable + ".png";
        MapRaster raster;
        raster.values = variable == "cp"             ? layer.cp.data()
                        : variable == "availability" ? layer.availability.data()
                                                     : layer.error_m.data();
        raster.blocked = layer.grid.blocked.data();
        raster.cols = cols;
        raster.rows = rows;
        raster.left = layers.left;
        raster.top = layers.top;
        raster.pixel = layers.pixel;
        raster.classes = &gis::style_classes(variable);
        write_map_png(path(file), raster, d.footprints, on_layer, o.max_px);
        ++out.maps;
        body << "<figure><img src=\"" << file << "\" alt=\"" << variable << " at "
             << fixed(layer.height_m, 1) << " m\"><figcaption>"
             << (variable == "cp" ? std::string("contact points")
                 : variable == "availability"
                     ? "availability: share of the slot's epochs with the protection level "
                       "within the " +
                           (layers.alert_limit_m ? fixed(*layers.alert_limit_m, 0) + " m " : "") +
                           "alert limit"
                     : std::string("horizontal error, p95 over the slot's epochs (m)"))
             << "</figcaption>" << legend_html(variable) << "</figure>\n";
      }
      body << "</div>\n";
    }
  }

  void table3(std::ostringstream& body, const PlanSection& p) {
    body << "<h3>Planner summary: mean over the requests each planner solved, at its chosen "
            "height</h3>\n<table class=\"table3\"><tr><th class=\"text\">planner</th>"
            "<th>requests</th><th>distance (m)</th><th>mean error (m)</th><th>mean CP</th></tr>\n";
    for (const auto& m : p.table3) {
      body << "<tr data-planner=\"" << m.planner << "\"><td class=\"text\">" << m.planner
           << "</td><td>" << m.requests << "</td><td>" << fixed(m.distance_m, 1) << "</td><td>"
           << fixed(m.error_m, 1) << "</td><td>" << fixed(m.cp, 2) << "</td></tr>\n";
    }
    body << "</table>\n";
  }

  // P(h) across heights (Table 4) with the chosen height marked.
  void request_table(std::ostringstream& body, const PlanSection& p, const std::string& id) {
    struct Col {
      const char* key;
      const char* title;
      bool text;
    };
    static const Col kColumns[] = {{"planner", "planner", true},
                                   {"height_m", "height (m)", false},
                                   {"status", "status", true},
                                   {"distance_m", "d(h) (m)", false},
                                   {"horizontal_m", "horizontal (m)", false},
                                   {"mean_error_m", "mean error (m)", false},
                                   {"max_error_m", "max error (m)", false},
                                   {"mean_cp", "mean CP", false},
                                   {"p_h", "P(h)", false},
                                   {"chosen", "chosen", false}};
    body << "<table class=\"metrics\" data-request=\"" << h(id) << "\"><tr>";
    for (const auto& c : kColumns)
      body << "<th" << (c.text ? " class=\"text\"" : "") << ">" << c.title << "</th>";
    body << "</tr>\n";
    std::string reason;
    for (const auto& r : p.rows) {
      if (r.id != id) continue;
      const bool failed = r.status != "ok";
      if (failed && reason.empty()) reason = r.reason;
      const std::map<std::string, std::string> cell = {
          {"planner", h(r.planner)},
          {"height_m", csv_text(r.height_m, 1)},
          {"status", h(r.status)},
          {"distance_m", csv_text(r.distance_m, 3)},
          {"horizontal_m", csv_text(r.horizontal_m, 3)},
          {"mean_error_m", csv_text(r.mean_error_m, 3)},
          {"max_error_m", csv_text(r.max_error_m, 3)},
          {"mean_cp", csv_text(r.mean_cp, 3)},
          {"p_h", csv_text(r.p_h, 4)},
          {"chosen", r.chosen ? "&#10003;" : ""}};
      body << "<tr" << (r.chosen ? " class=\"chosen\"" : failed ? " class=\"failed\"" : "") << ">";
      for (const auto& c : kColumns) {
        body << "<td data-col=\"" << c.key << "\"" << (c.text ? " class=\"text\"" : "") << ">"
             << cell.at(c.key) << "</td>";
      }
      body << "</tr>\n";
    }
    body << "</table>\n";
    if (!reason.empty()) body << "<p class=\"note\">" << h(reason) << "</p>\n";
  }

  // The error along each planner's route (Fig. 15).
  void route_chart(std::ostringstream& body, const std::string& id,
                   std::set<std::string>& used_names) {
    LineChart chart;
    chart.title = "Error along the route, request " + id;
    chart.x_label = "fraction of the route flown (3D length)";
    chart.y_label = "horizontal error, p95 over the slot's epochs (m)";
    chart.x_min = 0;
    chart.x_max = 1;
    for (const auto& rx : d.routes) {
      if (rx.route->id != id) continue;
      const planner::SlotLayer* layer = nullptr;
      for (const auto& l : d.layers.layers)
        if (std::abs(l.height_m - rx.route->height_m) < 1e-6) layer = &l;
      if (!layer || rx.xy.size() < 2) continue;
      std::vector<double> along(rx.xy.size(), 0.0);
      for (std::size_t k = 1; k < rx.xy.size(); ++k) {
        along[k] = along[k - 1] + std::sqrt(std::pow(rx.xy[k].x - rx.xy[k - 1].x, 2) +
                                            std::pow(rx.xy[k].y - rx.xy[k - 1].y, 2) +
                                            std::pow(rx.route->h[k] - rx.route->h[k - 1], 2));
      }
      Series s{rx.route->planner + " (" + fixed(rx.route->height_m, 0) + " m)",
               planner_colour(rx.route->planner),
               {},
               {},
               dashed(rx.route->planner)};
      // Cruise vertices are cell centres at the route's height (the ground ends are not).
      for (std::size_t k = 1; k + 1 < rx.xy.size(); ++k) {
        const plan::Cell c = planner::cell_of(d.layers, rx.xy[k].x, rx.xy[k].y);
        s.x.push_back(along.back() > 0 ? along[k] / along.back() : 0);
        s.y.push_back(layer->grid.inside(c) ? layer->error_m[layer->grid.index(c)] : NAN);
      }
      chart.series.push_back(std::move(s));
    }
    if (chart.series.empty()) return;
    std::string name = safe_name(id);
    while (!used_names.insert(name).second) name += "_";
    const std::string file = "plots/route_" + name + ".svg";
    write_line_chart_svg(path(file), chart, 560, 300);
    ++out.plots;
    body << "<figure><img src=\"" << file << "\" alt=\"error along the routes of " << h(id)
         << "\"></figure>\n";
  }

  void routes(std::ostringstream& body, const PlanSection& p) {
    body << "<h2 id=\"routes\">Routes</h2>\n";
    table3(body, p);
    out.plots += write_comparison_section(body, p.comparison, p.paired, p.ka_sweep, o.out_dir);
    out.requests = static_cast<int>(p.ids.size());
    std::set<std::string> used_names;
    for (const auto& id : p.ids) {
      body << "<h3 id=\"req-" << h(safe_name(id)) << "\">Request " << h(id) << "</h3>\n"
           << "<div class=\"request\">\n";
      request_table(body, p, id);
      route_chart(body, id, used_names);
      body << "</div>\n";
    }
  }

  void receiver(std::ostringstream& body, const ReceiverSection& r) {
    body << "<h2 id=\"receiver\">Receiver model and sky</h2>\n<div class=\"request\">\n";
    LineChart chart;
    chart.title = "Multipath error envelope: " + r.correlator +
                  ", d = " + fixed(r.spacing_chips, 2) + " chip, reflection " +
                  fixed(r.attenuation_db, 1) + " dB weaker";
    chart.x_label = "extra path of the reflection (m)";
    chart.y_label = "code tracking error (m)";
    chart.series = {r.in_phase, r.out_of_phase};
    chart.y_min =
        std::min(0.0, *std::min_element(r.out_of_phase.y.begin(), r.out_of_phase.y.end()) * 1.1);
    write_line_chart_svg(path("plots/envelope.svg"), chart);
    ++out.plots;
    body << "<figure><img src=\"plots/envelope.svg\" alt=\"multipath error envelope\">"
            "<figcaption>The error the map uses for a multipath (direct + reflected) signal "
            "(the paper's Fig. 3).</figcaption></figure>\n";
    write_sky_plot_svg(path("plots/sky.svg"), "Sky at " + d.slot.slot.start_utc + " (area centre)",
                       r.sky, r.mask_deg);
    ++out.plots;
    std::ostringstream systems;
    for (const auto& [letter, n] : r.per_system) systems << ' ' << letter << ' ' << n;
    body << "<figure><img src=\"plots/sky.svg\" alt=\"sky plot\"><figcaption>" << r.above_mask
         << " satellites above the " << fixed(r.mask_deg, 0)
         << "&deg; mask (dashed ring):" << systems.str()
         << ". G GPS, R GLONASS, E Galileo, C BeiDou, J QZSS.</figcaption></figure>\n</div>\n";
  }

  std::string facts(double seconds) const {
    std::ostringstream facts;
    facts << "<h2 id=\"run\">Run facts</h2>\n<table class=\"facts\">\n";
    auto fact = [&](const std::string& k, const std::string& v) {
      facts << "<tr><th class=\"text\">" << h(k) << "</th><td class=\"text\">" << v
            << "</td></tr>\n";
    };
    const auto& g = d.grid;
    fact("store", h(d.store_dir));
    fact("grid", h(g.srs_name) + (g.srs_id ? " (EPSG:" + std::to_string(g.srs_id) + ")" : "") +
                     ", " + fixed(g.resolution_m, 2) + " m cells, " + std::to_string(g.cells_x) +
                     " &times; " + std::to_string(g.cells_y) + " cells, tiles of " +
                     std::to_string(g.tile_size));
    const auto& s = d.slot;
    fact("slot", h(s.slot.id) + ": " + h(s.slot.start_utc) + " to " + h(s.slot.end_utc) + ", " +
                     std::to_string(s.slot.epochs) + " epochs");
    fact("published", h(s.published_at.value_or("")) + ", version <code>" +
                          h(s.published_version.value_or("")) + "</code>");
    if (!d.orbits.empty()) fact("orbits", h(store::summarize_orbits(d.orbits)));
    fact("units of the slot", std::to_string(d.units) + " (tile &times; height), " +
                                  std::to_string(d.unit_cells) + " cells, " +
                                  fixed(d.unit_compute_s, 1) + " s of compute");
    if (!d.runs.empty()) {
      const auto& r = d.runs.back();
      fact("latest run", "#" + std::to_string(r.id) + " " + h(r.status) + ", " + h(r.started_at) +
                             " to " + h(r.finished_at) + " on " + h(r.info.host) +
                             (r.info.shard.empty() ? "" : ", shard " + h(r.info.shard)) + ": " +
                             std::to_string(r.units_computed) + " units computed, " +
                             std::to_string(r.units_reused) + " reused, " +
                             std::to_string(r.units_failed) + " failed");
      fact("job", h(r.info.job_name) + ", <code>" + h(r.info.job_path) + "</code>, SHA-256 <code>" +
                      h(r.info.job_hash) + "</code>");
      const auto in = nlohmann::json::parse(r.info.inputs_json, nullptr, false);
      if (in.is_array()) {
        for (const auto& f : in) {
          if (!f.contains("path")) {  // the ground's vertical reference, not a file
            fact("ground heights", h(f.value("vertical_reference", "")) + " (geoid <code>" +
                                       h(f.value("geoid", "")) + "</code>)");
            continue;
          }
          fact("input " + f.value("role", std::string("file")),
               "<code>" + h(f.value("path", "")) + "</code>, " +
                   std::to_string(f.value("bytes", 0L)) + " bytes, SHA-256 <code>" +
                   h(f.value("sha256", "")) + "</code>");
        }
      }
    }
    if (d.plan) {
      fact("plan", "<code>" + h(fs::absolute(o.plan_dir).lexically_normal().string()) +
                       "</code>: " + std::to_string(d.plan->ids.size()) + " requests, " +
                       std::to_string(d.plan->failed_requests) +
                       " with a failed planner or height");
    }
    fact("report", h(store::utc_now_iso8601()) + ", written in " + fixed(seconds, 1) + " s");
    facts << "</table>\n";
    return facts.str();
  }
};

}  // namespace

ReportOutcome render_report(const ReportData& d, const ReportOptions& o, Reporter& reporter,
                            double gather_seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  ReportOutcome out;
  out.slot_id = d.slot.slot.id;
  out.notes = d.notes;
  fs::create_directories(fs::path(o.out_dir) / "maps");
  fs::create_directories(fs::path(o.out_dir) / "plots");
  Renderer r{d, o, out};
  std::ostringstream body;
  reporter.info("maps: " + std::to_string(d.layers.layers.size()) + " height layer(s)");
  r.maps(body);
  if (d.plan) {
    reporter.info("routes: " + std::to_string(d.plan->rows.size()) + " metrics rows");
    r.routes(body, *d.plan);
  }
  if (d.receiver) {
    reporter.info("receiver envelope and sky plot");
    r.receiver(body, *d.receiver);
  }
  if (d.validation) {
    reporter.info("validation: " + std::to_string(d.validation->columns.size()) +
                  " measured column(s)");
    out.plots += write_validation_section(body, *d.validation, o.out_dir);
  }
  if (d.obs_validation) {
    reporter.info("validation: " + std::to_string(d.obs_validation->satellites.size()) +
                  " satellite rows");
    out.plots += write_obs_validation_section(body, *d.obs_validation, o.out_dir);
  }
  const double seconds =
      gather_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>canyon report: " << h(d.slot.slot.id) << "</title>\n<style>" << kStyle
       << "</style>\n</head>\n<body>\n<h1>canyon report &mdash; slot " << h(d.slot.slot.id)
       << "</h1>\n<nav><a href=\"#maps\">Maps</a>"
       << (d.plan ? "<a href=\"#routes\">Routes</a>" : "")
       << (d.receiver ? "<a href=\"#receiver\">Receiver and sky</a>" : "")
       << (d.validation || d.obs_validation ? "<a href=\"#validation\">Validation</a>" : "")
       << "<a href=\"#run\">Run facts</a></nav>\n";
  for (const auto& n : out.notes) page << "<p class=\"note\">" << h(n) << "</p>\n";
  page << body.str() << r.facts(seconds) << "</body>\n</html>\n";
  out.index_html = (fs::path(o.out_dir) / "index.html").string();
  store::write_file_durably(out.index_html, page.str());
  return out;
}

ReportOutcome render_validation_report(const std::optional<ValidationSection>& sites,
                                       const std::optional<ObsValidationSection>& obs,
                                       const ReportOptions& o, Reporter& reporter) {
  ReportOutcome out;
  fs::create_directories(fs::path(o.out_dir) / "plots");
  std::ostringstream body;
  reporter.info("validation section");
  if (sites) out.plots += write_validation_section(body, *sites, o.out_dir);
  if (obs) out.plots += write_obs_validation_section(body, *obs, o.out_dir);
  const std::string dir = fs::absolute(o.validation_dir).lexically_normal().string();
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>canyon report: validation " << h(dir) << "</title>\n<style>" << kStyle
       << "</style>\n</head>\n<body>\n<h1>canyon report &mdash; validation</h1>\n"
       << "<nav><a href=\"#validation\">Validation</a><a href=\"#run\">Run facts</a></nav>\n"
       << body.str() << "<h2 id=\"run\">Run facts</h2>\n<table class=\"facts\">\n"
       << "<tr><th class=\"text\">validation</th><td class=\"text\"><code>" << h(dir)
       << "</code></td></tr>\n<tr><th class=\"text\">report</th><td class=\"text\">"
       << h(store::utc_now_iso8601()) << "</td></tr>\n</table>\n</body>\n</html>\n";
  out.index_html = (fs::path(o.out_dir) / "index.html").string();
  store::write_file_durably(out.index_html, page.str());
  return out;
}

}  // namespace canyon::report
