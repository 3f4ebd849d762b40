#include "canyon/city/building.hpp"

namespace canyon::city {

bool ring_contains(const Ring& r, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    if ((r[i].y > y) != (r[j].y > y) &&
        x < (r[j].x - r[i].x) * (y - r[i].y) / (r[j].y - r[i].y) + r[i].x)
      in = !in;
  }
  return in;
}

bool footprint_contains(const Footprint& f, double x, double y) {
  if (!ring_contains(f.outer, x, y)) return false;
  for (const auto& h : f.holes)
    if (ring_contains(h, x, y)) return false;
  return true;
}

}  // namespace canyon::city
