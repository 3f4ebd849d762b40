#pragma once
// What the forecast and coherence studies trace: the shared Manhattan model, its scene, a
// scene frame at the extent's centre (the ground datum at the ellipsoid) and one grid layer
// over the whole extent; and a sky as the map stage hands it to the tracer.
#include <memory>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"

namespace canyon::bench {

// Not movable: the scene refers to the model.
struct ManhattanLayer {
  city::CityModel model;
  std::unique_ptr<raytrace::Scene> scene;
  std::unique_ptr<raytrace::SceneFrame> frame;
  raytrace::GridLayer grid;

  ManhattanLayer(const std::string& datasets, double spacing_m, double z_m)
      : model(city::load_city({datasets + "/city/manhattan_ues_osm.geojson"})) {
    scene = std::make_unique<raytrace::Scene>(model);
    const auto e = model.extent();
    frame = std::make_unique<raytrace::SceneFrame>(model.crs, 0.5 * (e.min_x + e.max_x),
                                                   0.5 * (e.min_y + e.max_y), 0);
    grid.spacing = spacing_m;
    grid.x0 = e.min_x;
    grid.y0 = e.min_y;
    grid.nx = static_cast<int>((e.max_x - e.min_x) / spacing_m);
    grid.ny = static_cast<int>((e.max_y - e.min_y) / spacing_m);
    grid.z = z_m;
  }
  ManhattanLayer(const ManhattanLayer&) = delete;
  ManhattanLayer& operator=(const ManhattanLayer&) = delete;
};

// The satellites above `mask_deg` at t from the frame's origin: ids, orbit sources, and where
// the received signal left them, in the scene frame.
struct SceneSky {
  std::vector<std::string> ids;
  std::vector<gnss::OrbitSource> sources;
  std::vector<raytrace::Vec3> positions;
};

inline SceneSky scene_sky(const gnss::NavigationSet& nav, const raytrace::SceneFrame& frame,
                          geo::GpsTime t, double mask_deg) {
  gnss::SkyQuery q;
  q.time = t;
  q.observer = frame.origin_geodetic();
  q.mask_deg = mask_deg;
  q.explain_unavailable = false;
  SceneSky out;
  for (const auto& s : gnss::compute_sky(nav, q).satellites) {
    out.ids.push_back(s.sat.to_string());
    out.sources.push_back(s.source);
    out.positions.push_back(frame.from_ecef(*s.apparent_position));
  }
  return out;
}

}  // namespace canyon::bench
