#include "report_builder.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "canyon/core/markup.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/receiver/envelope.hpp"
#include "canyon/store/durable_file.hpp"
#include "canyon/store/store_index.hpp"
#include "job_file.hpp"
#include "map_image.hpp"
#include "map_inputs.hpp"
#include "map_layout.hpp"
#include "map_runner.hpp"
#include "plan_outputs.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"
#include "style_classes.hpp"
#include "svg_plot.hpp"

namespace canyon::report {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kPlanners = {"proposed", "conventional", "potential"};

std::string planner_colour(const std::string& p) {
  if (p == "proposed") return "#1f3fff";
  if (p == "conventional") return "#6a3d9a";
  if (p == "potential") return "#e7298a";
  return "#444444";
}

std::string system_colour(char letter) {
  switch (letter) {
    case 'G':
      return "#1f77b4";
    case 'R':
      return "#d62728";
    case 'E':
      return "#2ca02c";
    case 'C':
      return "#ff7f0e";
    case 'J':
      return "#9467bd";
    case 'I':
      return "#8c564b";
    default:
      return "#7f7f7f";
  }
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "&ndash;";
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
  for (const auto& c : map::style_classes(variable)) {
    o << "<li><span class=\"swatch\" style=\"background:" << c.colour << "\"></span>" << h(c.label)
      << "</li>";
  }
  o << "<li><span class=\"swatch\" style=\"background:" << map::kObstacleColour
    << "\"></span>obstacle</li><li><span class=\"swatch\" style=\"background:" << map::kNoFixColour
    << "\"></span>no fix</li></ul>";
  return o.str();
}

std::string planner_legend_html(const std::set<std::string>& planners) {
  std::ostringstream o;
  o << "<ul class=\"legend\">";
  for (const auto& p : kPlanners) {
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

struct Stopwatch {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

}  // namespace

ReportOutcome write_report(const ReportOptions& o) {
  const Stopwatch clock;
  ReportOutcome out;
  auto say = [&](const std::string& what) {
    if (o.progress) std::cerr << "canyon report: " << what << '\n';
  };
  const std::string index_file = map::index_path(o.store_dir);
  if (!fs::exists(index_file)) {
    throw std::runtime_error(o.store_dir + ": not a canyon store (no index.gpkg)");
  }
  const store::StoreIndex index(index_file);
  const store::GridDefinition grid = index.grid();
  const auto runs = index.runs();
  const auto heights = index.heights();

  // Plan outputs first: they name the slot their routes were planned on.
  std::optional<MetricsTable> metrics;
  std::vector<PlannedRoute> routes;
  if (!o.plan_dir.empty()) {
    metrics = read_metrics_csv((fs::path(o.plan_dir) / "metrics.csv").string());
    routes = read_routes_geojson((fs::path(o.plan_dir) / "routes.geojson").string());
  }

  // The slot.
  std::optional<store::SlotState> slot;
  for (const auto& st : index.slot_states()) {
    if (!st.published_version) continue;
    const bool wanted =
        !o.slot.empty()
            ? (st.slot.id == o.slot || (st.slot.start_utc <= o.slot && o.slot < st.slot.end_utc))
            : (!routes.empty() ? st.slot.id == routes.front().slot : true);
    if (wanted) {
      slot = st;
      break;
    }
  }
  if (!slot) {
    throw std::runtime_error(
        o.store_dir + ": no published slot" +
        (o.slot.empty() ? std::string() : " matching '" + o.slot + "'") +
        (routes.empty() ? "" : " (the routes were planned on slot " + routes.front().slot + ")"));
  }
  out.slot_id = slot->slot.id;
  say("slot " + slot->slot.id + ": reading the layers");
  const planner::SlotLayers layers =
      planner::load_slot_layers(o.store_dir, slot->slot.start_utc, planner::LayerOptions{});
  const int cols = layers.layers.empty() ? 0 : layers.layers.front().grid.width;
  const int rows = layers.layers.empty() ? 0 : layers.layers.front().grid.height;

  // The job: buildings, receiver and navigation. Optional: the store is readable without it.
  std::string job_path = o.job_path;
  if (job_path.empty() && !runs.empty()) job_path = runs.back().info.job_path;
  std::optional<job::Job> job;
  std::unique_ptr<map::MapLayout> layout;
  std::unique_ptr<map::MapInputs> inputs;
  if (!job_path.empty() && fs::exists(job_path)) {
    say("job " + job_path + ": loading buildings and navigation");
    job = job::read_job(job_path);
    layout = std::make_unique<map::MapLayout>(*job);
    if (layout->grid_definition().key() != grid.key()) {
      out.notes.push_back("The job " + job_path +
                          " no longer describes this store's grid: buildings, receiver envelope "
                          "and sky plot are left out.");
      job.reset();
      layout.reset();
    } else {
      inputs = std::make_unique<map::MapInputs>(*job, *layout);
    }
  } else {
    out.notes.push_back("No job file (" +
                        (job_path.empty() ? std::string("none recorded") : job_path + " is gone") +
                        "): buildings, receiver envelope and sky plot are left out. Pass --job.");
  }

  fs::create_directories(fs::path(o.out_dir) / "maps");
  fs::create_directories(fs::path(o.out_dir) / "plots");

  // Footprints inside the mapped extent.
  std::vector<MapFootprint> footprints;
  if (inputs) {
    const double x0 = layers.left, x1 = layers.left + cols * layers.pixel;
    const double y1 = layers.top, y0 = layers.top - rows * layers.pixel;
    for (const auto& b : inputs->model().buildings) {
      double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
      for (const auto& p : b.footprint.outer) {
        bx0 = std::min(bx0, p.x), bx1 = std::max(bx1, p.x);
        by0 = std::min(by0, p.y), by1 = std::max(by1, p.y);
      }
      if (bx1 < x0 || bx0 > x1 || by1 < y0 || by0 > y1) continue;
      MapFootprint f;
      auto add = [&](const city::Ring& ring) {
        std::vector<XY> r;
        for (const auto& p : ring) r.push_back({p.x, p.y});
        f.rings.push_back(std::move(r));
      };
      add(b.footprint.outer);
      for (const auto& hole : b.footprint.holes) add(hole);
      footprints.push_back(std::move(f));
    }
  }

  // Routes in the store's CRS.
  struct RouteXY {
    const PlannedRoute* route;
    std::vector<XY> xy;
  };
  std::vector<RouteXY> routes_xy;
  std::set<std::string> planners_seen;
  if (!routes.empty()) {
    const geo::CoordinateTransform to_store(geo::Crs::wgs84(),
                                            geo::Crs::from_user_input(layers.crs_wkt));
    for (const auto& r : routes) {
      if (r.slot != slot->slot.id) continue;
      RouteXY rx{&r, {}};
      for (std::size_t k = 0; k < r.lon.size(); ++k) {
        const geo::XY p = to_store.apply({r.lon[k], r.lat[k]});
        rx.xy.push_back({p.x, p.y});
      }
      planners_seen.insert(r.planner);
      routes_xy.push_back(std::move(rx));
    }
  }

  std::ostringstream body;
  // ---- maps per height
  say("maps: " + std::to_string(layers.layers.size()) + " height layer(s)");
  body << "<h2 id=\"maps\">Predicted error and contact points per height layer</h2>\n"
       << "<p>Worst horizontal positioning error over the slot's epochs (<code>error_max_m</code>) "
          "and contact points (<code>cp</code>: buildings taller than the layer whose walls lie "
          "within the error radius), as mapped for slot <b>"
       << h(slot->slot.id) << "</b> (" << h(slot->slot.start_utc) << " to " << h(slot->slot.end_utc)
       << "). Colours are those of the store's QGIS styles. Routes are drawn on the layer they "
          "cruise at.</p>\n";
  if (!routes_xy.empty()) body << planner_legend_html(planners_seen) << '\n';
  for (std::size_t k = 0; k < layers.layers.size(); ++k) {
    const auto& layer = layers.layers[k];
    const std::string label =
        k < heights.size() ? heights[k].label : "h" + fixed(layer.height_m, 1) + "m";
    std::vector<MapRoute> on_layer;
    int route_count = 0;
    for (const auto& rx : routes_xy) {
      if (std::abs(rx.route->height_m - layer.height_m) > 1e-6) continue;
      ++route_count;
      // The cruise only (the first and last points are the climb's and descent's ground ends).
      MapRoute m{rx.xy, planner_colour(rx.route->planner), rx.route->planner == "conventional"};
      on_layer.push_back(std::move(m));
    }
    body << "<h3>" << fixed(layer.height_m, 1) << " m above ground (" << h(label) << ")"
         << (route_count ? ", " + std::to_string(route_count) + " route(s)" : std::string())
         << "</h3>\n<div class=\"maps\">\n";
    for (const std::string variable : {"error_max_m", "cp"}) {
      const std::string file = "maps/" + safe_name(label) + "_" + variable + ".png";
      MapRaster raster;
      raster.values = variable == "cp" ? layer.cp.data() : layer.error_m.data();
      raster.blocked = layer.grid.blocked.data();
      raster.cols = cols;
      raster.rows = rows;
      raster.left = layers.left;
      raster.top = layers.top;
      raster.pixel = layers.pixel;
      raster.classes = &map::style_classes(variable);
      write_map_png((fs::path(o.out_dir) / file).string(), raster, footprints, on_layer, o.max_px);
      ++out.maps;
      body << "<figure><img src=\"" << file << "\" alt=\"" << variable << " at "
           << fixed(layer.height_m, 1) << " m\"><figcaption>"
           << (variable == "cp" ? "contact points" : "worst horizontal error (m)")
           << "</figcaption>" << legend_html(variable) << "</figure>\n";
    }
    body << "</div>\n";
  }

  // ---- routes and metrics
  if (metrics) {
    say("routes: " + std::to_string(metrics->rows.size()) + " metrics rows");
    body << "<h2 id=\"routes\">Routes</h2>\n";
    // Table 3: means over requests of the chosen height's route, per planner.
    body << "<h3>Planner comparison (the paper's Table 3): mean over requests, chosen "
            "height</h3>\n<table class=\"table3\"><tr><th class=\"text\">planner</th>"
            "<th>requests</th><th>distance (m)</th><th>mean error (m)</th><th>mean CP</th></tr>\n";
    for (const auto& p : kPlanners) {
      double d = 0, e = 0, cp = 0;
      int n = 0, ne = 0;
      for (const auto& r : metrics->rows) {
        if (r.at("planner") != p || r.at("chosen") != "1" || r.at("status") != "ok") continue;
        ++n;
        d += std::stod(r.at("distance_m"));
        cp += std::stod(r.at("mean_cp"));
        if (!r.at("mean_error_m").empty() && r.at("mean_error_m") != "nan") {
          e += std::stod(r.at("mean_error_m"));
          ++ne;
        }
      }
      if (!n) continue;
      body << "<tr data-planner=\"" << p << "\"><td class=\"text\">" << p << "</td><td>" << n
           << "</td><td>" << fixed(d / n, 1) << "</td><td>" << (ne ? fixed(e / ne, 1) : "&ndash;")
           << "</td><td>" << fixed(cp / n, 2) << "</td></tr>\n";
    }
    body << "</table>\n";

    // Per request: P(h) across heights (Table 4) with the chosen height marked, and the error
    // along each planner's route (Fig. 15).
    std::vector<std::string> ids;
    for (const auto& r : metrics->rows) {
      if (std::find(ids.begin(), ids.end(), r.at("id")) == ids.end()) ids.push_back(r.at("id"));
    }
    out.requests = static_cast<int>(ids.size());
    static const std::vector<std::pair<std::string, std::string>> kColumns = {
        {"planner", "planner"},
        {"height_m", "height (m)"},
        {"status", "status"},
        {"distance_m", "d(h) (m)"},
        {"horizontal_m", "horizontal (m)"},
        {"mean_error_m", "mean error (m)"},
        {"max_error_m", "max error (m)"},
        {"mean_cp", "mean CP"},
        {"p_h", "P(h)"},
        {"chosen", "chosen"}};
    std::set<std::string> used_names;
    for (const auto& id : ids) {
      body << "<h3 id=\"req-" << h(safe_name(id)) << "\">Request " << h(id) << "</h3>\n"
           << "<div class=\"request\">\n<table class=\"metrics\" data-request=\"" << h(id)
           << "\"><tr>";
      for (const auto& c : kColumns) {
        body << "<th" << (c.first == "planner" || c.first == "status" ? " class=\"text\"" : "")
             << ">" << c.second << "</th>";
      }
      body << "</tr>\n";
      std::string reason;
      for (const auto& r : metrics->rows) {
        if (r.at("id") != id) continue;
        const bool chosen = r.at("chosen") == "1";
        const bool failed = r.at("status") != "ok";
        if (failed && reason.empty() && r.count("reason")) reason = r.at("reason");
        body << "<tr" << (chosen ? " class=\"chosen\"" : failed ? " class=\"failed\"" : "") << ">";
        for (const auto& c : kColumns) {
          const std::string& v = r.at(c.first);
          const bool text = c.first == "planner" || c.first == "status";
          body << "<td data-col=\"" << c.first << "\"" << (text ? " class=\"text\"" : "") << ">"
               << (c.first == "chosen" ? (chosen ? "&#10003;" : "") : h(v)) << "</td>";
        }
        body << "</tr>\n";
      }
      body << "</table>\n";
      if (!reason.empty()) body << "<p class=\"note\">" << h(reason) << "</p>\n";

      LineChart chart;
      chart.title = "Error along the route, request " + id;
      chart.x_label = "fraction of the route flown (3D length)";
      chart.y_label = "worst horizontal error (m)";
      chart.x_min = 0;
      chart.x_max = 1;
      for (const auto& rx : routes_xy) {
        if (rx.route->id != id) continue;
        const planner::SlotLayer* layer = nullptr;
        for (const auto& l : layers.layers)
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
                 rx.route->planner == "conventional"};
        // Cruise vertices are cell centres at the route's height (the ground ends are not).
        for (std::size_t k = 1; k + 1 < rx.xy.size(); ++k) {
          const plan::Cell c = planner::cell_of(layers, rx.xy[k].x, rx.xy[k].y);
          s.x.push_back(along.back() > 0 ? along[k] / along.back() : 0);
          s.y.push_back(layer->grid.inside(c) ? layer->error_m[layer->grid.index(c)] : NAN);
        }
        chart.series.push_back(std::move(s));
      }
      if (!chart.series.empty()) {
        std::string name = safe_name(id);
        while (!used_names.insert(name).second) name += "_";
        const std::string file = "plots/route_" + name + ".svg";
        write_line_chart_svg((fs::path(o.out_dir) / file).string(), chart, 560, 300);
        ++out.plots;
        body << "<figure><img src=\"" << file << "\" alt=\"error along the routes of " << h(id)
             << "\"></figure>\n";
      }
      body << "</div>\n";
    }
  }

  // ---- receiver and sky
  if (inputs) {
    say("receiver envelope and sky plot");
    body << "<h2 id=\"receiver\">Receiver model and sky</h2>\n<div class=\"request\">\n";
    const auto& env = inputs->envelope();
    LineChart chart;
    const auto& cfg = env.config();
    chart.title = std::string("Multipath error envelope: ") + receiver::to_string(cfg.correlator) +
                  ", d = " + fixed(cfg.spacing_chips, 2) + " chip, reflection " +
                  fixed(cfg.attenuation_db, 1) + " dB weaker";
    chart.x_label = "extra path of the reflection (m)";
    chart.y_label = "code tracking error (m)";
    Series in{"in phase (upper bound)", "#d73027", {}, {}, false};
    Series outp{"out of phase", "#1f3fff", {}, {}, true};
    for (std::size_t i = 0; i < env.in_phase_chips().size(); i += 5) {
      const double delay_m = static_cast<double>(i) * env.step_chips() * receiver::kChipLengthM;
      in.x.push_back(delay_m);
      in.y.push_back(env.in_phase_chips()[i] * receiver::kChipLengthM);
      outp.x.push_back(delay_m);
      outp.y.push_back(env.out_of_phase_chips()[i] * receiver::kChipLengthM);
    }
    chart.series = {in, outp};
    chart.y_min = std::min(0.0, *std::min_element(outp.y.begin(), outp.y.end()) * 1.1);
    write_line_chart_svg((fs::path(o.out_dir) / "plots/envelope.svg").string(), chart);
    ++out.plots;
    body << "<figure><img src=\"plots/envelope.svg\" alt=\"multipath error envelope\">"
            "<figcaption>The error the map uses for a multipath (direct + reflected) signal "
            "(the paper's Fig. 3).</figcaption></figure>\n";

    gnss::NavigationSet nav;
    const geo::GpsTime t = geo::parse_iso8601(slot->slot.start_utc);
    for (const auto& f : job->navigation_files) gnss::load_nav_file(nav, f, t);
    nav.finalize();
    gnss::SkyQuery q;
    q.time = t;
    q.observer = inputs->frame().origin_geodetic();
    q.mask_deg = 0;
    q.explain_unavailable = false;
    std::vector<SkyPoint> points;
    std::map<char, int> per_system;
    int above_mask = 0;
    for (const auto& s : gnss::compute_sky(nav, q).satellites) {
      if (!s.look) continue;
      const std::string sid = s.sat.to_string();
      const double el = s.look->elevation_rad * 180 / M_PI;
      if (el >= job->receiver.mask_deg) ++above_mask, ++per_system[sid[0]];
      points.push_back({sid, s.look->azimuth_rad * 180 / M_PI, el, system_colour(sid[0])});
    }
    write_sky_plot_svg((fs::path(o.out_dir) / "plots/sky.svg").string(),
                       "Sky at " + slot->slot.start_utc + " (area centre)", points,
                       job->receiver.mask_deg);
    ++out.plots;
    std::ostringstream systems;
    for (const auto& [letter, n] : per_system) systems << ' ' << letter << ' ' << n;
    body << "<figure><img src=\"plots/sky.svg\" alt=\"sky plot\"><figcaption>" << above_mask
         << " satellites above the " << fixed(job->receiver.mask_deg, 0)
         << "&deg; mask (dashed ring):" << systems.str()
         << ". G GPS, R GLONASS, E Galileo, C BeiDou, J QZSS.</figcaption></figure>\n</div>\n";
  }

  // ---- run facts
  std::ostringstream facts;
  facts << "<h2 id=\"run\">Run facts</h2>\n<table class=\"facts\">\n";
  auto fact = [&](const std::string& k, const std::string& v) {
    facts << "<tr><th class=\"text\">" << h(k) << "</th><td class=\"text\">" << v << "</td></tr>\n";
  };
  fact("store", h(fs::absolute(o.store_dir).lexically_normal().string()));
  fact("grid", h(grid.srs_name) +
                   (grid.srs_id ? " (EPSG:" + std::to_string(grid.srs_id) + ")" : "") + ", " +
                   fixed(grid.resolution_m, 2) + " m cells, " + std::to_string(grid.cells_x) +
                   " &times; " + std::to_string(grid.cells_y) + " cells, tiles of " +
                   std::to_string(grid.tile_size));
  fact("slot", h(slot->slot.id) + ": " + h(slot->slot.start_utc) + " to " + h(slot->slot.end_utc) +
                   ", " + std::to_string(slot->slot.epochs) + " epochs");
  fact("published", h(slot->published_at.value_or("")) + ", version <code>" +
                        h(slot->published_version.value_or("")) + "</code>");
  {
    double compute = 0;
    long cells = 0, units = 0;
    for (const auto& u : index.expected_unit_rows(slot->slot.id)) {
      compute += u.compute_s;
      cells += u.cells;
      ++units;
    }
    fact("units of the slot", std::to_string(units) + " (tile &times; height), " +
                                  std::to_string(cells) + " cells, " + fixed(compute, 1) +
                                  " s of compute");
  }
  if (!runs.empty()) {
    const auto& r = runs.back();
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
        fact("input " + f.value("role", std::string("file")),
             "<code>" + h(f.value("path", "")) + "</code>, " +
                 std::to_string(f.value("bytes", 0L)) + " bytes, SHA-256 <code>" +
                 h(f.value("sha256", "")) + "</code>");
      }
    }
  }
  if (metrics) {
    long failed = 0;
    std::set<std::string> failed_ids;
    for (const auto& r : metrics->rows)
      if (r.at("status") != "ok") failed_ids.insert(r.at("id"));
    failed = static_cast<long>(failed_ids.size());
    fact("plan", "<code>" + h(fs::absolute(o.plan_dir).lexically_normal().string()) +
                     "</code>: " + std::to_string(out.requests) + " requests, " +
                     std::to_string(failed) + " with a failed planner or height");
  }
  fact("report", h(store::utc_now_iso8601()) + ", written in " + fixed(clock.seconds(), 1) + " s");
  facts << "</table>\n";

  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>canyon report: " << h(slot->slot.id) << "</title>\n<style>" << kStyle
       << "</style>\n</head>\n<body>\n<h1>canyon report &mdash; slot " << h(slot->slot.id)
       << "</h1>\n<nav><a href=\"#maps\">Maps</a>"
       << (metrics ? "<a href=\"#routes\">Routes</a>" : "")
       << (inputs ? "<a href=\"#receiver\">Receiver and sky</a>" : "")
       << "<a href=\"#run\">Run facts</a></nav>\n";
  for (const auto& n : out.notes) page << "<p class=\"note\">" << h(n) << "</p>\n";
  page << body.str() << facts.str() << "</body>\n</html>\n";
  out.index_html = (fs::path(o.out_dir) / "index.html").string();
  store::write_file_durably(out.index_html, page.str());
  return out;
}

}  // namespace canyon::report
