#pragma once
// Terrain as an occluder (hills block low satellites and reflections). Both engines need only
// the ground that can rise above the line of sight of some receiver, which on gentle city
// ground is none of it: a ground point of elevation T at horizontal distance d from a receiver
// of elevation >= g + h0 (g: the ground there) blocks a satellite above the mask only if
// T > g + h0 + d tan(mask). The lowest such cone over all receivers, L(x, y) = min over
// receivers of (g + d tan(mask)), is computed once on a grid of blocks by a two-pass chamfer
// propagation made conservative (never above the exact value, see terrain_occluders.cpp); a
// piece of terrain is kept when it rises above L + h0 anywhere.
//
// The fast engine traces the kept blocks as non-reflecting prisms whose roof is the lowest
// ground of the block less 5 cm (so no receiver above the ground is ever inside one): it sees
// the terrain up to the relief within a block too low (slope x block diagonal). The reference
// engine traces the terrain grid itself as triangles (two per grid cell through its nodes).

#include <array>
#include <optional>
#include <vector>

#include "canyon/city/terrain.hpp"

namespace canyon::raytrace {

struct TerrainOcclusion {
  // The receivers' region [x0, y0, x1, y1] (model CRS); none: no terrain occluders at all.
  std::optional<std::array<double, 4>> receivers;
  double receiver_agl_m = 0;  // every receiver is at least this high above its ground
  double mask_deg = 0;        // satellites below this elevation are not asked about
  double block_m = 2;         // fast-engine prism size (rounded to whole terrain grid cells)
};

// The lowest receiver cone on the terrain grid's blocks, and the blocks that rise above it.
class TerrainOccluders {
 public:
  TerrainOccluders() = default;
  TerrainOccluders(const city::Terrain& terrain, const TerrainOcclusion& options);

  bool empty() const { return k_ == 0; }
  const city::Terrain* terrain() const { return terrain_; }
  int cells_per_block() const { return k_; }
  // Whether ground rising to `z` anywhere in terrain grid cell (i, j) may block a satellite
  // above the mask for some receiver.
  bool may_block(int i, int j, double z) const;

  struct Block {
    double x0, y0, x1, y1;  // model CRS
    double top;             // the block's lowest ground - 5 cm
  };
  const std::vector<Block>& blocks() const { return blocks_; }
  double base() const { return base_; }  // bottom of every block: below all the ground

 private:
  const city::Terrain* terrain_ = nullptr;
  int k_ = 0, nbx_ = 0, nby_ = 0;
  std::vector<double> cone_;  // per block: conservative lower bound of L, + h0
  std::vector<Block> blocks_;
  double base_ = 0;
};

}  // namespace canyon::raytrace
