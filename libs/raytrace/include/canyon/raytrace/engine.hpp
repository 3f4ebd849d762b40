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
#include <type_traits>
#include <utility>
#include <vector>

#include "canyon/raytrace/scene.hpp"

namespace canyon::raytrace {

// A grid of receivers: cell (i, j) is at (x0 + i*spacing, y0 + j*spacing) and at height z, or,
// on a layer over sloping ground, at its own height (`heights`, grid order; then z is their
// lowest: with_heights).
struct GridLayer {
  double x0 = 0, y0 = 0, spacing = 1;
  int nx = 0, ny = 0;
  double z = 0;
  std::shared_ptr<const std::vector<double>> heights;  // null: every cell at z
  double height(int i, int j) const {
    return heights ? (*heights)[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
                                static_cast<std::size_t>(i)]
                   : z;
  }
  Vec3 cell(int i, int j) const { return {x0 + i * spacing, y0 + j * spacing, height(i, j)}; }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  // The highest cell (z on a planar layer).
  double top_z() const;
  // Same cells at the same heights (heights compared by value).
  bool operator==(const GridLayer& o) const;
};

// `grid` with every cell at its own height (`heights`, grid order, one per cell, finite); z is
// set to their lowest. Throws std::invalid_argument when the count is wrong.
GridLayer with_heights(GridLayer grid, std::vector<double> heights);

namespace detail {
// Large blocks are 2 MB aligned and advised for transparent huge pages (Linux): one page
// fault per 2 MB instead of per 4 kB when the result is first written.
void* allocate_pair_block(std::size_t bytes);
void free_pair_block(void* p) noexcept;
}  // namespace detail

// An allocator that leaves elements default-initialised (for these element types: not written)
// when a vector is sized: a city layer's result is ~30 M pairs (270 MB) that the fast engine
// writes in full, in parallel, so clearing it first would be a serial pass over all of it.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  T* allocate(std::size_t n) { return static_cast<T*>(detail::allocate_pair_block(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { detail::free_pair_block(p); }
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using PairVector = std::vector<T, DefaultInitAllocator<T>>;

// Results of a grid evaluation, indexed [satellite * grid.size() + j * nx + i].
struct GridResult {
  PairVector<SignalClass> cls;
  PairVector<float> extra_path_m;    // NaN without a reflection
  PairVector<std::int32_t> wall;     // -1 without a reflection
  std::vector<std::uint8_t> inside;  // per cell (not per satellite): receiver in a building
  std::size_t cells = 0, satellites = 0;
  std::size_t at(std::size_t sat, std::size_t cell) const { return sat * cells + cell; }

  // The scene (Scene::id) and layer `inside` holds the answer for, if any: an engine tracing
  // the same layer again (the map stage does, for every epoch of a time slot) keeps it.
  struct InsideOf {
    std::uint64_t scene = 0;
    GridLayer grid;
    bool operator==(const InsideOf&) const = default;
  } inside_of;

  // Sized for `cells` x `satellites`, every pair BLOCKED with no reflection, nothing inside.
  void reset(std::size_t cells, std::size_t satellites);
  // Sized as above, the pairs' values unspecified (for an engine that writes every pair);
  // nothing inside unless `keep_inside` (then `inside` and `inside_of` are left as they are).
  // Keeps the storage it has: a result reused from one call to the next costs no allocation
  // and no first touch of fresh pages.
  void resize(std::size_t cells, std::size_t satellites, bool keep_inside = false);
};

// Work an engine keeps from one trace_grid call to the next while the scene and the satellites
// stay the same: the bands of one sloping layer at one epoch are many calls at different heights
// that share most of their per-satellite work. Opaque; the engine that made it checks that it
// fits (a memo of other satellites is discarded) and the answers never depend on it.
class TraceMemo {
 public:
  virtual ~TraceMemo() = default;
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual const char* name() const = 0;
  virtual TraceResult trace(const Vec3& receiver, const Vec3& satellite) const = 0;
  // Every cell of `grid` against every satellite, in parallel (OpenMP, all cores), into `out`
  // (its storage reused: callers tracing many layers or epochs keep one result).
  virtual void trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites,
                          GridResult& out) const;
  // The same, keeping reusable work in `memo` for the next call (made on first use; the
  // base engine keeps none). Calls sharing a memo must be in ascending order of layer height
  // for the reuse to pay (a lower layer than the memo's work starts that work afresh).
  virtual void trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites,
                          GridResult& out, std::unique_ptr<TraceMemo>& memo) const {
    (void)memo;
    trace_grid(grid, satellites, out);
  }
  GridResult trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites) const {
    GridResult out;
    trace_grid(grid, satellites, out);
    return out;
  }
};

// Fast engine for whole grids: the direct path from each satellite's shadow raster, reflection
// candidates only on each wall's reflection region, exact 2.5D tests of the legs against short
// per-wall prism lists (grid_tracer.hpp).
std::unique_ptr<Engine> make_fast_engine(const Scene& scene);
// Reference engine: CGAL AABB tree over the triangulated LoD1 mesh, exact predicates, CGAL
// constructions for mirror points and face intersections, every wall within reach checked.
std::unique_ptr<Engine> make_reference_engine(const Scene& scene);

}  // namespace canyon::raytrace
