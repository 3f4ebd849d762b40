#pragma once
// The ray-tracing scene: LoD1 prisms and their vertical walls in a local Cartesian frame
// (x = easting, y = northing, z = elevation; metres; the city model's CRS and vertical datum),
// with a uniform 2D grid index. Immutable after construction: thread-safe.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "canyon/city/city_model.hpp"
#include "canyon/raytrace/terrain_occluders.hpp"

namespace canyon::raytrace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

struct Prism {
  int building = -1;                     // index into CityModel::buildings; -1: terrain
  std::vector<std::vector<Vec2>> rings;  // [0] outer (CCW), then holes (CW)
  double base = 0, top = 0;
  Vec2 min{0, 0}, max{0, 0};  // 2D bounding box
  // One convex ring (no holes), within 1e-9 m: the solid is then the convex hull of its
  // corners, and so is its shadow from a point (shadow rasters fill that hull once instead of
  // the roof and each lit wall; libs/raytrace/src/convex_ring.hpp says how it is decided).
  bool convex = false;
};

// One vertical wall face: edge a->b of a prism ring, between base and top. The outward normal
// points away from the solid (right-hand side of the edge for CCW outer / CW hole rings).
struct Wall {
  int prism = -1;
  int edge = -1;  // index of the edge within the building: outer edges first, then holes'
  Vec2 a{0, 0}, b{0, 0};
  Vec2 normal{0, 0};  // unit, outward
  double base = 0, top = 0;
};

enum class SignalClass : unsigned char { LOS = 0, MULTIPATH = 1, NLOS = 2, BLOCKED = 3 };
const char* to_string(SignalClass c);

struct Reflection {
  int wall = -1;  // index into Scene::walls()
  Vec3 point{0, 0, 0};
  double extra_path_m = 0;  // reflected minus direct geometric length
};

struct TraceResult {
  SignalClass cls = SignalClass::LOS;
  // Prism blocking the direct path (one of them; Scene::prisms()), -1 if visible, kTerrain
  // when the reference engine's terrain triangles block it.
  int blocked_by = -1;
  static constexpr int kTerrain = -2;
  std::optional<Reflection> reflection;  // the shortest valid single-bounce path
  bool receiver_inside = false;          // receiver inside a building: nothing is traced
};

struct SceneOptions {
  double index_cell_m = 16.0;
  // Terrain occluders (terrain_occluders.hpp): none unless the receivers' region is given.
  TerrainOcclusion terrain;
};

class Scene {
 public:
  explicit Scene(const city::CityModel& model, double index_cell_m = 16.0);
  // The buildings' prisms and walls, then the terrain's occluding blocks as prisms without
  // walls (terrain does not reflect here: its reflections are diffuse and weak).
  Scene(const city::CityModel& model, const SceneOptions& options);

  const city::CityModel& model() const { return *model_; }
  // Distinct for every scene constructed in the process (copies share it: same content).
  std::uint64_t id() const { return id_; }
  const std::vector<Prism>& prisms() const { return prisms_; }
  // The buildings' walls (the reflectors).
  const std::vector<Wall>& walls() const { return walls_; }
  // The terrain blocks' walls: they cast shadows but do not reflect.
  const std::vector<Wall>& terrain_walls() const { return terrain_walls_; }
  // A terrain block's wall (one of terrain_walls()): the height up to which the neighbouring
  // block beyond it shares its face (below that the wall is inside the ground), -inf where no
  // block is there; -inf for any other wall.
  double shared_to(const Wall& w) const {
    // (std::less: a total order even for a pointer into another array.)
    const std::less<const Wall*> before;
    if (before(&w, terrain_walls_.data()) ||
        !before(&w, terrain_walls_.data() + terrain_walls_.size()))
      return -std::numeric_limits<double>::infinity();
    return terrain_shared_to_[static_cast<std::size_t>(&w - terrain_walls_.data())];
  }
  double max_top() const { return max_top_; }
  // The terrain that may occlude (empty without terrain or without TerrainOcclusion).
  const TerrainOccluders& terrain() const { return terrain_; }
  // Prisms [0, building_prisms()) are buildings; the rest terrain blocks.
  int building_prisms() const { return building_prisms_; }
  // The walls of prism `p`: a run of walls() for a building, of terrain_walls() for a block.
  std::span<const Wall> walls_of(int p) const {
    const auto k = static_cast<std::size_t>(p);
    if (p < building_prisms_)
      return {walls_.data() + wall_begin_[k], walls_.data() + wall_begin_[k + 1]};
    const std::size_t skip = walls_.size();  // terrain positions follow the buildings' walls
    return {terrain_walls_.data() + (wall_begin_[k] - skip),
            terrain_walls_.data() + (wall_begin_[k + 1] - skip)};
  }

  // Prism containing the point (closed: on a wall or roof counts), or -1.
  int prism_containing(const Vec3& p) const;

  // First prism (any) intersected by the closed segment p->q, or -1. Exact 2.5D test: the part
  // of the segment within each prism's [base, top] slab, projected to 2D, against the footprint.
  int segment_blocked(const Vec3& p, const Vec3& q) const;
  // As above, trying prism `hint` first (if >= 0) and storing the blocker found in it. Segments
  // of neighbouring receivers towards one satellite are mostly blocked by the same building, so
  // one exact test often replaces the traversal. Whether the segment is blocked is the same as
  // without the hint; which blocker is returned may differ.
  int segment_blocked(const Vec3& p, const Vec3& q, int& hint) const;
  // As above, testing only `candidates` (which must include every prism the segment can hit:
  // see prisms_touching) instead of walking the index. Same answer, same exact test.
  int segment_blocked_among(std::span<const int> candidates, const Vec3& p, const Vec3& q,
                            int& hint) const;

  // Appends to `out` (once each) every prism whose height range meets [z_lo, z_hi] and whose
  // bounding box may meet the convex hull of `points` (2D): a superset of the prisms that any
  // segment within that hull and height range can hit. Conservative: boxes are widened by
  // 1e-6 m, so rounding can only add prisms.
  // `floor`, when given: the segments are known to be at least that high over each ground
  // point (a plane, e.g. legs rising from a wall towards a satellite), so prisms lower than it
  // everywhere over their box are left out too.
  struct Floor {
    Vec2 origin{0, 0}, gradient{0, 0};  // height z0 + gradient . (x - origin)
    double z0 = 0;
  };
  void prisms_touching(const std::vector<Vec2>& points, double z_lo, double z_hi,
                       std::vector<int>& out, const std::optional<Floor>& floor = {}) const;

 private:
  const city::CityModel* model_;
  std::uint64_t id_;
  std::vector<Prism> prisms_;
  std::vector<Wall> walls_, terrain_walls_;
  std::vector<double> terrain_shared_to_;  // per terrain wall: shared_to
  std::vector<std::size_t> wall_begin_;    // per prism: its first wall (walls_of), then the end
  double max_top_ = 0;
  TerrainOccluders terrain_;
  int building_prisms_ = 0;
  // Uniform grid over the prisms' extent.
  Vec2 grid_min_{0, 0};
  double cell_ = 16.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<double> cell_max_top_;  // tallest roof among each cell's prisms
  // Each cell's prisms' roofs, beside cells_: a segment's walk skips a prism lower than the
  // segment over the cell without touching the prism (on hilly ground a 16 m cell holds ~64
  // terrain blocks, nearly all below a leg or a direct path).
  std::vector<std::vector<double>> cell_tops_;
};

// Exact test of a closed 2.5D prism against a 3D segment (exposed for tests).
bool segment_hits_prism(const Prism& prism, const Vec3& p, const Vec3& q);
bool point_in_footprint(const Prism& prism, const Vec2& p);  // closed

}  // namespace canyon::raytrace
