#include "canyon/raytrace/scene.hpp"

#include <algorithm>
#include <cmath>

#include "geometry2d.hpp"

namespace canyon::raytrace {

const char* to_string(SignalClass c) {
  switch (c) {
    case SignalClass::LOS:
      return "LOS";
    case SignalClass::MULTIPATH:
      return "MULTIPATH";
    case SignalClass::NLOS:
      return "NLOS";
    case SignalClass::BLOCKED:
      return "BLOCKED";
  }
  return "?";
}

Scene::Scene(const city::CityModel& model, double index_cell_m)
    : model_(&model), cell_(index_cell_m) {
  for (std::size_t i = 0; i < model.buildings.size(); ++i) {
    const auto& b = model.buildings[i];
    Prism p;
    p.building = static_cast<int>(i);
    p.base = b.base_m;
    p.top = b.top_m;
    auto add_ring = [&](const city::Ring& r) {
      std::vector<Vec2> ring;
      for (const auto& v : r) ring.emplace_back(v.x, v.y);
      p.rings.push_back(std::move(ring));
    };
    add_ring(b.footprint.outer);
    for (const auto& h : b.footprint.holes) add_ring(h);
    p.min = p.max = p.rings[0][0];
    for (const auto& v : p.rings[0]) {
      p.min = p.min.cwiseMin(v);
      p.max = p.max.cwiseMax(v);
    }
    const int prism_index = static_cast<int>(prisms_.size());
    int edge = 0;
    for (const auto& ring : p.rings) {
      for (std::size_t k = 0; k < ring.size(); ++k, ++edge) {
        Wall w;
        w.prism = prism_index;
        w.edge = edge;
        w.a = ring[k];
        w.b = ring[(k + 1) % ring.size()];
        const Vec2 t = w.b - w.a;
        const double len = t.norm();
        if (len < 1e-6) continue;
        // Outer rings are CCW and holes CW, so the solid is on the left of every edge.
        w.normal = Vec2(t.y(), -t.x()) / len;
        w.base = p.base;
        w.top = p.top;
        walls_.push_back(w);
      }
    }
    max_top_ = std::max(max_top_, p.top);
    prisms_.push_back(std::move(p));
  }
  if (prisms_.empty()) return;
  Vec2 lo = prisms_[0].min, hi = prisms_[0].max;
  for (const auto& p : prisms_) {
    lo = lo.cwiseMin(p.min);
    hi = hi.cwiseMax(p.max);
  }
  grid_min_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_)) + 1);
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  cell_max_top_.assign(cells_.size(), -1e300);
  for (std::size_t i = 0; i < prisms_.size(); ++i) {
    const auto& p = prisms_[i];
    const int x0 = static_cast<int>((p.min.x() - lo.x()) / cell_);
    const int x1 = static_cast<int>((p.max.x() - lo.x()) / cell_);
    const int y0 = static_cast<int>((p.min.y() - lo.y()) / cell_);
    const int y1 = static_cast<int>((p.max.y() - lo.y()) / cell_);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
        cells_[c].push_back(static_cast<int>(i));
        cell_max_top_[c] = std::max(cell_max_top_[c], p.top);
      }
    }
  }
}

bool point_in_footprint(const Prism& prism, const Vec2& p) {
  if (p.x() < prism.min.x() || p.x() > prism.max.x() || p.y() < prism.min.y() ||
      p.y() > prism.max.y()) {
    return false;
  }
  return detail::point_in_rings(prism.rings, p);
}

bool segment_hits_prism(const Prism& prism, const Vec3& p, const Vec3& q) {
  // Part of the segment inside the prism's height slab [base, top].
  double t0 = 0, t1 = 1;
  const double dz = q.z() - p.z();
  if (dz == 0) {
    if (p.z() < prism.base || p.z() > prism.top) return false;
  } else {
    double ta = (prism.base - p.z()) / dz, tb = (prism.top - p.z()) / dz;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Vec2 a = (p + t0 * (q - p)).head<2>();
  const Vec2 b = (p + t1 * (q - p)).head<2>();
  if (std::max(a.x(), b.x()) < prism.min.x() || std::min(a.x(), b.x()) > prism.max.x() ||
      std::max(a.y(), b.y()) < prism.min.y() || std::min(a.y(), b.y()) > prism.max.y()) {
    return false;
  }
  // The segment itself (not only its bounding box) must meet the footprint's box: a diagonal
  // segment often passes beside a box its bounding box overlaps. Liang-Barsky clipping against
  // the box widened by 1e-6 m, so rounding can only keep a segment, never drop a touching one.
  {
    constexpr double kWiden = 1e-6;
    double u0 = 0, u1 = 1;
    const double d[2] = {b.x() - a.x(), b.y() - a.y()};
    const double o[2] = {a.x(), a.y()};
    const double lo[2] = {prism.min.x() - kWiden, prism.min.y() - kWiden};
    const double hi[2] = {prism.max.x() + kWiden, prism.max.y() + kWiden};
    for (int k = 0; k < 2; ++k) {
      if (d[k] == 0) {
        if (o[k] < lo[k] || o[k] > hi[k]) return false;
        continue;
      }
      double ua = (lo[k] - o[k]) / d[k], ub = (hi[k] - o[k]) / d[k];
      if (ua > ub) std::swap(ua, ub);
      u0 = std::max(u0, ua);
      u1 = std::min(u1, ub);
      if (u0 > u1 + 1e-12) return false;
    }
  }
  return detail::segment_touches_polygon(prism.rings, a, b);
}

int Scene::prism_containing(const Vec3& p) const {
  if (prisms_.empty()) return -1;
  const int x = static_cast<int>(std::floor((p.x() - grid_min_.x()) / cell_));
  const int y = static_cast<int>(std::floor((p.y() - grid_min_.y()) / cell_));
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return -1;
  for (int i : cells_[static_cast<std::size_t>(y) * nx_ + x]) {
    const Prism& pr = prisms_[static_cast<std::size_t>(i)];
    if (p.z() >= pr.base && p.z() <= pr.top && point_in_footprint(pr, p.head<2>())) return i;
  }
  return -1;
}

int Scene::segment_blocked(const Vec3& p, const Vec3& q) const {
  int no_hint = -1;
  return segment_blocked(p, q, no_hint);
}

int Scene::segment_blocked(const Vec3& p, const Vec3& q, int& hint) const {
  if (prisms_.empty()) return -1;
  // Only the part of the segment below the tallest roof can hit anything.
  Vec3 a = p, b = q;
  const double dz = q.z() - p.z();
  if (dz != 0) {
    const double t_top = (max_top_ - p.z()) / dz;
    if (dz > 0) {
      if (t_top <= 0) return -1;
      if (t_top < 1) b = p + t_top * (q - p);
    } else {
      if (t_top >= 1) return -1;
      if (t_top > 0) a = p + t_top * (q - p);
    }
  } else if (p.z() > max_top_) {
    return -1;
  }
  // The hinted prism gets the same exact test on the same clipped segment the traversal would
  // give it: if it is hit, the traversal would have found a blocker too.
  if (hint >= 0 && static_cast<std::size_t>(hint) < prisms_.size() &&
      segment_hits_prism(prisms_[static_cast<std::size_t>(hint)], a, b)) {
    return hint;
  }
  // Amanatides-Woo traversal of the index cells under the 2D projection of a->b.
  thread_local std::vector<unsigned> stamp;
  thread_local unsigned generation = 0;
  thread_local const Scene* owner = nullptr;
  if (owner != this || stamp.size() != prisms_.size()) {
    stamp.assign(prisms_.size(), 0);
    owner = this;
    generation = 0;
  }
  if (++generation == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    generation = 1;
  }
  const double ox = (a.x() - grid_min_.x()) / cell_, oy = (a.y() - grid_min_.y()) / cell_;
  const double ex = (b.x() - grid_min_.x()) / cell_, ey = (b.y() - grid_min_.y()) / cell_;
  const double dx = ex - ox, dy = ey - oy;
  int cx = static_cast<int>(std::floor(ox)), cy = static_cast<int>(std::floor(oy));
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double t_dx = dx != 0 ? std::abs(1.0 / dx) : 1e300;
  const double t_dy = dy != 0 ? std::abs(1.0 / dy) : 1e300;
  double t_mx = dx != 0 ? ((dx > 0 ? (cx + 1 - ox) : (ox - cx)) * t_dx) : 1e300;
  double t_my = dy != 0 ? ((dy > 0 ? (cy + 1 - oy) : (oy - cy)) * t_dy) : 1e300;
  double t_enter = 0;
  for (int guard = 0; guard < 1 << 20; ++guard) {
    const double t_exit = std::min({t_mx, t_my, 1.0});
    if (cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_) {
      const std::size_t cell = static_cast<std::size_t>(cy) * nx_ + cx;
      // The segment's lowest point within this cell is at its entry or exit: if that is above
      // every roof registered in the cell, none of its prisms can be hit here.
      const double z_enter = a.z() + t_enter * (b.z() - a.z());
      const double z_exit = a.z() + t_exit * (b.z() - a.z());
      if (std::min(z_enter, z_exit) <= cell_max_top_[cell]) {
        for (int i : cells_[cell]) {
          if (stamp[static_cast<std::size_t>(i)] == generation) continue;
          stamp[static_cast<std::size_t>(i)] = generation;
          if (segment_hits_prism(prisms_[static_cast<std::size_t>(i)], a, b)) {
            hint = i;
            return i;
          }
        }
      }
    } else if ((cx < 0 && step_x < 0) || (cy < 0 && step_y < 0) || (cx >= nx_ && step_x > 0) ||
               (cy >= ny_ && step_y > 0)) {
      return -1;  // left the grid for good
    }
    if (t_mx > 1.0 && t_my > 1.0) break;
    t_enter = t_exit;
    if (t_mx < t_my) {
      cx += step_x;
      t_mx += t_dx;
    } else {
      cy += step_y;
      t_my += t_dy;
    }
  }
  return -1;
}

}  // namespace canyon::raytrace
