#pragma once
// How far from a layer anything can matter to it for one satellite: a point at height h casts
// its shadow, and a wall reflects towards the layer, at a horizontal distance of at most
// (h - z) cot(elevation) from where it stands (a specular bounce off a vertical wall keeps the
// elevation). Prisms and walls farther from the layer's rectangle than that are skipped
// before any projection: same result, and a small layer (a band of a sloping one) no longer
// pays for every wall of the scene.

#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace::detail {

class ShadowReach {
 public:
  ShadowReach(const GridLayer& grid, const Vec3& sat, double max_top)
      : x_lo_(grid.x0),
        x_hi_(grid.x0 + (grid.nx - 1) * grid.spacing),
        y_lo_(grid.y0),
        y_hi_(grid.y0 + (grid.ny - 1) * grid.spacing),
        z_(grid.z) {
    const double cx = 0.5 * (x_lo_ + x_hi_), cy = 0.5 * (y_lo_ + y_hi_);
    const double below = sat.z() - std::max(max_top, z_);
    // cot(elevation) bounded over every point of the scene and every mirror image of the
    // satellite in a wall of it: the horizontal distance widened by kSceneM (a scene is tens of
    // km at most; the widening costs ~5 % of extra reach, never a missed wall).
    if (below > 1e3)
      cot_ = (std::hypot(sat.x() - cx, sat.y() - cy) + kSceneM) / below;
    else
      cot_ = std::numeric_limits<double>::infinity();
  }

  // False when nothing within the box [lo, hi] up to height `top` can reach the layer.
  bool may_reach(const Vec2& lo, const Vec2& hi, double top) const {
    if (!std::isfinite(cot_)) return true;
    const double dx = std::max({0.0, lo.x() - x_hi_, x_lo_ - hi.x()});
    const double dy = std::max({0.0, lo.y() - y_hi_, y_lo_ - hi.y()});
    const double reach = std::max(0.0, top - z_) * cot_ + kMarginM;
    return dx * dx + dy * dy <= reach * reach;
  }
  bool may_reach(const Vec2& a, const Vec2& b, double top, int) const {
    return may_reach(a.cwiseMin(b), a.cwiseMax(b), top);
  }

 private:
  static constexpr double kSceneM = 1e6;
  static constexpr double kMarginM = 1.0;  // cells and rounding: only ever adds
  double x_lo_, x_hi_, y_lo_, y_hi_, z_;
  double cot_;
};

}  // namespace canyon::raytrace::detail
