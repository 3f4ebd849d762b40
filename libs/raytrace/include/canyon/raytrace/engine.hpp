#pragma once
// Ray-tracing engines: for a receiver R and a satellite S (both in the scene frame, S at its real
// finite distance), is the direct path visible, and what is the shortest valid single-bounce
// specular reflection off a vertical wall (image method)?
//
// A reflection off wall w is valid when: R and S are both on the outer side of w; the point P
// where the segment R -> S' (S mirrored in w's plane) meets the plane lies inside the wall face
// (between its corners, between base and top); and neither leg R -> P nor P -> S is obstructed
// by any building (including w's own) apart from touching w at P. Prisms are closed: a segment
// touching a roof edge or a wall counts as blocked.

#include <cstdint>
#include <memory>
#include <vector>

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

// A horizontal grid of receivers: cell (i, j) is at (x0 + i*spacing, y0 + j*spacing, z).
struct GridLayer {
  double x0 = 0, y0 = 0, spacing = 1;
  int nx = 0, ny = 0;
  double z = 0;
  Vec3 cell(int i, int j) const { return {x0 + i * spacing, y0 + j * spacing, z}; }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

// Results of a grid evaluation, indexed [satellite * grid.size() + j * nx + i].
struct GridResult {
  std::vector<SignalClass> cls;
  std::vector<float> extra_path_m;   // NaN without a reflection
  std::vector<std::int32_t> wall;    // -1 without a reflection
  std::vector<std::uint8_t> inside;  // per cell (not per satellite): receiver in a building
  std::size_t cells = 0, satellites = 0;
  std::size_t at(std::size_t sat, std::size_t cell) const { return sat * cells + cell; }

  // Sized for `cells` x `satellites`, every pair BLOCKED with no reflection, nothing inside.
  static GridResult allocate(std::size_t cells, std::size_t satellites);
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual const char* name() const = 0;
  virtual TraceResult trace(const Vec3& receiver, const Vec3& satellite) const = 0;
  // Every cell of `grid` against every satellite, in parallel (OpenMP, all cores).
  virtual GridResult trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites) const;
};

// Fast engine for whole grids: exact 2.5D segment tests through a uniform grid index, reflection
// candidates pruned per tile of cells.
std::unique_ptr<Engine> make_fast_engine(const Scene& scene);
// Reference engine: CGAL AABB tree over the triangulated LoD1 mesh, exact predicates, CGAL
// constructions for mirror points and face intersections, every wall within reach checked.
std::unique_ptr<Engine> make_reference_engine(const Scene& scene);

}  // namespace canyon::raytrace
