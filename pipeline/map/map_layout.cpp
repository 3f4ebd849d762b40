#include "map_layout.hpp"

#include <cmath>
#include <cstdio>

#include "canyon/store/tile_store.hpp"

namespace canyon::map {

std::string slot_id(geo::GpsTime start) {
  return store::slot_id_from_start(geo::format_iso8601(start));  // the id readers recognise
}

MapLayout::MapLayout(const job::Job& job)
    : area_(job::working_area(job)),
      grid_(job::store_grid(job, area_)),
      resolution_(job.grid.resolution_m),
      tile_size_(job.grid.tile_size_cells) {
  for (long ty = 0; ty < area_.tiles_y; ++ty) {
    for (long tx = 0; tx < area_.tiles_x; ++tx) {
      Tile t;
      t.tx = static_cast<int>(tx);
      t.ty = static_cast<int>(ty);
      t.col0 = tx * tile_size_;
      t.row0 = ty * tile_size_;
      t.nx = static_cast<int>(std::min<long>(tile_size_, area_.cells_x - t.col0));
      t.ny = static_cast<int>(std::min<long>(tile_size_, area_.cells_y - t.row0));
      tiles_.push_back(t);
    }
  }
  for (const auto& s : job.slots()) slots_.push_back({slot_id(s.start), s.start, s.end, s.epochs});
  for (double h : job.grid.heights_m) heights_.push_back({h, store::height_label(h)});
  for (int s = 0; s < static_cast<int>(slots_.size()); ++s)
    for (int t = 0; t < static_cast<int>(tiles_.size()); ++t)
      for (int h = 0; h < static_cast<int>(heights_.size()); ++h) units_.push_back({s, h, t});
}

raytrace::GridLayer MapLayout::layer(const Tile& t, double z) const {
  raytrace::GridLayer g;
  g.spacing = resolution_;
  // Origin + (index + 1/2) * resolution: with a binary-fraction resolution (1, 2, 0.5 m) and an
  // origin on a multiple of it this is exact, so a cell has the same coordinates in every tiling.
  g.x0 = area_.origin_x + (static_cast<double>(t.col0) + 0.5) * resolution_;
  g.y0 = area_.origin_y + (static_cast<double>(t.row0) + 0.5) * resolution_;
  g.nx = t.nx;
  g.ny = t.ny;
  g.z = z;
  return g;
}

store::GridDefinition MapLayout::grid_definition() const {
  return grid_;
}

std::vector<store::TileDef> MapLayout::tile_defs() const {
  std::vector<store::TileDef> out;
  for (const Tile& t : tiles_) {
    const double x0 = area_.origin_x + static_cast<double>(t.col0) * resolution_;
    const double y0 = area_.origin_y + static_cast<double>(t.row0) * resolution_;
    out.push_back(
        {t.tx, t.ty, x0, y0, x0 + t.nx * resolution_, y0 + t.ny * resolution_, t.nx, t.ny});
  }
  return out;
}

store::UnitKey MapLayout::key(const UnitRef& u) const {
  const Tile& t = tiles_[static_cast<std::size_t>(u.tile)];
  return {slots_[static_cast<std::size_t>(u.slot)].id, u.height, t.tx, t.ty};
}

}  // namespace canyon::map
