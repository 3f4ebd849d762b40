#include "grid_tracer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

#include "exit_height_raster.hpp"
#include "face_shadow.hpp"
#include "hot_path.hpp"
#include "shadow_raster.hpp"
#include "shadow_reach.hpp"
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

// A prism that may block leg 1 of a wall's reflections, and the box of the layer (metres)
// outside which no receiver's leg can meet it.
struct LayerBox {
  int prism;
  Vec2 lo, hi;
};

// A wall's face shadow for a leg is rasterised once that leg has had this many lookups (a
// raster costs about as much as a few dozen exact tests).
constexpr int kFaceShadowAfter = 24;

// A wall whose face a cell's reflection point is on; the point itself is computed only for the
// candidates whose legs get tested.
struct TileCandidate {
  double key;  // ds * dr: the cell's candidates sort by it as by their extra path
  int cell;    // within the tile: (j - j0) * kTile + (i - i0)
  int slot;    // position of the wall in the tile's list (tiles list walls in index order)
};

class SatelliteTracer {
 public:
  // `direct`: storage for the direct-path raster (kept by the caller from one satellite to the
  // next: a layer's worth of fresh pages per satellite is measurable).
  // `memo` (may be null): leg-2 work of earlier calls for this satellite, at layers no higher.
  SatelliteTracer(const Scene& scene, const GridLayer& grid, const Vec3& sat,
                  std::vector<DirectState>& direct, SatelliteMemo* memo)
      : scene_(scene),
        grid_(grid),
        sat_(sat),
        tiles_x_((grid.nx + kTile - 1) / kTile),
        tiles_y_((grid.ny + kTile - 1) / kTile),
        sloping_(grid.heights != nullptr),
        z_top_(grid.top_z()),
        // The leg lists assume legs that rise towards a satellite far above every roof.
        use_lists_(sat.z() - std::max(scene.max_top(), z_top_) > 1e3),
        direct_(direct),
        memo_(memo) {}

  void run(std::size_t s, GridResult& out) {
    if (sloping_) {
      direct_states_at_heights(scene_, grid_, sat_, direct_);
      tile_heights();
    } else {
      direct_shadow_raster(scene_, grid_, sat_, direct_);
    }
    bin_walls();
    for (int ty = 0; ty < tiles_y_; ++ty) {
      for (int tx = 0; tx < tiles_x_; ++tx) trace_tile(tx, ty, s, out);
    }
    publish_leg2();
  }

 private:
  // The prisms one leg of a wall's reflections can hit, with the box (on the face or on the
  // layer) outside which each cannot.
  template <class Box>
  struct LegList {
    bool ready = false;  // made on first use
    std::vector<int> prisms;
    std::vector<Box> boxes;
  };
  struct Image {
    WallImage w;
    Region region;  // planar layer; a sloping one's is hulls_[hull]
    int hull = -1;
    // The lowest and highest receiver of the tiles the region covers (the layer's height on a
    // planar layer): what leg 1 runs down to. When they differ, leg 1 is tested through the
    // scene's index (legs_clear), and the image has no leg-1 list or raster.
    double floor_lo = 0, floor_hi = 0;
    bool drop_behind = false;  // prisms behind the wall's plane can be left out of its lists
    // Leg 2: this call's own, or the memo's (shared with the calls of lower layers).
    Leg2Work own_leg2;
    Leg2Work* leg2 = nullptr;
    LegList<LayerBox> leg1;  // prisms leg 1 can hit from anywhere in the region
    struct Leg {             // leg 1's face raster, made after kFaceShadowAfter lookups
      int tests = 0;
      std::optional<FaceShadow> face;
    } leg1_face;
  };

  // On a sloping layer: each tile's lowest and highest receiver (the tile's reflection regions
  // are taken over that range).
  void tile_heights() {
    const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * tiles_y_;
    tile_z_.assign(tiles, {1e300, -1e300});
    for (int j = 0; j < grid_.ny; ++j) {
      for (int i = 0; i < grid_.nx; ++i) {
        auto& [lo, hi] = tile_z_[static_cast<std::size_t>(j / kTile) * tiles_x_ + i / kTile];
        const double z = grid_.height(i, j);
        lo = std::min(lo, z), hi = std::max(hi, z);
      }
    }
  }

  struct Range {
    int image, ty, tx0, tx1;  // tiles tx0..tx1 of tile row ty
  };

  // The tile rows and columns region `region` of image `image` may cover, added to `ranges`.
  template <class R>
  void bin_region(const R& region, int image, std::vector<Range>& ranges) const {
    int ty0 = 0, ty1 = tiles_y_ - 1;
    if (!region.everywhere) {
      double y_lo = 1e300, y_hi = -1e300;
      for (int v = 0; v < region.count(); ++v)
        y_lo = std::min(y_lo, region.quad[static_cast<std::size_t>(v)].y()),
        y_hi = std::max(y_hi, region.quad[static_cast<std::size_t>(v)].y());
      ty0 = std::max(ty0, static_cast<int>(std::floor(std::max(y_lo - 1.0, -1.0) / kTile)));
      ty1 = std::min(ty1, static_cast<int>(std::floor(std::min(y_hi + 1.0, 1e9) / kTile)));
    }
    for (int ty = ty0; ty <= ty1; ++ty) {
      int i0 = 0, i1 = grid_.nx - 1;
      if (!region.everywhere) {
        // The tile row's cells that the region's row spans can hold.
        quad_span(region, ty * kTile, std::min(grid_.ny, (ty + 1) * kTile) - 1, kSpanMargin, i0,
                  i1);
        i0 = std::max(i0, 0), i1 = std::min(i1, grid_.nx - 1);
      }
      if (i0 <= i1) ranges.push_back({image, ty, i0 / kTile, i1 / kTile});
    }
  }

  // The walls facing the satellite whose reflection region meets the grid, listed per tile.
  CANYON_HOT void bin_walls() {
    const auto& walls = scene_.walls();
    std::vector<Range> ranges;
    const ShadowReach reach(grid_, sat_, scene_.max_top());
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
      const Wall& w = walls[wi];
      if (w.top < grid_.z) continue;
      if (!reach.may_reach(w.a, w.b, w.top, 0)) continue;
      Image im;
      im.w = make_image(w, static_cast<int>(wi), sat_);
      if (!(im.w.ds > 0)) continue;  // satellite behind (or in) the wall's plane
      const int image = static_cast<int>(images_.size());
      const std::size_t before = ranges.size();
      if (sloping_) {
        if (!reflection_region(im.w, w.b, grid_, grid_.z, z_top_, hull_)) continue;
        bin_region(hull_, image, ranges);
        if (ranges.size() == before) continue;
        im.hull = static_cast<int>(hulls_.size());
        hulls_.push_back(hull_);
      } else {
        const auto region = reflection_region(im.w, w.b, grid_);
        if (!region) continue;
        bin_region(*region, image, ranges);
        if (ranges.size() == before) continue;
        im.region = *region;
      }
      im.floor_lo = im.floor_hi = grid_.z;
      if (sloping_) {
        // The receivers' range over the tiles it was binned to, and, where they are at one
        // height, the region at that height (a part of the layer's) for leg 1's list. (Where
        // they are not, leg 1 goes through the index and only `everywhere` is read.)
        im.floor_lo = 1e300, im.floor_hi = -1e300;
        for (std::size_t k = before; k < ranges.size(); ++k) {
          for (int tx = ranges[k].tx0; tx <= ranges[k].tx1; ++tx) {
            const auto [lo, hi] = tile_z_[static_cast<std::size_t>(ranges[k].ty) * tiles_x_ + tx];
            im.floor_lo = std::min(im.floor_lo, lo), im.floor_hi = std::max(im.floor_hi, hi);
          }
        }
        // (False, leaving the layer's region in place, only if the face were below them all.)
        HullRegion& kept = hulls_.back();
        if (!kept.everywhere && !(im.floor_hi > im.floor_lo)) {
          reflection_region(im.w, w.b, grid_, im.floor_lo, im.floor_hi, kept);
        }
      }
      const Vec3 foot(w.a.x(), w.a.y(), w.base);
      im.drop_behind = kLegShrink * 0.5 * im.w.ds / (sat_ - foot).norm() >= kMinClearanceM;
      images_.push_back(std::move(im));
    }
    attach_leg2();
    const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * tiles_y_;
    tile_begin_.assign(tiles + 1, 0);
    for (const Range& r : ranges) {
      for (int tx = r.tx0; tx <= r.tx1; ++tx) {
        ++tile_begin_[static_cast<std::size_t>(r.ty) * tiles_x_ + tx + 1];
      }
    }
    for (std::size_t t = 0; t < tiles; ++t) tile_begin_[t + 1] += tile_begin_[t];
    tile_images_.resize(tile_begin_[tiles]);
    std::vector<int> fill(tile_begin_.begin(), tile_begin_.end() - 1);
    for (const Range& r : ranges) {  // in image order: each tile lists its walls in index order
      for (int tx = r.tx0; tx <= r.tx1; ++tx) {
        tile_images_[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(r.ty) * tiles_x_ + tx]++)] = r.image;
      }
    }
  }

  // Each image's leg-2 work: the memo's where it was made from this image's `low` or lower (its
  // lists and raster then hold for every reflection point here), else the image's own, which
  // goes into the memo at the end of the call if it was used (publish_leg2): most walls facing
  // a satellite never get a leg tested, and a dense city has tens of thousands of them.
  void attach_leg2() {
    for (Image& im : images_) {
      const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
      // A reflection point is above its receiver (the line from the receiver to the mirrored
      // satellite rises all the way), so leg 2 starts no lower than the image's lowest
      // receiver: on a sloping layer that is its tiles' lowest, not the layer's, and the list
      // and face raster leave out what only the ground below it could shadow.
      const double low = std::max(w.base, im.floor_lo);
      im.own_leg2.low = low;
      im.leg2 = &im.own_leg2;
      if (!memo_) continue;
      const auto kept = memo_->leg2.find(im.w.wall);
      if (kept != memo_->leg2.end() && kept->second->low <= low) im.leg2 = kept->second.get();
    }
  }

  // The leg-2 work this call made, kept for the calls of higher layers (replacing work made
  // higher up, which cannot serve them) while the memo is within its budget; the memo's work
  // this call used is counted again (it may have got its face raster here).
  void publish_leg2() {
    if (!memo_) return;
    for (Image& im : images_) {
      if (im.leg2 != &im.own_leg2) {
        const std::size_t now = held_bytes(*im.leg2);
        memo_->bytes += now - im.leg2->counted_bytes;
        im.leg2->counted_bytes = now;
        continue;
      }
      if (!im.own_leg2.ready) continue;
      const std::size_t bytes = held_bytes(im.own_leg2);
      std::unique_ptr<Leg2Work>& kept = memo_->leg2[im.w.wall];
      const std::size_t replaced = kept ? kept->counted_bytes : 0;
      if (memo_->bytes - replaced + bytes > memo_->budget_bytes) {
        if (!kept) memo_->leg2.erase(im.w.wall);
        continue;
      }
      memo_->bytes = memo_->bytes - replaced + bytes;
      kept = std::make_unique<Leg2Work>(std::move(im.own_leg2));
      kept->counted_bytes = bytes;
      im.leg2 = nullptr;
    }
  }

  static std::size_t held_bytes(const Leg2Work& work) {
    return sizeof(Leg2Work) + work.prisms.capacity() * sizeof(int) +
           work.boxes.capacity() * sizeof(ShadowBox) + (work.face ? work.face->bytes() : 0);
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
  // F = (max_top - low) / (S.z - low). At distance d in front of the wall's plane it is at
  // least low + (S.z - low) d / ds high, so prisms lower than that are left out too. Each prism
  // found gets its shadow box on the face.
  // (`low` is that of the work, which may come from a lower layer: see Leg2Work.)
  CANYON_HOT const Leg2Work& leg2_list(Image& im) {
    Leg2Work& work = *im.leg2;
    if (work.ready) return work;
    work.ready = true;
    const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
    const double low = work.low, top = scene_.max_top();
    if (!(top > low - 1e-6)) return work;
    const double f = (top - low) / (sat_.z() - low);
    const Vec2 s = sat_.head<2>();
    std::vector<int>& prisms = work.prisms;
    const Scene::Floor rising{w.a, w.normal * ((sat_.z() - low) / im.w.ds), low};
    scene_.prisms_touching({w.a, w.b, w.a + (s - w.a) * f, w.b + (s - w.b) * f}, low - 1e-6,
                           top + 1e-6, prisms, rising);
    drop_behind(im, prisms);
    for (int p : prisms) work.boxes.push_back(shadow_box(p, im));
    return work;
  }

  // Where prism p's shadow from the satellite can fall on the wall's plane, as a box in (u, h)
  // (u along the wall, h height): a leg from P to S that meets the prism at Y has P = the
  // central projection of Y from S onto the plane, inside the projection of the prism's convex
  // hull (outer ring x [base, top]), inside the box of its projected vertices. Only for a prism
  // wholly in front of the plane (else the projection is unbounded: the box is everything).
  // Widened by 1e-6 so that rounding can only keep a prism.
  ShadowBox shadow_box(int p, const Image& im) const {
    const Prism& pr = scene_.prisms()[static_cast<std::size_t>(p)];
    constexpr double kInf = std::numeric_limits<double>::infinity();
    ShadowBox box{p, -kInf, kInf, -kInf, kInf};
    double u0 = kInf, u1 = -kInf, h0 = kInf, h1 = -kInf;
    for (const Vec2& c : pr.rings[0]) {
      const double d = (c - im.w.a).dot(im.w.normal);
      if (!(d > kBehindM && d < 0.5 * im.w.ds)) return box;
      for (double z : {pr.base, pr.top}) {
        const Vec2 uh = project_onto_wall(im.w, sat_, c, z);
        u0 = std::min(u0, uh.x()), u1 = std::max(u1, uh.x());
        h0 = std::min(h0, uh.y()), h1 = std::max(h1, uh.y());
      }
    }
    return {p, u0 - 1e-6, u1 + 1e-6, h0 - 1e-6, h1 + 1e-6};
  }

  // Leg 1 runs from a receiver of the wall's region (at z) to a point of the face: within the
  // hull of the region and the wall's segment, between z and the wall's top. Each prism found
  // gets its box on the layer; a tile's list keeps those whose box meets the tile.
  const std::vector<LayerBox>& leg1_list(int slot, Image& im, const Vec2& lo, const Vec2& hi) {
    auto& list = leg1_[static_cast<std::size_t>(slot)];
    if (leg1_ready_[static_cast<std::size_t>(slot)]) return list;
    leg1_ready_[static_cast<std::size_t>(slot)] = 1;
    list.clear();
    for (const LayerBox& b : image_leg1_list(im).boxes) {
      if (b.hi.x() < lo.x() || b.lo.x() > hi.x() || b.hi.y() < lo.y() || b.lo.y() > hi.y()) {
        continue;
      }
      list.push_back(b);
    }
    return list;
  }

  CANYON_HOT const LegList<LayerBox>& image_leg1_list(Image& im) {
    if (im.leg1.ready) return im.leg1;
    im.leg1.ready = true;
    const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
    std::vector<Vec2> hull{w.a, w.b};
    const auto add_region = [&](const auto& region) {
      // The region in metres, widened by its span margin (a cell may be that far outside).
      const double m = kSpanMargin * grid_.spacing;
      for (int v = 0; v < region.count(); ++v) {
        const Vec2& q = region.quad[static_cast<std::size_t>(v)];
        const Vec2 x(grid_.x0 + q.x() * grid_.spacing, grid_.y0 + q.y() * grid_.spacing);
        for (const Vec2& d : {Vec2(-m, -m), Vec2(m, -m), Vec2(m, m), Vec2(-m, m)}) {
          hull.push_back(x + d);
        }
      }
    };
    const bool everywhere =
        im.hull >= 0 ? hulls_[static_cast<std::size_t>(im.hull)].everywhere : im.region.everywhere;
    if (everywhere) {
      const Vec2 g0(grid_.x0, grid_.y0);
      const Vec2 g1 = g0 + Vec2(grid_.nx - 1, grid_.ny - 1) * grid_.spacing;
      for (const Vec2& c : {g0, g1, Vec2(g0.x(), g1.y()), Vec2(g1.x(), g0.y())}) hull.push_back(c);
    } else if (im.hull >= 0) {
      add_region(hulls_[static_cast<std::size_t>(im.hull)]);
    } else {
      add_region(im.region);
    }
    std::vector<int>& prisms = im.leg1.prisms;
    scene_.prisms_touching(hull, im.floor_lo - 1e-6, w.top + 1e-6, prisms);
    drop_behind(im, prisms);
    for (int p : prisms) im.leg1.boxes.push_back(layer_box(p, im));
    return im.leg1;
  }

  // Where prism p can block leg 1 of image im's reflections, as a box on the layer: a leg from
  // R that meets the prism at Y (above the layer) has R = the central projection of Y from the
  // mirrored satellite onto the layer, inside the projection of the prism's convex hull above
  // the layer, inside the box of its projected vertices. Widened by 1e-6 m. (Only for images
  // whose receivers are at one height, floor_lo: see legs_clear.)
  LayerBox layer_box(int p, const Image& im) const {
    const Prism& pr = scene_.prisms()[static_cast<std::size_t>(p)];
    const double z = im.floor_lo;
    Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
    for (double h : {std::max(pr.base, z), pr.top}) {
      for (const Vec2& c : pr.rings[0]) {
        const Vec2 q = project_onto_level(c, h, im.w.mirrored, z);
        lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      }
    }
    const Vec2 widen(1e-6, 1e-6);
    return {p, lo - widen, hi + widen};
  }

  // One tile x one satellite: the per-tile loop, ~40 % of the map stage's tracing time
  // (docs/benchmarks.md, "Ray tracing"). Kept as one function of about 110 lines on purpose:
  // its whole-model output is checked bit for bit against the reference build after every
  // change, and splitting it is a performance change to be measured, not a tidy-up.
  CANYON_HOT void trace_tile(int tx, int ty, std::size_t s, GridResult& out) {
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
      // On a sloping layer, the region of the tile's own range of heights (a part of the
      // layer's).
      if (im.hull >= 0) {
        const HullRegion& layer = hulls_[static_cast<std::size_t>(im.hull)];
        if (layer.everywhere) {
          add_candidates(im, layer, slot, i0, j0, i1, j1, out);
          continue;
        }
        const auto [z_lo, z_hi] = tile_z_[t];
        const Vec2& b = scene_.walls()[static_cast<std::size_t>(im.w.wall)].b;
        if (!reflection_region(im.w, b, grid_, z_lo, z_hi, hull_)) continue;
        add_candidates(im, hull_, slot, i0, j0, i1, j1, out);
      } else {
        add_candidates(im, im.region, slot, i0, j0, i1, j1, out);
      }
    }
    // Grouped by cell (counting sort); a tile without candidates (high satellites: most) only
    // needs the default pass below.
    const bool any = !candidates_.empty();
    if (any) {
      first_.fill(0);
      for (const TileCandidate& tc : candidates_) ++first_[static_cast<std::size_t>(tc.cell) + 1];
      for (std::size_t k = 0; k + 1 < first_.size(); ++k) first_[k + 1] += first_[k];
      by_cell_.resize(candidates_.size());
      std::array<int, kTile* kTile + 1> next = first_;
      for (const TileCandidate& tc : candidates_) {
        by_cell_[static_cast<std::size_t>(next[static_cast<std::size_t>(tc.cell)]++)] = tc;
      }
      leg1_ready_.assign(static_cast<std::size_t>(slots), 0);
      leg1_hint_.assign(static_cast<std::size_t>(slots), -1);
      if (leg1_.size() < static_cast<std::size_t>(slots))
        leg1_.resize(static_cast<std::size_t>(slots));
    }
    const Vec2 lo(grid_.x0 + i0 * grid_.spacing, grid_.y0 + j0 * grid_.spacing);
    const Vec2 hi(grid_.x0 + i1 * grid_.spacing, grid_.y0 + j1 * grid_.spacing);

    int direct_hint = -1;
    for (int j = j0; j <= j1; ++j) {
      const std::size_t row = static_cast<std::size_t>(j) * nx;
      const std::size_t k0 = out.at(s, row + i0), n = static_cast<std::size_t>(i1 - i0 + 1);
      // Every cell's answer without reflections first (one branch-free pass the compiler
      // vectorises); then only the cells with candidates or an uncertain direct path.
      std::uint8_t uncertain = 0;  // any cell of the row with an uncertain direct path
      {
        // (LOS = 0, BLOCKED = 3; Visible = 0: byte arithmetic without branches.)
        static_assert(static_cast<int>(SignalClass::LOS) == 0 &&
                      static_cast<int>(SignalClass::BLOCKED) == 3 &&
                      static_cast<int>(DirectState::Visible) == 0 &&
                      static_cast<int>(DirectState::Uncertain) == 1);
        auto* cls = reinterpret_cast<std::uint8_t*>(out.cls.data() + k0);
        const std::uint8_t* inside = out.inside.data() + row + i0;
        const auto* direct = reinterpret_cast<const std::uint8_t*>(direct_.data() + row + i0);
        for (std::size_t q = 0; q < n; ++q) {
          cls[q] = static_cast<std::uint8_t>(3 * ((inside[q] | direct[q]) != 0));
          uncertain |= static_cast<std::uint8_t>(direct[q] == 1);
        }
        std::fill_n(out.extra_path_m.data() + k0, n, std::numeric_limits<float>::quiet_NaN());
        std::fill_n(out.wall.data() + k0, n, -1);
      }
      if (!any && !uncertain) continue;  // the row's answers are those
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = row + i;
        const int local = (j - j0) * kTile + (i - i0);
        TileCandidate* first = nullptr;
        TileCandidate* last = nullptr;
        if (any) {
          first = by_cell_.data() + first_[static_cast<std::size_t>(local)];
          last = by_cell_.data() + first_[static_cast<std::size_t>(local) + 1];
        }
        if ((first == last && direct_[c] != DirectState::Uncertain) || out.inside[c]) continue;
        const std::size_t k = out.at(s, c);
        const Vec3 r = grid_.cell(i, j);
        bool direct = direct_[c] == DirectState::Visible;
        if (direct_[c] == DirectState::Uncertain)
          direct = scene_.segment_blocked(r, sat_, direct_hint) < 0;
        // This cell's candidates by increasing extra path (ties by wall, for determinism).
        if (last - first > 1) {
          std::sort(first, last, [](const TileCandidate& p, const TileCandidate& q) {
            return p.key < q.key || (p.key == q.key && p.slot < q.slot);
          });
        }
        const TileCandidate* found = nullptr;
        for (const TileCandidate* tc = first; tc != last && !found; ++tc) {
          if (legs_clear(*tc, r, begin, lo, hi)) found = tc;
        }
        if (found) {
          const WallImage& w = image(begin, found->slot).w;
          out.extra_path_m[k] = static_cast<float>(extra_path(w, r, sat_, distance_in_front(w, r)));
          out.wall[k] = w.wall;
        }
        out.cls[k] = direct ? (found ? SignalClass::MULTIPATH : SignalClass::LOS)
                            : (found ? SignalClass::NLOS : SignalClass::BLOCKED);
      }
    }
  }

  // Each cell of the tile in `region` (image im's, `slot` in the tile's list) whose reflection
  // point is on the face: a candidate (the exact image-method test, at the cell's height).
  // Inlined into trace_tile, whose clones are built per instruction set (hot_path.hpp): as a
  // call it runs the default build, 4-5 % slower on the flat raytrace bench (measured).
  template <class R>
  [[gnu::always_inline]] inline void add_candidates(const Image& im, const R& region, int slot,
                                                    int i0, int j0, int i1, int j1,
                                                    const GridResult& out) {
    const std::size_t nx = static_cast<std::size_t>(grid_.nx);
    const double z = grid_.z;
    // Most tiles are wholly inside or outside a region: row spans only where it crosses.
    const BoxSide side = region.everywhere
                             ? BoxSide::Inside
                             : box_side(region, Vec2(i0, j0), Vec2(i1, j1), kSpanMargin);
    if (side == BoxSide::Outside) return;
    for (int j = j0; j <= j1; ++j) {
      int a = i0, b = i1;
      if (side == BoxSide::Across) {
        quad_row_span(region, j, kSpanMargin, a, b);
        a = std::max(a, i0), b = std::min(b, i1);
      }
      for (int i = a; i <= b; ++i) {
        if (out.inside[static_cast<std::size_t>(j) * nx + i]) continue;
        double dr;
        // A quadrilateral is a planar layer's region: its cells' height is the layer's (no
        // look-up in the hot loop).
        const Vec3 r = std::is_same_v<R, Region>
                           ? Vec3(grid_.x0 + i * grid_.spacing, grid_.y0 + j * grid_.spacing, z)
                           : grid_.cell(i, j);
        if (on_face(im.w, r, dr)) {
          candidates_.push_back({im.w.ds * dr, (j - j0) * kTile + (i - i0), slot});
        }
      }
    }
  }

  Image& image(int begin, int slot) {
    return images_[static_cast<std::size_t>(tile_images_[static_cast<std::size_t>(begin + slot)])];
  }

  bool legs_clear(const TileCandidate& tc, const Vec3& r, int begin, const Vec2& lo,
                  const Vec2& hi) {
    Image& im = image(begin, tc.slot);
    double u;
    const Vec3 p = reflection_point(im.w, r, distance_in_front(im.w, r), u);
    if (!use_lists_) {
      return scene_.segment_blocked(r, leg1_end(r, p), fallback_hint_) < 0 &&
             scene_.segment_blocked(leg2_start(p, sat_), sat_, fallback_hint_) < 0;
    }
    // Both face rasters first (a lookup each); the exact tests only for what they leave open,
    // leg 2's first (its list is shared by every tile, and its shadow boxes leave few prisms).
    const DirectState leg2 = leg2_state(im, u, p.z());
    if (leg2 == DirectState::Blocked) return false;
    if (im.floor_hi > im.floor_lo) {
      // Receivers of this image at heights of their own (a layer over sloping ground): leg 1
      // through the scene's index. A leg is short (receiver to face), and a list over the
      // region's whole range of heights is not: on Kwun Tong (2 m) each leg's boxes at its own
      // height still held ~105 prisms of ~290, and a face raster of entry heights cost more
      // than it saved (docs/benchmarks.md, session 27).
      if (leg2 == DirectState::Uncertain && !leg2_clear(im, u, p)) return false;
      return scene_.segment_blocked(r, leg1_end(r, p),
                                    leg1_hint_[static_cast<std::size_t>(tc.slot)]) < 0;
    }
    const DirectState leg1 = leg1_state(im, u, p.z());
    if (leg1 == DirectState::Blocked) return false;
    if (leg2 == DirectState::Uncertain && !leg2_clear(im, u, p)) return false;
    if (leg1 == DirectState::Visible) return true;
    // Leg 1: the prisms whose layer box holds the receiver.
    near_.clear();
    for (const LayerBox& b : leg1_list(tc.slot, im, lo, hi)) {
      if (r.x() < b.lo.x() || r.x() > b.hi.x() || r.y() < b.lo.y() || r.y() > b.hi.y()) continue;
      near_.push_back(b.prism);
    }
    return near_.empty() ||
           scene_.segment_blocked_among(near_, r, leg1_end(r, p),
                                        leg1_hint_[static_cast<std::size_t>(tc.slot)]) < 0;
  }

  // What image im's face raster for a leg says at (u, h): Visible when no prism is listed for
  // the leg; built (over the face from `low` up) once the leg has had kFaceShadowAfter lookups
  // (`tests`), Uncertain until then.
  DirectState face_state(const Image& im, int& tests, std::optional<FaceShadow>& face, double low,
                         const std::vector<int>& prisms, const FaceLeg& light, double u, double h) {
    if (prisms.empty()) return DirectState::Visible;
    if (!face) {
      if (++tests < kFaceShadowAfter) return DirectState::Uncertain;
      const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
      face.emplace(scene_, w, light, low, prisms, im.drop_behind ? kBehindM : 0.0);
    }
    return face->at(u, h);
  }

  DirectState leg2_state(Image& im, double u, double h) {
    const std::vector<int>& prisms = leg2_list(im).prisms;
    Leg2Work& work = *im.leg2;
    return face_state(im, work.tests, work.face, work.low, prisms, FaceLeg{sat_}, u, h);
  }

  // (Only for images whose receivers are at one height: legs_clear.)
  DirectState leg1_state(Image& im, double u, double h) {
    const std::vector<int>& prisms = image_leg1_list(im).prisms;
    if (prisms.empty()) return DirectState::Visible;
    const Wall& w = scene_.walls()[static_cast<std::size_t>(im.w.wall)];
    return face_state(im, im.leg1_face.tests, im.leg1_face.face, std::max(w.base, im.floor_lo),
                      prisms, FaceLeg{im.w.mirrored, true, im.floor_lo}, u, h);
  }

  // Leg 2 of the reflection at p (at u along image im's face), exactly: the prisms whose
  // shadow box holds the point.
  bool leg2_clear(Image& im, double u, const Vec3& p) {
    const double h = p.z();
    near_.clear();
    for (const ShadowBox& b : leg2_list(im).boxes) {
      if (u < b.u0 || u > b.u1 || h < b.h0 || h > b.h1) continue;
      near_.push_back(b.prism);
    }
    int no_hint = -1;  // the last blocker is seldom near the next P: no hint
    return near_.empty() ||
           scene_.segment_blocked_among(near_, leg2_start(p, sat_), sat_, no_hint) < 0;
  }

  const Scene& scene_;
  const GridLayer& grid_;
  const Vec3 sat_;
  const int tiles_x_, tiles_y_;
  const bool sloping_;  // cells at their own heights (grid.heights), between grid.z and z_top_
  const double z_top_;
  const bool use_lists_;
  std::vector<DirectState>& direct_;
  SatelliteMemo* memo_;
  std::vector<Image> images_;
  std::vector<int> tile_begin_, tile_images_;      // per tile: indices into images_
  std::vector<std::pair<double, double>> tile_z_;  // sloping: per tile, lowest and highest cell
  std::vector<HullRegion> hulls_;                  // sloping: the images' regions (Image::hull)
  HullRegion hull_;                                // sloping: scratch (a wall's region on a tile)
  // Per tile (reused): candidates, grouped by cell; leg-1 lists and hints per slot.
  std::vector<TileCandidate> candidates_, by_cell_;
  std::array<int, kTile * kTile + 1> first_{};
  std::vector<std::vector<LayerBox>> leg1_;
  std::vector<char> leg1_ready_;
  std::vector<int> leg1_hint_;
  int fallback_hint_ = -1;
  std::vector<int> near_;  // scratch: the prisms a leg's exact test gets
};

}  // namespace

CANYON_HOT void trace_satellite(const Scene& scene, const GridLayer& grid, const Vec3& sat,
                                std::size_t s, GridResult& out, SatelliteMemo* memo) {
  thread_local std::vector<DirectState> direct;
  SatelliteTracer(scene, grid, sat, direct, memo).run(s, out);
}

}  // namespace canyon::raytrace::detail
