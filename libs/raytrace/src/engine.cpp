#include "canyon/raytrace/engine.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace canyon::raytrace {

namespace detail {

void* allocate_pair_block(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= 2 * kHuge) {
    if (posix_memalign(&p, kHuge, bytes) != 0) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: failure changes nothing
#endif
    return p;
  }
  p = std::malloc(bytes > 0 ? bytes : 1);
  if (!p) throw std::bad_alloc();
  return p;
}

void free_pair_block(void* p) noexcept {
  std::free(p);
}

}  // namespace detail

double GridLayer::top_z() const {
  if (!heights || heights->empty()) return z;
  return *std::max_element(heights->begin(), heights->end());
}

bool GridLayer::operator==(const GridLayer& o) const {
  if (x0 != o.x0 || y0 != o.y0 || spacing != o.spacing || nx != o.nx || ny != o.ny || z != o.z)
    return false;
  if (!heights || !o.heights) return !heights && !o.heights;
  return heights == o.heights || *heights == *o.heights;
}

GridLayer with_heights(GridLayer grid, std::vector<double> heights) {
  if (heights.size() != grid.size())
    throw std::invalid_argument("with_heights: " + std::to_string(heights.size()) +
                                " heights for a layer of " + std::to_string(grid.size()) +
                                " cells");
  if (!heights.empty()) grid.z = *std::min_element(heights.begin(), heights.end());
  grid.heights = std::make_shared<const std::vector<double>>(std::move(heights));
  return grid;
}

void GridResult::resize(std::size_t n_cells, std::size_t n_satellites, bool keep_inside) {
  cells = n_cells;
  satellites = n_satellites;
  const std::size_t n = cells * satellites;
  cls.resize(n);
  extra_path_m.resize(n);
  wall.resize(n);
  if (keep_inside && inside.size() == cells) return;
  inside.assign(cells, 0);
  inside_of = {};
}

void GridResult::reset(std::size_t n_cells, std::size_t n_satellites) {
  resize(n_cells, n_satellites);
  std::fill(cls.begin(), cls.end(), SignalClass::BLOCKED);
  std::fill(extra_path_m.begin(), extra_path_m.end(), std::numeric_limits<float>::quiet_NaN());
  std::fill(wall.begin(), wall.end(), -1);
}

void Engine::trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites,
                        GridResult& out) const {
  out.reset(grid.size(), satellites.size());
  const long total = static_cast<long>(out.cells);
#pragma omp parallel for schedule(dynamic, 64)
  for (long c = 0; c < total; ++c) {
    const int i = static_cast<int>(c % grid.nx), j = static_cast<int>(c / grid.nx);
    const Vec3 r = grid.cell(i, j);
    for (std::size_t s = 0; s < satellites.size(); ++s) {
      const TraceResult t = trace(r, satellites[s]);
      const std::size_t k = out.at(s, static_cast<std::size_t>(c));
      if (t.receiver_inside) {
        out.inside[static_cast<std::size_t>(c)] = 1;
        break;
      }
      out.cls[k] = t.cls;
      if (t.reflection) {
        out.extra_path_m[k] = static_cast<float>(t.reflection->extra_path_m);
        out.wall[k] = t.reflection->wall;
      }
    }
  }
}

}  // namespace canyon::raytrace
