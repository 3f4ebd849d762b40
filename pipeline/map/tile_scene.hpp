#pragma once
// The buildings a tile's units depend on: every building whose footprint's bounding box comes
// within the halo of the tile: their ray-tracing scene, and their digest (ids, rings, base, top)
// in the unit fingerprints, so a changed building recomputes exactly the tiles it can influence.

#include <memory>
#include <string>

#include "canyon/city/city_model.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene.hpp"
#include "map_layout.hpp"

namespace canyon::map {

// Digest of the buildings within `halo_m` of `tile` (cheap: no scene is built).
std::string tile_buildings_digest(const city::CityModel& model, const store::TileDef& tile,
                                  double halo_m);

class TileScene {
 public:
  // `occlusion`: the terrain that may occlude the tile's receivers (MapInputs).
  TileScene(const city::CityModel& model, const store::TileDef& tile, double halo_m,
            const raytrace::TerrainOcclusion& occlusion = {});

  const city::CityModel& model() const { return subset_; }
  const raytrace::Scene& scene() const { return *scene_; }
  const raytrace::Engine& engine() const { return *engine_; }

 private:
  city::CityModel subset_;
  std::unique_ptr<raytrace::Scene> scene_;
  std::unique_ptr<raytrace::Engine> engine_;
};

}  // namespace canyon::map
