// Fast engine. Per (receiver, satellite) pair the tests are exact 2.5D geometry (see
// Scene::segment_blocked); the speed comes from pruning: the uniform grid index for occlusion,
// and for reflections a per-tile list of the walls whose reflection region on the layer reaches
// the tile, with candidates tried in order of increasing extra path so that the first valid one
// ends the search.
#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/raytrace/engine.hpp"
#include "shadow_raster.hpp"

namespace canyon::raytrace {
namespace {

constexpr double kLegShrink = 1e-3;  // legs stop 1 mm short of P so the wall itself is not a hit
constexpr int kTile = 16;            // cells per tile side for candidate pruning

struct Candidate {
  double extra;
  int wall;
  Vec3 point;
};

// One wall seen from one satellite: what the image method needs that does not depend on the
// receiver (the mirrored satellite, its distance from the wall plane), laid out for the
// candidate loop.
struct WallImage {
  Vec2 a, normal, edge_scaled;  // edge_scaled = (b - a) / |b - a|^2
  Vec3 mirrored;                // the satellite mirrored in the wall's plane
  double ds;                    // satellite's distance in front of the wall plane: > 0 for
                                // every image made (walls facing away host no reflection)
  double base, top;
  int wall;
};

WallImage make_image(const Wall& w, int index, const Vec3& s) {
  WallImage im;
  im.a = w.a;
  im.normal = w.normal;
  const Vec2 edge = w.b - w.a;
  im.edge_scaled = edge / edge.squaredNorm();
  im.ds = (s.head<2>() - w.a).dot(w.normal);
  im.mirrored = s;
  im.mirrored.head<2>() -= 2.0 * im.ds * w.normal;
  im.base = w.base;
  im.top = w.top;
  im.wall = index;
  return im;
}

// Image-method geometry for one wall; false when the wall cannot host the reflection.
// `direct_length` = |s - r|.
bool reflect(const WallImage& w, const Vec3& r, double direct_length, Candidate& out) {
  const double dr = (r.head<2>() - w.a).dot(w.normal);
  if (dr <= 0) return false;
  const double t = dr / (dr + w.ds);
  const Vec3 p = r + t * (w.mirrored - r);
  if (p.z() < w.base || p.z() > w.top) return false;
  const double u = (p.head<2>() - w.a).dot(w.edge_scaled);
  if (u < 0 || u > 1) return false;
  out.extra = (w.mirrored - r).norm() - direct_length;
  out.point = p;
  out.wall = w.wall;
  return true;
}

class FastEngine final : public Engine {
 public:
  explicit FastEngine(const Scene& scene) : scene_(scene) {}
  const char* name() const override { return "fast"; }

  TraceResult trace(const Vec3& r, const Vec3& s) const override {
    if (scene_.prism_containing(r) >= 0) {
      TraceResult out;
      out.receiver_inside = true;
      out.cls = SignalClass::BLOCKED;
      return out;
    }
    // Every wall the satellite is in front of is a candidate (no pruning for one pair).
    std::vector<WallImage> images;
    std::vector<int> candidates;
    for (std::size_t i = 0; i < scene_.walls().size(); ++i) {
      const WallImage im = make_image(scene_.walls()[i], static_cast<int>(i), s);
      if (!(im.ds > 0)) continue;
      candidates.push_back(static_cast<int>(images.size()));
      images.push_back(im);
    }
    Hints hints;
    return trace_outside(r, s, images, candidates, hints, detail::DirectState::Uncertain);
  }

  GridResult trace_grid(const GridLayer& grid, const std::vector<Vec3>& sats) const override {
    GridResult out = GridResult::allocate(grid.size(), sats.size());
    const long cells = static_cast<long>(out.cells);
    // Receivers inside buildings trace nothing.
#pragma omp parallel for schedule(static)
    for (long c = 0; c < cells; ++c) {
      const Vec3 r = grid.cell(static_cast<int>(c % grid.nx), static_cast<int>(c / grid.nx));
      out.inside[static_cast<std::size_t>(c)] = scene_.prism_containing(r) >= 0 ? 1 : 0;
    }
    const int tiles_x = (grid.nx + kTile - 1) / kTile, tiles_y = (grid.ny + kTile - 1) / kTile;
    const long tiles = static_cast<long>(tiles_x) * tiles_y;
    std::vector<std::vector<int>> tile_walls(static_cast<std::size_t>(tiles));
    // The direct path of every cell from the satellites' shadow rasters; only cells on a shadow
    // edge get the exact segment test.
    std::vector<std::vector<detail::DirectState>> direct(sats.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long s = 0; s < static_cast<long>(sats.size()); ++s) {
      direct[static_cast<std::size_t>(s)] =
          detail::direct_shadow_raster(scene_, grid, sats[static_cast<std::size_t>(s)]);
    }
    std::vector<WallImage> images;
    for (std::size_t s = 0; s < sats.size(); ++s) {
      bin_walls(grid, sats[s], tiles_x, tiles_y, tile_walls, images);
#pragma omp parallel for schedule(dynamic, 1)
      for (long t = 0; t < tiles; ++t) {
        const int i0 = static_cast<int>(t % tiles_x) * kTile;
        const int j0 = static_cast<int>(t / tiles_x) * kTile;
        const int i1 = std::min(grid.nx, i0 + kTile), j1 = std::min(grid.ny, j0 + kTile);
        const auto& walls = tile_walls[static_cast<std::size_t>(t)];
        Hints hints;  // per tile and satellite: neighbouring cells share blockers
        for (int j = j0; j < j1; ++j) {
          for (int i = i0; i < i1; ++i) {
            const std::size_t c = static_cast<std::size_t>(j) * grid.nx + i;
            if (out.inside[c]) continue;
            const TraceResult tr =
                trace_outside(grid.cell(i, j), sats[s], images, walls, hints, direct[s][c]);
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
  // Assigns each wall to the tiles its reflection region on the layer can reach. Seen from a
  // receiver R at height z, a reflection point P on wall w lies along the mirrored direction d'
  // (d mirrored in w's plane) at a horizontal distance h in [max(0, base - z), top - z] / tan(el),
  // so R = P - h * d'_xy / |d'_xy|: the wall segment swept along -d'_xy, a parallelogram. Its
  // bounding box, widened by a cell and 1 m for the parallax across the grid, selects the tiles.
  void bin_walls(const GridLayer& grid, const Vec3& sat, int tiles_x, int tiles_y,
                 std::vector<std::vector<int>>& tile_walls, std::vector<WallImage>& images) const {
    for (auto& v : tile_walls) v.clear();
    images.clear();
    const Vec3 centre(grid.x0 + 0.5 * grid.nx * grid.spacing,
                      grid.y0 + 0.5 * grid.ny * grid.spacing, grid.z);
    const Vec3 d = (sat - centre).normalized();
    const double horizontal = std::hypot(d.x(), d.y());
    const double tan_el = d.z() / std::max(horizontal, 1e-12);
    const double tile_m = kTile * grid.spacing;
    const double margin = 1.0 + grid.spacing;
    const auto& walls = scene_.walls();
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
      const Wall& w = walls[wi];
      if (w.top < grid.z) continue;
      const WallImage im = make_image(w, static_cast<int>(wi), sat);
      if (!(im.ds > 0)) continue;  // satellite behind the wall
      Vec2 lo = w.a.cwiseMin(w.b), hi = w.a.cwiseMax(w.b);
      if (tan_el > 0 && horizontal > 1e-12) {
        const Vec2 dxy = d.head<2>() / horizontal;
        const Vec2 mirrored = dxy - 2.0 * dxy.dot(w.normal) * w.normal;
        const double h_max = (w.top - grid.z) / tan_el;
        const double h_min = std::max(0.0, (w.base - grid.z) / tan_el);
        for (double h : {h_min, h_max}) {
          for (const Vec2& p : {w.a, w.b}) {
            const Vec2 q = p - h * mirrored;
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
          }
        }
      } else {  // satellite at or below the horizon: no pruning
        lo = Vec2(grid.x0, grid.y0);
        hi = Vec2(grid.x0 + grid.nx * grid.spacing, grid.y0 + grid.ny * grid.spacing);
      }
      const int tx0 =
          std::max(0, static_cast<int>(std::floor((lo.x() - margin - grid.x0) / tile_m)));
      const int ty0 =
          std::max(0, static_cast<int>(std::floor((lo.y() - margin - grid.y0) / tile_m)));
      const int tx1 =
          std::min(tiles_x - 1, static_cast<int>(std::floor((hi.x() + margin - grid.x0) / tile_m)));
      const int ty1 =
          std::min(tiles_y - 1, static_cast<int>(std::floor((hi.y() + margin - grid.y0) / tile_m)));
      if (tx0 > tx1 || ty0 > ty1) continue;
      const int image = static_cast<int>(images.size());
      images.push_back(im);
      for (int ty = ty0; ty <= ty1; ++ty) {
        for (int tx = tx0; tx <= tx1; ++tx) {
          tile_walls[static_cast<std::size_t>(ty) * tiles_x + tx].push_back(image);
        }
      }
    }
  }

  // Last blockers found, tried first for the next receiver (see Scene::segment_blocked).
  struct Hints {
    int direct = -1, leg1 = -1, leg2 = -1;
  };

  // The receiver is known to be outside every building. `direct_state` is the shadow raster's
  // answer for the direct path; the exact test runs only when it is Uncertain (so blocked_by is
  // only known then: grid results do not keep it).
  // `walls` indexes `images` (the satellite's wall images).
  TraceResult trace_outside(const Vec3& r, const Vec3& s, const std::vector<WallImage>& images,
                            const std::vector<int>& walls, Hints& hints,
                            detail::DirectState direct_state) const {
    TraceResult out;
    bool direct = direct_state == detail::DirectState::Visible;
    if (direct_state == detail::DirectState::Uncertain) {
      out.blocked_by = scene_.segment_blocked(r, s, hints.direct);
      direct = out.blocked_by < 0;
    }
    thread_local std::vector<Candidate> candidates;
    candidates.clear();
    Candidate c;
    const double direct_length = (s - r).norm();
    for (int wi : walls) {
      if (reflect(images[static_cast<std::size_t>(wi)], r, direct_length, c))
        candidates.push_back(c);
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.extra < b.extra; });
    for (const Candidate& cand : candidates) {
      const Vec3 to_p = cand.point - r;
      const double leg1 = to_p.norm();
      const Vec3 leg1_end = r + to_p * ((leg1 - kLegShrink) / leg1);
      if (scene_.segment_blocked(r, leg1_end, hints.leg1) >= 0) continue;
      const Vec3 to_s = (s - cand.point).normalized();
      if (scene_.segment_blocked(cand.point + kLegShrink * to_s, s, hints.leg2) >= 0) continue;
      out.reflection = Reflection{cand.wall, cand.point, cand.extra};
      break;
    }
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
