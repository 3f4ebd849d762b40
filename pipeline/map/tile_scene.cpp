#include "tile_scene.hpp"

#include <algorithm>

#include "canyon/core/digest.hpp"

namespace canyon::map {

namespace {
// Calls `take(building)` for each building within the halo and returns their digest.
template <class F>
std::string select(const city::CityModel& model, const store::TileDef& tile, double halo_m,
                   F&& take) {
  const double x0 = tile.x_min - halo_m, x1 = tile.x_max + halo_m;
  const double y0 = tile.y_min - halo_m, y1 = tile.y_max + halo_m;
  Sha256 d;
  d.update_double(model.ground_elevation_m);
  for (const city::Building& b : model.buildings) {
    double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
    for (const auto& p : b.footprint.outer) {
      bx0 = std::min(bx0, p.x), by0 = std::min(by0, p.y);
      bx1 = std::max(bx1, p.x), by1 = std::max(by1, p.y);
    }
    if (bx1 < x0 || bx0 > x1 || by1 < y0 || by0 > y1) continue;
    take(b);
    d.update_field(b.id).update_double(b.base_m).update_double(b.top_m);
    d.update_int(b.raised ? 1 : 0);
    const auto ring = [&](const city::Ring& r) {
      d.update_int(static_cast<long long>(r.size()));
      for (const auto& p : r) d.update_double(p.x).update_double(p.y);
    };
    ring(b.footprint.outer);
    d.update_int(static_cast<long long>(b.footprint.holes.size()));
    for (const auto& h : b.footprint.holes) ring(h);
  }
  return d.hex();
}
}  // namespace

std::string tile_buildings_digest(const city::CityModel& model, const store::TileDef& tile,
                                  double halo_m) {
  return select(model, tile, halo_m, [](const city::Building&) {});
}

TileScene::TileScene(const city::CityModel& model, const store::TileDef& tile, double halo_m,
                     const raytrace::TerrainOcclusion& occlusion) {
  subset_.crs = model.crs;
  subset_.terrain = model.terrain;
  subset_.solids = model.solids;
  subset_.ground_elevation_m = model.ground_elevation_m;
  select(model, tile, halo_m, [this](const city::Building& b) { subset_.buildings.push_back(b); });
  raytrace::SceneOptions options;
  options.terrain = occlusion;
  scene_ = std::make_unique<raytrace::Scene>(subset_, options);
  engine_ = raytrace::make_fast_engine(*scene_);
}

}  // namespace canyon::map
