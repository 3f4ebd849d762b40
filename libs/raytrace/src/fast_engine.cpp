// Fast engine. Per (receiver, satellite) pair the tests are exact 2.5D geometry (see
// Scene::segment_blocked); the speed comes from pruning: the uniform grid index for occlusion,
// and for reflections a per-tile list of walls whose reflection region can reach the tile, with
// candidates tried in order of increasing extra path so the first valid one ends the search.
#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/raytrace/engine.hpp"

namespace canyon::raytrace {
namespace {

constexpr double kLegShrink = 1e-3;  // legs stop 1 mm short of P so the wall itself is not a hit
constexpr int kTile = 16;            // cells per tile side for candidate pruning

struct Candidate {
  double extra;
  int wall;
  Vec3 point;
};

// Image-method geometry for one wall; false when the wall cannot host the reflection.
bool reflect(const Wall& w, const Vec3& r, const Vec3& s, Candidate& out) {
  const double dr = (r.head<2>() - w.a).dot(w.normal);
  if (dr <= 0) return false;
  const double ds = (s.head<2>() - w.a).dot(w.normal);
  if (ds <= 0) return false;
  Vec3 mirrored = s;
  mirrored.head<2>() -= 2.0 * ds * w.normal;
  const double t = dr / (dr + ds);
  const Vec3 p = r + t * (mirrored - r);
  if (p.z() < w.base || p.z() > w.top) return false;
  const Vec2 edge = w.b - w.a;
  const double u = (p.head<2>() - w.a).dot(edge) / edge.squaredNorm();
  if (u < 0 || u > 1) return false;
  out.extra = (mirrored - r).norm() - (s - r).norm();
  out.point = p;
  return true;
}

class FastEngine final : public Engine {
 public:
  explicit FastEngine(const Scene& scene) : scene_(scene) {}
  const char* name() const override { return "fast"; }

  TraceResult trace(const Vec3& r, const Vec3& s) const override {
    thread_local std::vector<int> all;
    all.resize(scene_.walls().size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    return trace_with(r, s, all);
  }

  GridResult trace_grid(const GridLayer& grid, const std::vector<Vec3>& sats) const override {
    GridResult out;
    out.cells = grid.size();
    out.satellites = sats.size();
    const std::size_t n = out.cells * out.satellites;
    out.cls.assign(n, SignalClass::BLOCKED);
    out.extra_path_m.assign(n, std::numeric_limits<float>::quiet_NaN());
    out.wall.assign(n, -1);
    out.inside.assign(out.cells, 0);
    const int tiles_x = (grid.nx + kTile - 1) / kTile, tiles_y = (grid.ny + kTile - 1) / kTile;
    const long tiles = static_cast<long>(tiles_x) * tiles_y;
#pragma omp parallel for schedule(dynamic, 1)
    for (long t = 0; t < tiles; ++t) {
      const int ti = static_cast<int>(t % tiles_x), tj = static_cast<int>(t / tiles_x);
      const int i0 = ti * kTile, j0 = tj * kTile;
      const int i1 = std::min(grid.nx, i0 + kTile), j1 = std::min(grid.ny, j0 + kTile);
      // Receivers inside buildings first: they trace nothing.
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * grid.nx + i;
          out.inside[c] = scene_.prism_containing(grid.cell(i, j)) >= 0 ? 1 : 0;
        }
      }
      const Vec2 lo(grid.x0 + i0 * grid.spacing, grid.y0 + j0 * grid.spacing);
      const Vec2 hi(grid.x0 + (i1 - 1) * grid.spacing, grid.y0 + (j1 - 1) * grid.spacing);
      std::vector<int> walls;
      for (std::size_t s = 0; s < sats.size(); ++s) {
        tile_candidates(lo, hi, grid.z, sats[s], walls);
        for (int j = j0; j < j1; ++j) {
          for (int i = i0; i < i1; ++i) {
            const std::size_t c = static_cast<std::size_t>(j) * grid.nx + i;
            if (out.inside[c]) continue;
            const TraceResult tr = trace_with(grid.cell(i, j), sats[s], walls);
            const std::size_t k = out.at(s, c);
            out.cls[k] = tr.cls;
            if (tr.reflection) {
              out.extra_path_m[k] = static_cast<float>(tr.reflection->extra_path_m);
              out.wall[k] = tr.reflection->wall;
            }
          }
        }
      }
    }
    return out;
  }

 private:
  // Walls that can reflect satellite `s` to some receiver of the tile [lo, hi] at height z.
  // A reflection point P on wall w seen from R rises along the mirrored direction, so its
  // horizontal distance from R is at most (top - z) / tan(el); the wall's segment must come
  // within that reach of the tile, on the side facing both R and S.
  void tile_candidates(const Vec2& lo, const Vec2& hi, double z, const Vec3& s,
                       std::vector<int>& out) const {
    out.clear();
    const Vec2 centre = 0.5 * (lo + hi);
    const Vec3 d = (s - Vec3(centre.x(), centre.y(), z)).normalized();
    const double horizontal = std::hypot(d.x(), d.y());
    const double tan_el = d.z() / std::max(horizontal, 1e-12);
    const auto& walls = scene_.walls();
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Wall& w = walls[i];
      if (w.top < z) continue;
      if ((s.head<2>() - w.a).dot(w.normal) <= 0) continue;
      const double reach = tan_el > 0 ? (w.top - z) / tan_el + 1.0 : 1e300;
      // Distance from the wall segment's bounding box to the tile's box.
      const double wx0 = std::min(w.a.x(), w.b.x()), wx1 = std::max(w.a.x(), w.b.x());
      const double wy0 = std::min(w.a.y(), w.b.y()), wy1 = std::max(w.a.y(), w.b.y());
      const double gx = std::max({0.0, wx0 - hi.x(), lo.x() - wx1});
      const double gy = std::max({0.0, wy0 - hi.y(), lo.y() - wy1});
      if (gx * gx + gy * gy > reach * reach) continue;
      // Some receiver of the tile must be on the outer side of the wall.
      const double c0 = (Vec2(lo.x(), lo.y()) - w.a).dot(w.normal);
      const double c1 = (Vec2(hi.x(), lo.y()) - w.a).dot(w.normal);
      const double c2 = (Vec2(lo.x(), hi.y()) - w.a).dot(w.normal);
      const double c3 = (Vec2(hi.x(), hi.y()) - w.a).dot(w.normal);
      if (std::max({c0, c1, c2, c3}) <= 0) continue;
      out.push_back(static_cast<int>(i));
    }
  }

  TraceResult trace_with(const Vec3& r, const Vec3& s, const std::vector<int>& walls) const {
    TraceResult out;
    if (scene_.prism_containing(r) >= 0) {
      out.receiver_inside = true;
      out.cls = SignalClass::BLOCKED;
      return out;
    }
    out.blocked_by = scene_.segment_blocked(r, s);
    thread_local std::vector<Candidate> candidates;
    candidates.clear();
    Candidate c;
    for (int wi : walls) {
      if (reflect(scene_.walls()[static_cast<std::size_t>(wi)], r, s, c)) {
        c.wall = wi;
        candidates.push_back(c);
      }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.extra < b.extra; });
    for (const Candidate& cand : candidates) {
      const Vec3 to_p = cand.point - r;
      const double leg1 = to_p.norm();
      const Vec3 leg1_end = r + to_p * ((leg1 - kLegShrink) / leg1);
      if (scene_.segment_blocked(r, leg1_end) >= 0) continue;
      const Vec3 to_s = (s - cand.point).normalized();
      if (scene_.segment_blocked(cand.point + kLegShrink * to_s, s) >= 0) continue;
      out.reflection = Reflection{cand.wall, cand.point, cand.extra};
      break;
    }
    const bool direct = out.blocked_by < 0;
    out.cls = direct ? (out.reflection ? SignalClass::MULTIPATH : SignalClass::LOS)
                     : (out.reflection ? SignalClass::NLOS : SignalClass::BLOCKED);
    return out;
  }

  const Scene& scene_;
};

}  // namespace

std::unique_ptr<Engine> make_fast_engine(const Scene& scene) {
  return std::make_unique<FastEngine>(scene);
}

}  // namespace canyon::raytrace
