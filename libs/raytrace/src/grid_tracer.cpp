#include "grid_tracer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "face_shadow.hpp"
#include "shadow_raster.hpp"
#include "wall_image.hpp"

namespace canyon::raytrace::detail {
namespace {

constexpr int kTile = 16;             // cells per tile side
constexpr double kSpanMargin = 1e-3;  // cells: region spans are widened so rounding only adds
// A leg's points are at least kLegShrink * sin(incidence) in front of the wall's plane. When
// that is at least kMinClearanceM, a prism with every vertex at most kBehindM in front of the
// plane cannot meet the leg, with a gap far above the rounding of the exact test: such prisms
// (the wall's own building, for a convex one) are left out of the wall's leg lists.
constexpr double kBehindM = 1e-7, kMinClearanceM = 1e-6;

// A prism that may block leg 2 of a wall's reflections, and the box of the wall's face (u
// along the wall, h height) outside which it cannot.
struct ShadowBox {
  int prism;
  double u0, u1, h0, h1;
  bool on_face_raster;  // wholly in front by more than the legs' start offset (face_shadow.hpp)
};

// A wall's face shadow is rasterised once its leg-2 tests reach this count (a raster costs
// about as much as a few dozen exact tests).
constexpr int kFaceShadowAfter = 24;

struct TileCandidate {
  int cell;  // within the tile: (j - j0) * kTile + (i - i0)
  int slot;  // position of the wall in the tile's list
  Candidate c;
};

class SatelliteTracer {
 public:
  SatelliteTracer(const Scene& scene, const GridLayer& grid, const Vec3& sat)
      : scene_(scene),
        grid_(grid),
        sat_(sat),
        tiles_x_((grid.nx + kTile - 1) / kTile),
        tiles_y_((grid.ny + kTile - 1) / kTile),
        // The leg lists assume legs that rise towards a satellite far above every roof.
        use_lists_(sat.z() - std::max(scene.max_top(), grid.z) > 1e3) {}

  void run(std::size_t s, GridResult& out) {
    direct_ = direct_shadow_raster(scene_, grid_, sat_);
    bin_walls();
    for (int ty = 0; ty < tiles_y_; ++ty) {
      for (int tx = 0; tx < tiles_x_; ++tx) trace_tile(tx, ty, s, out);
    }
  }

 private:
  struct Image {
    WallImage w;
    Region region;
    bool drop_behind = false;  // prisms behind the wall's plane can be left out of its lists
    bool leg2_ready = false;
    std::vector<ShadowBox> leg2;  // prisms leg 2 can hit (made on first use)
    int leg2_tests = 0;
    std::optional<FaceShadow> face;
  };

  // The walls facing the satellite whose reflection region meets the grid, listed per tile.
  void bin_walls() {
    const auto& walls = scene_.walls();
    std::vector<std::array<int, 4>> ranges;  // tile ranges tx0, tx1, ty0, ty1 per image
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
      const Wall& w = walls[wi];
      if (w.top < grid_.z) continue;
      Image im;
      im.w = make_image(w, static_cast<int>(wi), sat_);
      if (!(im.w.ds > 0)) continue;  // satellite behind (or in) the wall's plane
      const auto region = reflection_region(im.w, w.b, grid_);
      if (!region) continue;
      im.region = *region;
      int i0 = 0, i1 = grid_.nx - 1, j0 = 0, j1 = grid_.ny - 1;
      if (!region->everywhere) {
        Vec2 lo = region->quad[0], hi = region->quad[0];
        for (const Vec2& v : region->quad) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        i0 = std::max(i0, static_cast<int>(std::ceil(std::max(lo.x() - kSpanMargin, -1.0))));
        j0 = std::max(j0, static_cast<int>(std::ceil(std::max(lo.y() - kSpanMargin, -1.0))));
        i1 = std::min(i1, static_cast<int>(std::floor(std::min(hi.x() + kSpanMargin, 1e9))));
        j1 = std::min(j1, static_cast<int>(std::floor(std::min(hi.y() + kSpanMargin, 1e9))));
        if (i0 > i1 || j0 > j1) continue;
      }
      const Vec3 foot(w.a.x(), w.a.y(), w.base);
      im.drop_behind = kLegShrink * 0.5 * im.w.ds / (sat_ - foot).norm() >= kMinClearanceM;
      images_.push_back(std::move(im));
      ranges.push_back({i0 / kTile, i1 / kTile, j0 / kTile, j1 / kTile});
    }
    const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * tiles_y_;
    tile_begin_.assign(tiles + 1, 0);
    for (const auto& r : ranges) {
      for (int ty = r[2]; ty <= r[3]; ++ty) {
        for (int tx = r[0]; tx <= r[1]; ++tx)
          ++tile_begin_[static_cast<std::size_t>(ty) * tiles_x_ + tx + 1];
      }
    }
    for (std::size_t t = 0; t < tiles; ++t) tile_begin_[t + 1] += tile_begin_[t];
    tile_images_.resize(tile_begin_[tiles]);
    std::vector<int> fill(tile_begin_.begin(), tile_begin_.end() - 1);
    for (std::size_t k = 0; k < ranges.size(); ++k) {
      const auto& r = ranges[k];
      for (int ty = r[2]; ty <= r[3]; ++ty) {
        for (int tx = r[0]; tx <= r[1]; ++tx) {
          tile_images_[static_cast<std::size_t>(
              fill[static_cast<std::size_t>(ty) * tiles_x_ + tx]++)] = static_cast<int>(k);
        }
      }
    }
  }

  // True when prism `p` lies entirely behind (or in) the plane of image `im`'s wall (its outer
  // ring bounds its holes).
  bool behind(int p, const Image& im) const {
    for (const Vec2& v : scene_.prisms()[static_cast<std::size_t>(p)].rings[0]) {
      if ((v - im.w.a).dot(im.w.normal) > kBehindM) return false;
    }
    return true;
  }

  void drop_behind(const Image& im, std::vector<int>& list) const {
    if (!im.drop_behind) return;
    list.erase(std::remove_if(list.begin(), list.end(), [&](int p) { return behind(p, im); }),
               list.end());
  }

  // Leg 2 starts on the face at height >= low = max(base, z) and rises towards S until it is
  // above every roof: its ground track is within the face's bottom edge scaled towards S by
  // F = (max_top - low) / (S.z - low). Each prism found gets its shadow box on the face.
  const std::vector<ShadowBox>& leg2_list(Image& im) {
    if (im.leg2_ready) return im.leg2;
    im.leg2_ready = true;
    const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
    const double low = std::max(w.base, grid_.z), top = scene_.max_top();
    if (!(top > low - 1e-6)) return im.leg2;
    const double f = (top - low) / (sat_.z() - low);
    const Vec2 s = sat_.head<2>();
    prisms_.clear();
    scene_.prisms_touching({w.a, w.b, w.a + (s - w.a) * f, w.b + (s - w.b) * f}, low - 1e-6,
                           top + 1e-6, prisms_);
    drop_behind(im, prisms_);
    for (int p : prisms_) im.leg2.push_back(shadow_box(p, im));
    return im.leg2;
  }

  // Where prism p's shadow from the satellite can fall on the wall's plane, as a box in (u, h)
  // (u along the wall, h height): a leg from P to S that meets the prism at Y has P = the
  // central projection of Y from S onto the plane, inside the projection of the prism's box,
  // inside the box of its 8 projected corners. Only for a box wholly in front of the plane
  // (else the projection is unbounded: the box is everything). Widened by 1e-6 so that rounding
  // can only keep a prism.
  ShadowBox shadow_box(int p, const Image& im) const {
    const Prism& pr = scene_.prisms()[static_cast<std::size_t>(p)];
    constexpr double kInf = std::numeric_limits<double>::infinity();
    bool in_front = true;
    for (const Vec2& v : pr.rings[0]) {
      if (!((v - im.w.a).dot(im.w.normal) > 2 * kLegShrink)) in_front = false;
    }
    ShadowBox box{p, -kInf, kInf, -kInf, kInf, in_front};
    double u0 = kInf, u1 = -kInf, h0 = kInf, h1 = -kInf;
    for (const Vec2& c :
         {pr.min, pr.max, Vec2(pr.min.x(), pr.max.y()), Vec2(pr.max.x(), pr.min.y())}) {
      const double d = (c - im.w.a).dot(im.w.normal);
      if (!(d > kBehindM && d < 0.5 * im.w.ds)) return box;
      const double t = im.w.ds / (im.w.ds - d);  // S + (Y - S) t is on the plane
      const Vec2 q = sat_.head<2>() + (c - sat_.head<2>()) * t;
      const double u = (q - im.w.a).dot(im.w.edge_scaled);
      u0 = std::min(u0, u), u1 = std::max(u1, u);
      for (double z : {pr.base, pr.top}) {
        const double h = sat_.z() + (z - sat_.z()) * t;
        h0 = std::min(h0, h), h1 = std::max(h1, h);
      }
    }
    return {p, u0 - 1e-6, u1 + 1e-6, h0 - 1e-6, h1 + 1e-6, in_front};
  }

  // Leg 1 runs from a receiver of the tile (at z) to a point of the face: within the hull of
  // the tile's cell centres and the wall's segment, between z and the wall's top.
  const std::vector<int>& leg1_list(int slot, const Image& im, const Vec2& lo, const Vec2& hi) {
    auto& list = leg1_[static_cast<std::size_t>(slot)];
    if (leg1_ready_[static_cast<std::size_t>(slot)]) return list;
    leg1_ready_[static_cast<std::size_t>(slot)] = 1;
    list.clear();
    const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
    scene_.prisms_touching({lo, hi, Vec2(lo.x(), hi.y()), Vec2(hi.x(), lo.y()), w.a, w.b},
                           grid_.z - 1e-6, w.top + 1e-6, list);
    drop_behind(im, list);
    return list;
  }

  void trace_tile(int tx, int ty, std::size_t s, GridResult& out) {
    const int i0 = tx * kTile, j0 = ty * kTile;
    const int i1 = std::min(grid_.nx, i0 + kTile) - 1, j1 = std::min(grid_.ny, j0 + kTile) - 1;
    const std::size_t t = static_cast<std::size_t>(ty) * tiles_x_ + tx;
    const int begin = tile_begin_[t], slots = tile_begin_[t + 1] - begin;
    const std::size_t nx = static_cast<std::size_t>(grid_.nx);

    // Candidates: each wall's exact image-method test on the cells of its region only.
    candidates_.clear();
    for (int slot = 0; slot < slots; ++slot) {
      const Image& im =
          images_[static_cast<std::size_t>(tile_images_[static_cast<std::size_t>(begin + slot)])];
      for (int j = j0; j <= j1; ++j) {
        int a = i0, b = i1;
        if (!im.region.everywhere) {
          quad_row_span(im.region.quad, j, kSpanMargin, a, b);
          a = std::max(a, i0), b = std::min(b, i1);
        }
        for (int i = a; i <= b; ++i) {
          if (out.inside[static_cast<std::size_t>(j) * nx + i]) continue;
          TileCandidate tc;
          if (reflect(im.w, grid_.cell(i, j), sat_, tc.c)) {
            tc.cell = (j - j0) * kTile + (i - i0);
            tc.slot = slot;
            candidates_.push_back(tc);
          }
        }
      }
    }
    // Grouped by cell (counting sort).
    first_.fill(0);
    for (const TileCandidate& tc : candidates_) ++first_[static_cast<std::size_t>(tc.cell) + 1];
    for (std::size_t k = 0; k + 1 < first_.size(); ++k) first_[k + 1] += first_[k];
    by_cell_.resize(candidates_.size());
    {
      std::array<int, kTile* kTile + 1> next = first_;
      for (const TileCandidate& tc : candidates_) {
        by_cell_[static_cast<std::size_t>(next[static_cast<std::size_t>(tc.cell)]++)] = tc;
      }
    }
    leg1_ready_.assign(static_cast<std::size_t>(slots), 0);
    leg1_hint_.assign(static_cast<std::size_t>(slots), -1);
    if (leg1_.size() < static_cast<std::size_t>(slots))
      leg1_.resize(static_cast<std::size_t>(slots));
    const Vec2 lo(grid_.x0 + i0 * grid_.spacing, grid_.y0 + j0 * grid_.spacing);
    const Vec2 hi(grid_.x0 + i1 * grid_.spacing, grid_.y0 + j1 * grid_.spacing);

    int direct_hint = -1;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * nx + i;
        const std::size_t k = out.at(s, c);
        out.extra_path_m[k] = std::numeric_limits<float>::quiet_NaN();
        out.wall[k] = -1;
        if (out.inside[c]) {
          out.cls[k] = SignalClass::BLOCKED;
          continue;
        }
        const Vec3 r = grid_.cell(i, j);
        bool direct = direct_[c] == DirectState::Visible;
        if (direct_[c] == DirectState::Uncertain)
          direct = scene_.segment_blocked(r, sat_, direct_hint) < 0;
        // This cell's candidates by increasing extra path (ties by wall, for determinism).
        const int local = (j - j0) * kTile + (i - i0);
        TileCandidate* first = by_cell_.data() + first_[static_cast<std::size_t>(local)];
        TileCandidate* last = by_cell_.data() + first_[static_cast<std::size_t>(local) + 1];
        if (last - first > 1) {
          std::sort(first, last, [](const TileCandidate& p, const TileCandidate& q) {
            return p.c.extra < q.c.extra || (p.c.extra == q.c.extra && p.c.wall < q.c.wall);
          });
        }
        const TileCandidate* found = nullptr;
        for (const TileCandidate* tc = first; tc != last && !found; ++tc) {
          if (legs_clear(*tc, r, begin, lo, hi)) found = tc;
        }
        if (found) {
          out.extra_path_m[k] = static_cast<float>(found->c.extra);
          out.wall[k] = found->c.wall;
        }
        out.cls[k] = direct ? (found ? SignalClass::MULTIPATH : SignalClass::LOS)
                            : (found ? SignalClass::NLOS : SignalClass::BLOCKED);
      }
    }
  }

  bool legs_clear(const TileCandidate& tc, const Vec3& r, int begin, const Vec2& lo,
                  const Vec2& hi) {
    Image& im =
        images_[static_cast<std::size_t>(tile_images_[static_cast<std::size_t>(begin + tc.slot)])];
    const Vec3& p = tc.c.point;
    // The legs stop 1 mm short of P (computed only when an exact test needs them).
    const auto leg1_end = [&] {
      const Vec3 to_p = p - r;
      const double length = to_p.norm();
      return Vec3(r + to_p * ((length - kLegShrink) / length));
    };
    const auto leg2_start = [&] { return Vec3(p + kLegShrink * (sat_ - p).normalized()); };
    if (!use_lists_) {
      return scene_.segment_blocked(r, leg1_end(), fallback_hint_) < 0 &&
             scene_.segment_blocked(leg2_start(), sat_, fallback_hint_) < 0;
    }
    // Leg 2 first: its list is shared by every tile, and the face raster and shadow boxes
    // leave few prisms to test.
    if (!leg2_clear(im, tc.c, leg2_start)) return false;
    const std::vector<int>& leg1 = leg1_list(tc.slot, im, lo, hi);
    return leg1.empty() ||
           scene_.segment_blocked_among(leg1, r, leg1_end(),
                                        leg1_hint_[static_cast<std::size_t>(tc.slot)]) < 0;
  }

  template <class Start>
  bool leg2_clear(Image& im, const Candidate& c, const Start& leg2_start) {
    const std::vector<ShadowBox>& leg2 = leg2_list(im);
    if (leg2.empty()) return true;
    const double u = c.u, h = c.point.z();
    DirectState face = DirectState::Uncertain;
    if (im.face) {
      face = im.face->at(u, h);
    } else if (++im.leg2_tests == kFaceShadowAfter) {
      prisms_.clear();
      for (const ShadowBox& b : leg2) {
        if (b.on_face_raster) prisms_.push_back(b.prism);
      }
      const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
      im.face.emplace(scene_, w, sat_, std::max(w.base, grid_.z), prisms_);
      face = im.face->at(u, h);
    }
    if (face == DirectState::Blocked) return false;
    std::array<int, 64> near;
    std::size_t n = 0;
    std::optional<Vec3> start;
    int no_hint = -1;  // the last blocker is seldom near the next P: no hint
    const auto blocked = [&] {
      if (n == 0) return false;
      if (!start) start = leg2_start();
      const bool hit = scene_.segment_blocked_among({near.data(), n}, *start, sat_, no_hint) >= 0;
      n = 0;
      return hit;
    };
    for (const ShadowBox& b : leg2) {
      if (face == DirectState::Visible && b.on_face_raster) continue;
      if (u < b.u0 || u > b.u1 || h < b.h0 || h > b.h1) continue;
      near[n++] = b.prism;
      if (n == near.size() && blocked()) return false;
    }
    return !blocked();
  }

  const Scene& scene_;
  const GridLayer& grid_;
  const Vec3 sat_;
  const int tiles_x_, tiles_y_;
  const bool use_lists_;
  std::vector<DirectState> direct_;
  std::vector<Image> images_;
  std::vector<int> tile_begin_, tile_images_;  // per tile: indices into images_
  // Per tile (reused): candidates, grouped by cell; leg-1 lists and hints per slot.
  std::vector<TileCandidate> candidates_, by_cell_;
  std::array<int, kTile * kTile + 1> first_{};
  std::vector<std::vector<int>> leg1_;
  std::vector<char> leg1_ready_;
  std::vector<int> leg1_hint_;
  int fallback_hint_ = -1;
  std::vector<int> prisms_;  // scratch
};

}  // namespace

void trace_satellite(const Scene& scene, const GridLayer& grid, const Vec3& sat, std::size_t s,
                     GridResult& out) {
  SatelliteTracer(scene, grid, sat).run(s, out);
}

}  // namespace canyon::raytrace::detail
