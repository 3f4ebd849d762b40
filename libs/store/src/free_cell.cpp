#include "canyon/store/free_cell.hpp"

#include <cmath>

namespace canyon::store {

bool in_obstacle(const RasterSampler& mask, double x, double y) {
  const auto s = mask.at(x, y);
  return s.status != RasterSampler::Status::Value || (static_cast<int>(s.value) & 1) != 0;
}

std::optional<FreeCell> nearest_free_cell(const RasterSampler& mask, const GridDefinition& g,
                                          double x, double y, double max_m) {
  if (!in_obstacle(mask, x, y)) return FreeCell{x, y, 0.0};
  const double px = g.resolution_m;
  const long ci = static_cast<long>(std::floor((x - g.origin_x) / px));
  const long cj = static_cast<long>(std::floor((y - g.origin_y) / px));
  const long r = static_cast<long>(std::ceil(max_m / px)) + 1;
  std::optional<FreeCell> best;
  for (long dj = -r; dj <= r; ++dj) {
    for (long di = -r; di <= r; ++di) {
      const double cx = g.origin_x + (static_cast<double>(ci + di) + 0.5) * px;
      const double cy = g.origin_y + (static_cast<double>(cj + dj) + 0.5) * px;
      const double d = std::hypot(cx - x, cy - y);
      if (d <= max_m && (!best || d < best->distance_m) && !in_obstacle(mask, cx, cy))
        best = FreeCell{cx, cy, d};
    }
  }
  return best;
}

}  // namespace canyon::store
