#pragma once
// How a map job splits into work units (tile x slot x height). Everything here is a pure
// function of the job: two runs of the same job, or the shards of one run, agree on the units
// and their order (the tile store names their files).

#include <string>
#include <vector>

#include "canyon/raytrace/engine.hpp"
#include "canyon/store/store_types.hpp"
#include "job_file.hpp"

namespace canyon::map {

struct Tile {
  int tx = 0, ty = 0;
  long col0 = 0, row0 = 0;  // first cell (column from west, row from south) of the tile
  int nx = 0, ny = 0;       // cells (edge tiles are cropped to the area)
};

struct Slot {
  std::string id;  // UTC start, e.g. 20260427T140000Z
  geo::GpsTime start, end;
  std::vector<geo::GpsTime> epochs;
};

struct Height {
  double agl_m = 0;
  std::string label;  // e.g. h010m, h002.50m
};

struct UnitRef {
  int slot = 0, height = 0, tile = 0;  // indices into the layout's vectors
};

class MapLayout {
 public:
  explicit MapLayout(const job::Job& job);

  const job::WorkingArea& area() const { return area_; }
  double resolution() const { return resolution_; }
  const std::vector<Tile>& tiles() const { return tiles_; }
  const std::vector<Slot>& slots() const { return slots_; }
  const std::vector<Height>& heights() const { return heights_; }
  // Every unit, slot-major (a slot finishes before the next starts), then tile, then height.
  const std::vector<UnitRef>& units() const { return units_; }

  // Receivers of a tile at scene elevation z: cell centres.
  raytrace::GridLayer layer(const Tile& t, double z) const;
  store::GridDefinition grid_definition() const;
  std::vector<store::TileDef> tile_defs() const;
  store::UnitKey key(const UnitRef& u) const;

 private:
  job::WorkingArea area_;
  store::GridDefinition grid_;
  double resolution_ = 1;
  int tile_size_ = 256;
  std::vector<Tile> tiles_;
  std::vector<Slot> slots_;
  std::vector<Height> heights_;
  std::vector<UnitRef> units_;
};

std::string slot_id(geo::GpsTime start);

}  // namespace canyon::map
