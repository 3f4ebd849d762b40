#include "canyon/city/snap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace canyon::city {
namespace {

bool standing_at(const Building& b, double z) {
  return b.base_m <= z && z < b.top_m;
}

// Nearest point of segment a-b to p, and the edge's outward normal (right of a->b for the
// normalised orientation: outer counter-clockwise, holes clockwise).
struct Near {
  double x, y, d, nx, ny;
};
Near nearest_on(const Point2& a, const Point2& b, double px, double py) {
  const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
  const double t = len2 > 0 ? std::clamp(((px - a.x) * ex + (py - a.y) * ey) / len2, 0.0, 1.0) : 0;
  const double qx = a.x + t * ex, qy = a.y + t * ey, len = std::sqrt(len2);
  return {qx, qy, std::hypot(px - qx, py - qy), len > 0 ? ey / len : 0, len > 0 ? -ex / len : 0};
}

template <class F>
void for_each_edge(const Footprint& f, F&& fn) {
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) fn(r[i], r[(i + 1) % r.size()]);
  };
  ring(f.outer);
  for (const auto& h : f.holes) ring(h);
}

}  // namespace

SnapResult snap_outside(const CityModel& model, double x, double y, double z, double snap_m,
                        double clearance_m) {
  SnapResult out;
  out.x = x;
  out.y = y;
  const Building* inside = nullptr;
  for (const auto& b : model.buildings) {
    if (standing_at(b, z) && footprint_contains(b.footprint, x, y)) {
      inside = &b;
      break;
    }
  }
  if (!inside) return out;
  out.was_inside = true;
  out.building = inside->id;
  double depth = std::numeric_limits<double>::infinity();
  for_each_edge(inside->footprint, [&](const Point2& a, const Point2& b) {
    depth = std::min(depth, nearest_on(a, b, x, y).d);
  });
  out.depth_m = depth;
  if (depth > snap_m) return out;
  // Candidates: the nearest point of every wall within reach, pushed out by the clearance; the
  // nearest one outside every footprint standing at z wins (between two close buildings the
  // first wall's candidate may lie in the other one).
  // Outside every footprint standing at z, and the clearance away from all their walls (a
  // corner's candidate may come close to the other edge; a gap narrower than twice the
  // clearance has no room).
  const auto free_at = [&](double px, double py) {
    for (const auto& b : model.buildings) {
      if (!standing_at(b, z)) continue;
      if (footprint_contains(b.footprint, px, py)) return false;
      bool clear = true;
      for_each_edge(b.footprint, [&](const Point2& a, const Point2& c) {
        clear = clear && nearest_on(a, c, px, py).d >= clearance_m * (1 - 1e-9);
      });
      if (!clear) return false;
    }
    return true;
  };
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : model.buildings) {
    if (!standing_at(b, z)) continue;
    for_each_edge(b.footprint, [&](const Point2& a, const Point2& c) {
      const Near n = nearest_on(a, c, x, y);
      if (n.d > snap_m) return;
      const double cx = n.x + clearance_m * n.nx, cy = n.y + clearance_m * n.ny;
      const double shift = std::hypot(cx - x, cy - y);
      if (shift < best && free_at(cx, cy)) best = shift, out.x = cx, out.y = cy;
    });
  }
  if (std::isfinite(best)) {
    out.moved = true;
    out.shift_m = best;
  }
  return out;
}

}  // namespace canyon::city
