#include "plan_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/geo/geoid.hpp"
#include "canyon/store/durable_file.hpp"
#include "mission_files.hpp"
#include "plan_comparison.hpp"

namespace canyon::planner {

namespace {

std::string num(double v, int digits = 3) {
  return csv::number(v, digits);
}

nlohmann::ordered_json or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

namespace fs = std::filesystem;

// One output file, written as the batch goes to its temporary name beside the final one and
// renamed into place (fsync first) when the batch is done; removed if it never finishes.
class OutputFile : public store::DurableStream {
 public:
  OutputFile(const std::string& dir, const char* name, const char* header)
      : DurableStream((fs::path(dir) / name).string()) {
    stream() << header;
  }
};

struct PlanWriter::Impl {
  std::string dir;
  bool smoothing_on = false, compare3d_on = false, availability_on = false;
  std::unique_ptr<OutputFile> routes_file, metrics_file, smoothing_file, compare3d_file,
      departures_file;
  bool any_feature = false, any_departure = false;
  std::vector<PlannerKind> planners;
  // Every request's figures, for comparison.csv and paired.csv (a few dozen bytes per route).
  std::vector<RequestFigures> figures;
  MissionOptions mission;
  std::string missions_dir;
  bool mission_warned = false;
  Reporter* reporter = nullptr;
  // Geoid grids by name (opened once; nullptr when PROJ cannot use it, said once to the reporter).
  std::map<std::string, std::unique_ptr<geo::Geoid>> geoids;
  std::ostream& routes() { return routes_file->stream(); }

  // The geoid's N at (lon, lat) from the store's geoid grid; nothing when the store does not
  // record it or PROJ cannot use it.
  std::optional<double> undulation(const SlotLayers& L, double lon, double lat) {
    if (L.ground_vertical.empty()) return std::nullopt;
    auto it = geoids.find(L.geoid);
    if (it == geoids.end()) {
      std::unique_ptr<geo::Geoid> g;
      try {
        g = std::make_unique<geo::Geoid>(L.geoid);
      } catch (const std::exception& e) {
        reporter->warn(
            std::string("no geoid (routes.geojson z stays the height above ground, missions get "
                        "no AMSL altitudes): ") +
            e.what());
      }
      it = geoids.emplace(L.geoid, std::move(g)).first;
    }
    if (!it->second) return std::nullopt;
    try {
      return it->second->undulation(lon, lat);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }

  // The route's mission files (PlanWriter's `mission` formats); a store that cannot give them
  // (AMSL asked of a store without its ground's reference) is said once, routes go on.
  void mission_files(const RequestResult& res, const HeightRoute& r, const SlotLayers& L,
                     const geo::CoordinateTransform& to_wgs, const Endpoints& e,
                     std::optional<double> undulation_m) {
    try {
      write_mission_files(missions_dir, mission, res.request.id, to_string(r.planner), L,
                          mission_path(L, r), to_wgs, e, res.start, res.dest, undulation_m);
    } catch (const std::invalid_argument& err) {
      if (!mission_warned) reporter->warn(std::string("no mission files: ") + err.what());
      mission_warned = true;
    }
  }
  std::ostream& metrics_out() { return metrics_file->stream(); }

  void metrics_rows(const RequestResult& res) {
    for (const auto& r : res.routes) {
      metrics_out() << csv::field(res.request.id) << ',' << to_string(r.planner) << ','
                    << num(r.height_m, 1) << ',' << (r.found ? "ok" : "failed") << ','
                    << (r.found ? num(r.distance_m) : "") << ','
                    << (r.found ? num(r.horizontal_m) : "") << ','
                    << (r.found ? num(r.mean_error_m) : "") << ','
                    << (r.found ? num(r.max_error_m) : "") << ',' << (r.found ? num(r.mean_cp) : "")
                    << ',' << (r.found ? num(r.p, 4) : "") << ',' << (r.chosen ? 1 : 0) << ','
                    << r.expanded << ',' << csv::quoted(r.reason) << ','
                    << (r.found && std::isfinite(r.cost) ? num(r.cost, 4) : "") << ','
                    << (std::isfinite(r.optimal_cost) ? num(r.optimal_cost, 4) : "");
      if (availability_on)
        metrics_out() << ','
                      << (r.found && std::isfinite(r.mean_availability)
                              ? num(r.mean_availability, 4)
                              : "");
      metrics_out() << '\n';
    }
    if (res.status != "ok") {
      metrics_out() << csv::field(res.request.id) << ",,,failed,,,,,,,0,0,"
                    << csv::quoted(res.reason) << ",,\n";
    }
  }

  // With --3d: the 3D route next to the chosen 2D + height route, both in the 3D graph.
  void compare3d_row(const RequestResult& res) {
    if (res.status != "ok") return;
    const HeightRoute *r3 = nullptr, *r2 = nullptr;
    for (const auto& r : res.routes) {
      if (r.planner == PlannerKind::Proposed3d && r.found) r3 = &r;
      if (r.planner == PlannerKind::Proposed && r.chosen) r2 = &r;
    }
    if (!r3 || !r2) return;
    int changes = 0;
    for (std::size_t k = 1; k < r3->path_layers.size(); ++k)
      changes += r3->path_layers[k] != r3->path_layers[k - 1];
    compare3d_file->stream() << csv::field(res.request.id) << ',' << num(r3->graph_cost) << ','
                             << num(r2->graph_cost) << ',' << num(r3->p, 4) << ',' << num(r2->p, 4)
                             << ',' << num(r3->distance_m) << ',' << num(r2->distance_m) << ','
                             << num(r3->mean_cp) << ',' << num(r2->mean_cp) << ','
                             << num(r3->mean_error_m) << ',' << num(r2->mean_error_m) << ','
                             << num(r3->height_m, 1) << ',' << num(r2->height_m, 1) << ','
                             << changes << '\n';
  }

  void smoothing_row(const RequestResult& res, const HeightRoute& r) {
    const auto& sm = *r.smoothed;
    smoothing_file->stream() << csv::field(res.request.id) << ',' << to_string(r.planner) << ','
                             << num(r.height_m, 1) << ',' << sm.before.turns << ','
                             << sm.after.turns << ',' << num(sm.before.total_turn_deg, 1) << ','
                             << num(sm.after.total_turn_deg, 1) << ','
                             << num(sm.before.max_turn_deg, 1) << ','
                             << num(sm.after.max_turn_deg, 1) << ',' << num(sm.before.length_m)
                             << ',' << num(sm.after.length_m) << ',' << num(sm.cost_before) << ','
                             << num(sm.cost_after) << ',' << num(r.mean_cp) << ','
                             << num(r.smoothed_mean_cp) << ',' << num(r.mean_error_m) << ','
                             << num(r.smoothed_mean_error_m) << '\n';
  }

  // The chosen route as a 3D LineString: climb at the start, the cruise (cell centres, the
  // smoothed points, or the 3D route's nodes at their layers' heights), descent. z is what the
  // GeoJSON CRS (RFC 7946: WGS 84, EPSG:4979) says: metres above the ellipsoid, i.e. the ground
  // (or a fixed altitude) plus the flight height, plus the geoid undulation where the ground is
  // orthometric. The undulation is taken once, at the start: it changes by centimetres over a
  // route in a city. Stores that do not record the ground's reference keep z = height above
  // ground, said in z_reference. `undulation_m`: N at the request's start (undulation()).
  void feature(const RequestResult& res, const HeightRoute& r, const SlotLayers& L,
               const geo::CoordinateTransform& to_wgs, const Endpoints& e,
               std::optional<double> undulation_m) {
    // What turns a height in the ground band's vertical reference into an ellipsoidal one: N
    // for an orthometric ground, 0 for an ellipsoidal one, nothing when the store does not
    // record the reference.
    std::optional<double> offset;
    if (!L.ground_m.empty() && L.ground_vertical == "ellipsoidal") offset = 0.0;
    if (!L.ground_m.empty() && L.ground_vertical == "orthometric") offset = undulation_m;
    // z of a point flown at `layer` (nullptr: on the ground) over (x, y).
    const auto z_at = [&](double x, double y, const SlotLayer* layer) {
      const double above = layer ? layer->height_m : 0.0;
      if (!offset) return above;  // as the store's heights say, nothing more known
      if (layer && layer->elevation_m) return *layer->elevation_m + *offset;
      return ground_at(L, cell_of(L, x, y)).value_or(0.0) + above + *offset;
    };
    nlohmann::ordered_json coords = nlohmann::ordered_json::array();
    const auto lonlat = [&](double x, double y, const SlotLayer* layer) {
      const geo::XY p = to_wgs.apply({x, y});
      coords.push_back({std::round(p.x * 1e7) / 1e7, std::round(p.y * 1e7) / 1e7,
                        std::round(z_at(x, y, layer) * 1e3) / 1e3});
    };
    const SlotLayer* cruise = &L.layers[static_cast<std::size_t>(r.layer)];
    lonlat(e.start_x, e.start_y, nullptr);
    if (r.smoothed) {  // points in cell units: x from the west edge, y from the north edge
      for (const auto& p : r.smoothed->points)
        lonlat(L.left + p.x * L.pixel, L.top - p.y * L.pixel, cruise);
    } else {
      for (std::size_t k = 0; k < r.path.size(); ++k) {
        const auto& c = r.path[k];
        const SlotLayer* layer =
            r.path_layers.empty() ? cruise : &L.layers[static_cast<std::size_t>(r.path_layers[k])];
        lonlat(L.left + (c.x + 0.5) * L.pixel, L.top - (c.y + 0.5) * L.pixel, layer);
      }
    }
    lonlat(e.dest_x, e.dest_y, nullptr);
    nlohmann::ordered_json f = {
        {"type", "Feature"},
        {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
        {"properties",
         {{"id", res.request.id},
          {"planner", to_string(r.planner)},
          {"slot", L.slot_id},
          {"height_m", r.height_m},
          {"distance_m", r.distance_m},
          {"horizontal_m", r.horizontal_m},
          {"mean_error_m", or_null(r.mean_error_m)},
          {"max_error_m", r.max_error_m},
          {"mean_cp", r.mean_cp},
          {"p_h", r.p},
          {"d0_m", res.d0_m},
          {"ka", res.ka},
          {"vertical_m", r.vertical_m},
          {"height_reference",
           L.layers[static_cast<std::size_t>(r.layer)].elevation_m ? "fixed altitude" : "ground"},
          {"z_reference", offset ? "ellipsoid" : "ground"},
          {"geoid_undulation_m", offset ? or_null(*offset) : nlohmann::ordered_json(nullptr)},
          {"start_ground_m", or_null(ground_at(L, res.start).value_or(NAN))},
          {"dest_ground_m", or_null(ground_at(L, res.dest).value_or(NAN))},
          {"start_snapped_m", e.start_snapped_m},
          {"dest_snapped_m", e.dest_snapped_m},
          {"smoothed", r.smoothed.has_value()}}}};
    if (r.planner == PlannerKind::Potential) f["properties"]["local_minima"] = r.local_minima;
    if (r.smoothed) {
      auto& props = f["properties"];
      props["turns_grid"] = r.smoothed->before.turns;
      props["turns"] = r.smoothed->after.turns;
      props["max_turn_deg_grid"] = r.smoothed->before.max_turn_deg;
      props["max_turn_deg"] = r.smoothed->after.max_turn_deg;
      props["horizontal_smoothed_m"] = r.smoothed->after.length_m;
      props["cost_grid"] = r.smoothed->cost_before;
      props["cost_smoothed"] = r.smoothed->cost_after;
    }
    if (availability_on) f["properties"]["mean_availability"] = or_null(r.mean_availability);
    // As one FeatureCollection's compact dump would write it, a feature at a time.
    routes() << (any_feature ? "," : "") << f.dump();
    any_feature = true;
  }
};

PlanWriter::PlanWriter(const std::string& dir, bool smoothing, bool compare3d,
                       const std::vector<PlannerKind>& planners, Reporter& reporter,
                       const MissionOptions& mission, bool availability)
    : impl_(std::make_unique<Impl>()) {
  fs::create_directories(dir);
  Impl& m = *impl_;
  m.reporter = &reporter;
  m.mission = mission;
  if (mission.any()) {
    m.missions_dir = (fs::path(dir) / "missions").string();
    fs::create_directories(m.missions_dir);
  }
  m.dir = dir;
  m.planners = planners;
  m.smoothing_on = smoothing;
  m.availability_on = availability;
  m.compare3d_on = compare3d;
  m.routes_file = std::make_unique<OutputFile>(dir, "routes.geojson",
                                               "{\"type\":\"FeatureCollection\",\"features\":[");
  const std::string metrics_header =
      std::string(
          "id,planner,height_m,status,distance_m,horizontal_m,mean_error_m,max_error_m,"
          "mean_cp,p_h,chosen,expanded,reason,cost,optimal_cost") +
      (availability ? ",mean_availability\n" : "\n");
  m.metrics_file = std::make_unique<OutputFile>(dir, "metrics.csv", metrics_header.c_str());
  m.smoothing_file = std::make_unique<OutputFile>(
      dir, "smoothing.csv",
      "id,planner,height_m,turns_grid,turns_smooth,total_turn_deg_grid,"
      "total_turn_deg_smooth,max_turn_deg_grid,max_turn_deg_smooth,"
      "horizontal_grid_m,horizontal_smooth_m,cost_grid,cost_smooth,mean_cp_grid,"
      "mean_cp_smooth,mean_error_grid_m,mean_error_smooth_m\n");
  m.compare3d_file = std::make_unique<OutputFile>(
      dir, "compare3d.csv",
      "id,cost_3d,cost_2d,p_h_3d,p_h_2d,distance_3d_m,distance_2d_m,mean_cp_3d,"
      "mean_cp_2d,mean_error_3d_m,mean_error_2d_m,max_height_3d_m,height_2d_m,"
      "layer_changes_3d\n");
  m.departures_file = std::make_unique<OutputFile>(
      dir, "departures.csv",
      "id,window,slot,departure_utc,status,planner,height_m,p_h,distance_m,mean_cp,chosen\n");
}

PlanWriter::~PlanWriter() = default;

void PlanWriter::add_result(const RequestResult& res, const SlotLayers* layers,
                            const geo::CoordinateTransform* to_wgs, const Endpoints& ends) {
  impl_->figures.push_back(figures_of(res));
  impl_->compare3d_row(res);
  impl_->metrics_rows(res);
  if (!layers || !to_wgs) return;
  // The geoid at the start, once per request: every route of it takes off there.
  const geo::XY start = to_wgs->apply({ends.start_x, ends.start_y});
  const bool needs_geoid = layers->ground_vertical == "orthometric" || impl_->mission.any();
  const std::optional<double> n =
      needs_geoid ? impl_->undulation(*layers, start.x, start.y) : std::nullopt;
  for (const auto& r : res.routes) {
    if (!r.chosen) continue;
    if (r.smoothed) impl_->smoothing_row(res, r);
    impl_->feature(res, r, *layers, *to_wgs, ends, n);
    if (impl_->mission.any()) impl_->mission_files(res, r, *layers, *to_wgs, ends, n);
  }
}

void PlanWriter::add_departure(const Request& c, const RequestResult& res,
                               const std::string& slot_id, bool chosen) {
  impl_->any_departure = true;
  const HeightRoute* best = nullptr;  // the proposed planner's choice, else the first planner's
  for (const auto& r : res.routes)
    if (r.chosen && (!best || r.planner == PlannerKind::Proposed)) best = &r;
  impl_->departures_file->stream()
      << csv::field(c.id) << ',' << c.departure_window << ',' << slot_id << ',' << c.departure_utc
      << ',' << res.status << ',' << (best ? to_string(best->planner) : "") << ','
      << (best ? num(best->height_m, 1) : "") << ',' << (best ? num(best->p, 4) : "") << ','
      << (best ? num(best->distance_m) : "") << ',' << (best ? num(best->mean_cp) : "") << ','
      << (chosen ? 1 : 0) << '\n';
}

void PlanWriter::finish() {
  Impl& m = *impl_;
  m.routes() << "]}\n";
  const Comparison c = compare(m.figures, m.planners);
  OutputFile comparison(m.dir, "comparison.csv", "");
  comparison.stream() << comparison_csv(c, m.availability_on);
  OutputFile paired(m.dir, "paired.csv", "");
  paired.stream() << paired_csv(c);
  m.routes_file->commit();
  m.metrics_file->commit();
  comparison.commit();
  paired.commit();
  if (m.smoothing_on) m.smoothing_file->commit();
  if (m.compare3d_on) m.compare3d_file->commit();
  if (m.any_departure) m.departures_file->commit();
}

}  // namespace canyon::planner
