#include "canyon/raytrace/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "convex_ring.hpp"
#include "geometry2d.hpp"
#include "hot_path.hpp"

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

namespace {
std::atomic<std::uint64_t> next_scene_id{1};
}  // namespace

Scene::Scene(const city::CityModel& model, double index_cell_m)
    : Scene(model, SceneOptions{index_cell_m, {}}) {}

Scene::Scene(const city::CityModel& model, const SceneOptions& options)
    : model_(&model), id_(next_scene_id++), cell_(options.index_cell_m) {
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
    p.convex = p.rings.size() == 1 && detail::is_convex_ring(p.rings[0]);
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
  building_prisms_ = static_cast<int>(prisms_.size());
  if (model.terrain) terrain_ = TerrainOccluders(*model.terrain, options.terrain);
  for (const auto& blk : terrain_.blocks()) {
    Prism p;
    p.rings.push_back(
        {Vec2(blk.x0, blk.y0), Vec2(blk.x1, blk.y0), Vec2(blk.x1, blk.y1), Vec2(blk.x0, blk.y1)});
    p.base = terrain_.base();
    p.top = blk.top;
    p.min = Vec2(blk.x0, blk.y0);
    p.max = Vec2(blk.x1, blk.y1);
    p.convex = true;  // a box
    for (int k = 0; k < 4; ++k) {
      Wall w;
      w.prism = static_cast<int>(prisms_.size());
      w.edge = k;
      w.a = p.rings[0][static_cast<std::size_t>(k)];
      w.b = p.rings[0][static_cast<std::size_t>((k + 1) % 4)];
      const Vec2 t = (w.b - w.a).normalized();
      w.normal = Vec2(t.y(), -t.x());
      w.base = p.base;
      w.top = p.top;
      terrain_walls_.push_back(w);
    }
    max_top_ = std::max(max_top_, p.top);
    prisms_.push_back(std::move(p));
  }
  // Neighbouring blocks share faces: a wall's neighbour is the block whose opposite edge has the
  // same two corners (bit for bit: blocks are cut from one grid; a neighbour missed by rounding
  // only leaves the wall in, as if it were exposed).
  {
    using Corner = std::pair<double, double>;
    struct Edge {
      Corner end;
      double top;
    };
    std::map<Corner, Edge> by_side[4];  // per edge number: start corner -> end corner, top
    for (const auto& blk : terrain_.blocks()) {
      by_side[0][{blk.x0, blk.y0}] = {{blk.x1, blk.y0}, blk.top};  // south: a ring's edge 0
      by_side[1][{blk.x1, blk.y0}] = {{blk.x1, blk.y1}, blk.top};  // east
      by_side[2][{blk.x1, blk.y1}] = {{blk.x0, blk.y1}, blk.top};  // north
      by_side[3][{blk.x0, blk.y1}] = {{blk.x0, blk.y0}, blk.top};  // west
    }
    terrain_shared_to_.assign(terrain_walls_.size(), -std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < terrain_walls_.size(); ++k) {
      const Wall& w = terrain_walls_[k];
      // Edge e runs a -> b; the neighbour's opposite edge (e + 2) runs b -> a.
      const auto& side = by_side[static_cast<std::size_t>((w.edge + 2) % 4)];
      const auto it = side.find({w.b.x(), w.b.y()});
      if (it == side.end() || it->second.end != Corner{w.a.x(), w.a.y()}) continue;
      terrain_shared_to_[k] = it->second.top;
    }
  }
  // Each prism's run of walls, as positions in walls_ followed by terrain_walls_ (both lists
  // are in prism order).
  wall_begin_.assign(prisms_.size() + 1, 0);
  for (const Wall& w : walls_) ++wall_begin_[static_cast<std::size_t>(w.prism) + 1];
  for (const Wall& w : terrain_walls_) ++wall_begin_[static_cast<std::size_t>(w.prism) + 1];
  for (std::size_t k = 0; k < prisms_.size(); ++k) wall_begin_[k + 1] += wall_begin_[k];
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
  cell_tops_.assign(cells_.size(), {});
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
        cell_tops_[c].push_back(p.top);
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

CANYON_HOT bool segment_hits_prism(const Prism& prism, const Vec3& p, const Vec3& q) {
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
  const bool a_in_box = a.x() >= prism.min.x() && a.x() <= prism.max.x() &&
                        a.y() >= prism.min.y() && a.y() <= prism.max.y();
  return detail::segment_touches_polygon(prism.rings, a, b, a_in_box);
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

namespace {

// Prisms already visited by the current query (an index walk registers a prism in every cell
// its box overlaps). One set per thread, reset by bumping a generation.
class Visited {
 public:
  static Visited& fresh(const Scene* scene, std::size_t prisms) {
    thread_local Visited v;
    if (v.owner_ != scene || v.stamp_.size() != prisms) {
      v.stamp_.assign(prisms, 0);
      v.owner_ = scene;
      v.generation_ = 0;
    }
    if (++v.generation_ == 0) {
      std::fill(v.stamp_.begin(), v.stamp_.end(), 0);
      v.generation_ = 1;
    }
    return v;
  }
  // True the first time `i` is seen in this query.
  bool first(int i) {
    unsigned& s = stamp_[static_cast<std::size_t>(i)];
    if (s == generation_) return false;
    s = generation_;
    return true;
  }

 private:
  std::vector<unsigned> stamp_;
  unsigned generation_ = 0;
  const Scene* owner_ = nullptr;
};

// The part a->b of p->q below `max_top` (nothing above it can be hit); false if none.
CANYON_HOT bool clip_below(const Vec3& p, const Vec3& q, double max_top, Vec3& a, Vec3& b) {
  a = p;
  b = q;
  const double dz = q.z() - p.z();
  if (dz != 0) {
    const double t_top = (max_top - p.z()) / dz;
    if (dz > 0) {
      if (t_top <= 0) return false;
      if (t_top < 1) b = p + t_top * (q - p);
    } else {
      if (t_top >= 1) return false;
      if (t_top > 0) a = p + t_top * (q - p);
    }
  } else if (p.z() > max_top) {
    return false;
  }
  return true;
}

// Separating-axis test of boxes against one convex polygon (its box axes are checked by the
// caller's cell walk and again here, then each polygon edge's normal). The polygon's extent on
// each edge normal is found once per query, not once per box: a query over a long sweep tests
// thousands of prisms (the scene index's box test was 15 % of a hilly city's run), and the
// extents are the same numbers either way.
class ConvexAxes {
 public:
  // A single point has no edge, hence no axes: the box test alone decides.
  ConvexAxes(const std::vector<Vec2>& hull, const Vec2& hull_lo, const Vec2& hull_hi)
      : lo_(hull_lo), hi_(hull_hi) {
    const std::size_t n = hull.size();
    for (std::size_t e = 0; n >= 2 && e < (n == 2 ? 1 : n); ++e) {
      const Vec2 d = hull[(e + 1) % n] - hull[e];
      Axis a{Vec2(-d.y(), d.x()), Vec2(std::abs(d.y()), std::abs(d.x())), 1e300, -1e300};
      for (const Vec2& v : hull) {
        const double t = a.axis.dot(v);
        a.h0 = std::min(a.h0, t), a.h1 = std::max(a.h1, t);
      }
      axes_.push_back(a);
    }
  }

  // A box's extent on an axis is its centre's projection plus or minus the half-diagonal's
  // projection on the axis's absolute value: 2 products per axis instead of 4 corners. It
  // differs from the corners' own extremes by rounding only (1e-10 m here), far inside the
  // 1e-6 m that callers widen boxes by, so the list is the same superset.
  CANYON_HOT bool meets(const Vec2& lo, const Vec2& hi) const {
    if (hi.x() < lo_.x() || lo.x() > hi_.x() || hi.y() < lo_.y() || lo.y() > hi_.y()) {
      return false;
    }
    const Vec2 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (const Axis& a : axes_) {
      const double c = a.axis.dot(centre), r = a.magnitude.dot(half);
      if (c + r < a.h0 || c - r > a.h1) return false;
    }
    return true;
  }

 private:
  struct Axis {
    Vec2 axis, magnitude;  // magnitude: |axis| per component
    double h0, h1;         // the polygon's extent along the axis
  };
  Vec2 lo_, hi_;
  std::vector<Axis> axes_;
};

}  // namespace

CANYON_HOT int Scene::segment_blocked_among(std::span<const int> candidates, const Vec3& p,
                                            const Vec3& q, int& hint) const {
  Vec3 a, b;
  if (!clip_below(p, q, max_top_, a, b)) return -1;
  if (hint >= 0 && segment_hits_prism(prisms_[static_cast<std::size_t>(hint)], a, b)) return hint;
  for (int i : candidates) {
    if (i != hint && segment_hits_prism(prisms_[static_cast<std::size_t>(i)], a, b)) {
      hint = i;
      return i;
    }
  }
  return -1;
}

CANYON_HOT void Scene::prisms_touching(const std::vector<Vec2>& points, double z_lo, double z_hi,
                                       std::vector<int>& out,
                                       const std::optional<Floor>& floor) const {
  if (prisms_.empty() || points.empty() || z_lo > max_top_) return;
  constexpr double kWiden = 1e-6;
  const std::vector<Vec2> hull = detail::convex_hull(points);
  Vec2 lo = hull[0], hi = hull[0];
  for (const Vec2& v : hull) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const auto cell_of = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / cell_)), 0, n - 1);
  };
  const int y0 = cell_of(lo.y() - kWiden, grid_min_.y(), ny_);
  const int y1 = cell_of(hi.y() + kWiden, grid_min_.y(), ny_);
  // The floor's lowest point over a box (at the corner its gradient points away from), less
  // 1e-6 m so that rounding can only keep a prism.
  const auto floor_over = [&](const Vec2& b_lo, const Vec2& b_hi) {
    if (!floor) return -1e300;
    const Vec2 c(floor->gradient.x() > 0 ? b_lo.x() : b_hi.x(),
                 floor->gradient.y() > 0 ? b_lo.y() : b_hi.y());
    return floor->z0 + floor->gradient.dot(c - floor->origin) - 1e-6;
  };
  const ConvexAxes axes(hull, lo, hi);
  Visited& visited = Visited::fresh(this, prisms_.size());
  for (int cy = y0; cy <= y1; ++cy) {
    // The hull's x range within this row of index cells: its vertices in the strip and its
    // edges' crossings of the strip's two sides.
    const double s0 = grid_min_.y() + cy * cell_ - kWiden, s1 = s0 + cell_ + 2 * kWiden;
    double x_lo = 1e300, x_hi = -1e300;
    const std::size_t n = hull.size();
    for (std::size_t e = 0; e < n; ++e) {
      const Vec2& u = hull[e];
      const Vec2& v = hull[(e + 1) % n];
      if (u.y() >= s0 && u.y() <= s1) x_lo = std::min(x_lo, u.x()), x_hi = std::max(x_hi, u.x());
      for (double side : {s0, s1}) {
        if ((u.y() - side) * (v.y() - side) < 0) {
          const double x = u.x() + (side - u.y()) * (v.x() - u.x()) / (v.y() - u.y());
          x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
        }
      }
    }
    if (x_lo > x_hi) continue;
    const int x0 = cell_of(x_lo - kWiden, grid_min_.x(), nx_);
    const int x1 = cell_of(x_hi + kWiden, grid_min_.x(), nx_);
    for (int cx = x0; cx <= x1; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
      if (cell_max_top_[c] < z_lo) continue;
      if (floor) {
        // (Prisms are registered in every cell their box overlaps, so a prism whose part in
        // this cell is below the floor may still be taken from another cell.)
        const Vec2 c_lo = grid_min_ + Vec2(cx, cy) * cell_;
        if (cell_max_top_[c] < floor_over(c_lo, c_lo + Vec2(cell_, cell_))) continue;
      }
      for (int i : cells_[c]) {
        if (!visited.first(i)) continue;
        const Prism& pr = prisms_[static_cast<std::size_t>(i)];
        if (pr.top < z_lo || pr.base > z_hi) continue;
        if (pr.top < floor_over(pr.min, pr.max)) continue;
        const Vec2 w(kWiden, kWiden);
        if (!axes.meets(pr.min - w, pr.max + w)) continue;
        out.push_back(i);
      }
    }
  }
}

int Scene::segment_blocked(const Vec3& p, const Vec3& q, int& hint) const {
  if (prisms_.empty()) return -1;
  // Only the part of the segment below the tallest roof can hit anything.
  Vec3 a, b;
  if (!clip_below(p, q, max_top_, a, b)) return -1;
  // The hinted prism gets the same exact test on the same clipped segment the traversal would
  // give it: if it is hit, the traversal would have found a blocker too.
  if (hint >= 0 && static_cast<std::size_t>(hint) < prisms_.size() &&
      segment_hits_prism(prisms_[static_cast<std::size_t>(hint)], a, b)) {
    return hint;
  }
  // Amanatides-Woo traversal of the index cells under the 2D projection of a->b.
  Visited& visited = Visited::fresh(this, prisms_.size());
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
      const double z_low = std::min(z_enter, z_exit);
      if (z_low <= cell_max_top_[cell]) {
        const std::vector<int>& ids = cells_[cell];
        const double* tops = cell_tops_[cell].data();
        // A prism lower than the segment's lowest point here (less a rounding margin far
        // above the traversal's ~1e-12 m) cannot be hit in this cell; it stays unvisited, so
        // another cell the segment crosses lower still tests it.
        const double below = z_low - 1e-9;
        for (std::size_t k = 0; k < ids.size(); ++k) {
          if (tops[k] < below) continue;
          const int i = ids[k];
          if (!visited.first(i)) continue;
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
