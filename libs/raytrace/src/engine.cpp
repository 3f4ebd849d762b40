#include "canyon/raytrace/engine.hpp"

#include <cmath>
#include <limits>

namespace canyon::raytrace {

GridResult GridResult::allocate(std::size_t cells, std::size_t satellites) {
  GridResult out;
  out.cells = cells;
  out.satellites = satellites;
  const std::size_t n = cells * satellites;
  out.cls.assign(n, SignalClass::BLOCKED);
  out.extra_path_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  out.wall.assign(n, -1);
  out.inside.assign(cells, 0);
  return out;
}

GridResult Engine::trace_grid(const GridLayer& grid, const std::vector<Vec3>& satellites) const {
  GridResult out = GridResult::allocate(grid.size(), satellites.size());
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
  return out;
}

}  // namespace canyon::raytrace
