#include "plan_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/store/durable_file.hpp"

namespace canyon::planner {

namespace {

std::string num(double v, int digits = 3) {
  return csv::number(v, digits);
}

nlohmann::ordered_json or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

struct PlanWriter::Impl {
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  std::ostringstream metrics, smoothing, compare3d, departures;
  bool any_departure = false;

  void metrics_rows(const RequestResult& res) {
    for (const auto& r : res.routes) {
      metrics << csv::field(res.request.id) << ',' << to_string(r.planner) << ','
              << num(r.height_m, 1) << ',' << (r.found ? "ok" : "failed") << ','
              << (r.found ? num(r.distance_m) : "") << ',' << (r.found ? num(r.horizontal_m) : "")
              << ',' << (r.found ? num(r.mean_error_m) : "") << ','
              << (r.found ? num(r.max_error_m) : "") << ',' << (r.found ? num(r.mean_cp) : "")
              << ',' << (r.found ? num(r.p, 4) : "") << ',' << (r.chosen ? 1 : 0) << ','
              << r.expanded << ',' << csv::quoted(r.reason) << '\n';
    }
    if (res.status != "ok") {
      metrics << csv::field(res.request.id) << ",,,failed,,,,,,,0,0," << csv::quoted(res.reason)
              << "\n";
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
    compare3d << csv::field(res.request.id) << ',' << num(r3->graph_cost) << ','
              << num(r2->graph_cost) << ',' << num(r3->p, 4) << ',' << num(r2->p, 4) << ','
              << num(r3->distance_m) << ',' << num(r2->distance_m) << ',' << num(r3->mean_cp) << ','
              << num(r2->mean_cp) << ',' << num(r3->mean_error_m) << ',' << num(r2->mean_error_m)
              << ',' << num(r3->height_m, 1) << ',' << num(r2->height_m, 1) << ',' << changes
              << '\n';
  }

  void smoothing_row(const RequestResult& res, const HeightRoute& r) {
    const auto& sm = *r.smoothed;
    smoothing << csv::field(res.request.id) << ',' << to_string(r.planner) << ','
              << num(r.height_m, 1) << ',' << sm.before.turns << ',' << sm.after.turns << ','
              << num(sm.before.total_turn_deg, 1) << ',' << num(sm.after.total_turn_deg, 1) << ','
              << num(sm.before.max_turn_deg, 1) << ',' << num(sm.after.max_turn_deg, 1) << ','
              << num(sm.before.length_m) << ',' << num(sm.after.length_m) << ','
              << num(sm.cost_before) << ',' << num(sm.cost_after) << ',' << num(r.mean_cp) << ','
              << num(r.smoothed_mean_cp) << ',' << num(r.mean_error_m) << ','
              << num(r.smoothed_mean_error_m) << '\n';
  }

  // The chosen route as a 3D LineString: climb at the start, the cruise (cell centres, the
  // smoothed points, or the 3D route's nodes at their layers' heights), descent.
  void feature(const RequestResult& res, const HeightRoute& r, const SlotLayers& L,
               const geo::CoordinateTransform& to_wgs, const Endpoints& e) {
    nlohmann::ordered_json coords = nlohmann::ordered_json::array();
    const auto lonlat = [&](double x, double y, double h) {
      const geo::XY p = to_wgs.apply({x, y});
      coords.push_back({std::round(p.x * 1e7) / 1e7, std::round(p.y * 1e7) / 1e7, h});
    };
    lonlat(e.start_x, e.start_y, 0);
    if (r.smoothed) {  // points in cell units: x from the west edge, y from the north edge
      for (const auto& p : r.smoothed->points)
        lonlat(L.left + p.x * L.pixel, L.top - p.y * L.pixel, r.height_m);
    } else {
      for (std::size_t k = 0; k < r.path.size(); ++k) {
        const auto& c = r.path[k];
        const double h = r.path_layers.empty()
                             ? r.height_m
                             : L.layers[static_cast<std::size_t>(r.path_layers[k])].height_m;
        lonlat(L.left + (c.x + 0.5) * L.pixel, L.top - (c.y + 0.5) * L.pixel, h);
      }
    }
    lonlat(e.dest_x, e.dest_y, 0);
    features.push_back({{"type", "Feature"},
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
                          {"smoothed", r.smoothed.has_value()}}}});
    if (r.smoothed) {
      auto& props = features.back()["properties"];
      props["turns_grid"] = r.smoothed->before.turns;
      props["turns"] = r.smoothed->after.turns;
      props["max_turn_deg_grid"] = r.smoothed->before.max_turn_deg;
      props["max_turn_deg"] = r.smoothed->after.max_turn_deg;
      props["horizontal_smoothed_m"] = r.smoothed->after.length_m;
      props["cost_grid"] = r.smoothed->cost_before;
      props["cost_smoothed"] = r.smoothed->cost_after;
    }
  }
};

PlanWriter::PlanWriter() : impl_(std::make_unique<Impl>()) {
  impl_->metrics << "id,planner,height_m,status,distance_m,horizontal_m,mean_error_m,max_error_m,"
                    "mean_cp,p_h,chosen,expanded,reason\n";
  impl_->smoothing << "id,planner,height_m,turns_grid,turns_smooth,total_turn_deg_grid,"
                      "total_turn_deg_smooth,max_turn_deg_grid,max_turn_deg_smooth,"
                      "horizontal_grid_m,horizontal_smooth_m,cost_grid,cost_smooth,mean_cp_grid,"
                      "mean_cp_smooth,mean_error_grid_m,mean_error_smooth_m\n";
  impl_->compare3d << "id,cost_3d,cost_2d,p_h_3d,p_h_2d,distance_3d_m,distance_2d_m,mean_cp_3d,"
                      "mean_cp_2d,mean_error_3d_m,mean_error_2d_m,max_height_3d_m,height_2d_m,"
                      "layer_changes_3d\n";
  impl_->departures << "id,window,slot,departure_utc,status,planner,height_m,p_h,distance_m,"
                       "mean_cp,chosen\n";
}

PlanWriter::~PlanWriter() = default;

void PlanWriter::add_result(const RequestResult& res, const SlotLayers* layers,
                            const geo::CoordinateTransform* to_wgs, const Endpoints& ends) {
  impl_->compare3d_row(res);
  impl_->metrics_rows(res);
  if (!layers || !to_wgs) return;
  for (const auto& r : res.routes) {
    if (!r.chosen) continue;
    if (r.smoothed) impl_->smoothing_row(res, r);
    impl_->feature(res, r, *layers, *to_wgs, ends);
  }
}

void PlanWriter::add_departure(const Request& c, const RequestResult& res,
                               const std::string& slot_id, bool chosen) {
  impl_->any_departure = true;
  const HeightRoute* best = nullptr;  // the proposed planner's choice, else the first planner's
  for (const auto& r : res.routes)
    if (r.chosen && (!best || r.planner == PlannerKind::Proposed)) best = &r;
  impl_->departures << csv::field(c.id) << ',' << c.departure_window << ',' << slot_id << ','
                    << c.departure_utc << ',' << res.status << ','
                    << (best ? to_string(best->planner) : "") << ','
                    << (best ? num(best->height_m, 1) : "") << ',' << (best ? num(best->p, 4) : "")
                    << ',' << (best ? num(best->distance_m) : "") << ','
                    << (best ? num(best->mean_cp) : "") << ',' << (chosen ? 1 : 0) << '\n';
}

void PlanWriter::write(const std::string& dir, bool smoothing, bool compare3d) const {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const nlohmann::ordered_json fc = {{"type", "FeatureCollection"}, {"features", impl_->features}};
  store::write_file_durably((fs::path(dir) / "routes.geojson").string(), fc.dump() + "\n");
  store::write_file_durably((fs::path(dir) / "metrics.csv").string(), impl_->metrics.str());
  if (smoothing)
    store::write_file_durably((fs::path(dir) / "smoothing.csv").string(), impl_->smoothing.str());
  if (compare3d)
    store::write_file_durably((fs::path(dir) / "compare3d.csv").string(), impl_->compare3d.str());
  if (impl_->any_departure) {
    store::write_file_durably((fs::path(dir) / "departures.csv").string(), impl_->departures.str());
  }
}

}  // namespace canyon::planner
