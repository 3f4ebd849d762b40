#include "exit_height_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "central_projection.hpp"
#include "hot_path.hpp"
#include "scanline_raster.hpp"
#include "shadow_reach.hpp"

namespace canyon::raytrace::detail {
namespace {

// Rounding room, as the plane raster's (shadow_raster.cpp): in position (squares are filled
// with half a square plus this) and in height (a receiver this close to a bound is Uncertain).
// The projections and heights here are computed to ~1e-9 m.
constexpr double kMarginM = 1e-5;
constexpr double kHeightMarginM = 1e-5;
constexpr double kNone = -std::numeric_limits<double>::infinity();

// The exit-height bounds of a raster of squares (square (i, j) centred at (x0 + i s, y0 + j s)
// on the plane z0), raised face by face, and the lowest and highest receiver whose Q falls in
// each square. A face matters to a square only while the square is open (some receiver in it
// is not yet certainly blocked: lo < z_max + margin) and only if it reaches the lowest of its
// receivers (top >= z_min - margin: a face lower than every receiver there neither blocks one
// nor can make the Visible answer wrong). The other squares skip the face's heights: most of a
// hilly layer's fills are terrain walls under shadows already settled.
struct HeightBounds {
  double x0 = 0, y0 = 0, s = 1, z0 = 0;
  int nx = 0, ny = 0;
  // One square's bounds together: a fill reads and writes all four of one square at once.
  struct Square {
    double lo = kNone, hi = kNone;  // the exit-height bounds raised so far
    // A square without receivers is never open (z_max = -inf).
    double z_min = std::numeric_limits<double>::infinity(), z_max = kNone;
  };
  std::vector<Square> sq;
  // The lowest receiver of each block of kCoarse x kCoarse squares: a prism lower than every
  // receiver of the blocks its shadow's box covers is open in none of its squares (`open`'s
  // second condition), so it is skipped before any fill.
  static constexpr int kCoarse = 8;
  int cnx = 0, cny = 0;
  std::vector<double> coarse_z_min;
  void coarsen() {
    cnx = (nx + kCoarse - 1) / kCoarse, cny = (ny + kCoarse - 1) / kCoarse;
    coarse_z_min.assign(static_cast<std::size_t>(cnx) * static_cast<std::size_t>(cny),
                        std::numeric_limits<double>::infinity());
    for (int j = 0; j < ny; ++j) {
      double* row = coarse_z_min.data() + static_cast<std::size_t>(j / kCoarse) * cnx;
      for (int i = 0; i < nx; ++i)
        row[i / kCoarse] = std::min(row[i / kCoarse], sq[at(i, j)].z_min);
    }
  }
  // Whether a face of height `top` can be open in a square of the box [lo, hi] (metres, on
  // the plane z0), widened by a square for the fills' margins.
  bool any_open(const Vec2& box_lo, const Vec2& box_hi, double top) const {
    const auto block = [&](double v, double origin, int n, int cn) {
      const int square = std::clamp(static_cast<int>(std::floor((v - origin) / s + 0.5)), 0, n - 1);
      return std::min(square / kCoarse, cn - 1);
    };
    const int i0 = block(box_lo.x() - s, x0, nx, cnx), i1 = block(box_hi.x() + s, x0, nx, cnx);
    const int j0 = block(box_lo.y() - s, y0, ny, cny), j1 = block(box_hi.y() + s, y0, ny, cny);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        if (top >= coarse_z_min[static_cast<std::size_t>(j) * cnx + i] - kHeightMarginM)
          return true;
      }
    }
    return false;
  }
  bool open(std::size_t k, double top) const {
    const Square& q = sq[k];
    return q.lo < q.z_max + kHeightMarginM && top >= q.z_min - kHeightMarginM;
  }
  std::size_t at(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  }
};

// A face of constant exit height (a roof at `top`).
struct RoofSink {
  HeightBounds& b;
  double top;
  void operator()(int j, int i0, int i1, DirectState st) const {
    for (int i = i0; i <= i1; ++i) {
      const std::size_t k = b.at(i, j);
      if (!b.open(k, top)) continue;
      HeightBounds::Square& q = b.sq[k];
      q.hi = std::max(q.hi, top);
      if (st == DirectState::Blocked) q.lo = std::max(q.lo, top);
    }
  }
};

// A wall facing S (foot a, outward normal n, top): the height where the line from S through
// a point Q of the plane z0 meets the wall's plane. That height depends on Q only through
// u = Q.n, and falls as u grows (t = (a.n - u) / (S.n - u) with S.n > a.n for a wall facing
// S, and S.n > u for every Q: the satellite is thousands of kilometres out), so over a square it is
// highest at the corner of least u and lowest at the corner of most u: two evaluations per square
// instead of its four corners.
struct WallSink {
  HeightBounds& b;
  Vec2 a, n;
  Vec3 sat;
  double top;
  double height_at(double x, double y) const {
    const Vec2 q(x, y);
    const double t = (a - q).dot(n) / (sat.head<2>() - q).dot(n);
    return b.z0 + t * (sat.z() - b.z0);
  }
  void operator()(int j, int i0, int i1, DirectState st) const {
    // From a square's centre, (hx, hy) squares to its corner of most u (the signs of n), and
    // back to that of least u.
    const double hx = n.x() >= 0 ? 0.5 : -0.5, hy = n.y() >= 0 ? 0.5 : -0.5;
    const double y_highest = b.y0 + (j - hy) * b.s, y_lowest = b.y0 + (j + hy) * b.s;
    for (int i = i0; i <= i1; ++i) {
      const std::size_t k = b.at(i, j);
      if (!b.open(k, top)) continue;
      const double highest = height_at(b.x0 + (i - hx) * b.s, y_highest);
      HeightBounds::Square& q = b.sq[k];
      q.hi = std::max(q.hi, std::min(highest, top));
      if (st == DirectState::Blocked)
        q.lo = std::max(q.lo, height_at(b.x0 + (i + hx) * b.s, y_lowest));
    }
  }
};

// Where the line from `sat` through receiver (x, y) at height z meets the plane z0.
Vec2 foot_on_floor(const Vec2& x, double z, const Vec3& sat, double z0) {
  return project_onto_level(x, z, sat, z0);
}

}  // namespace

CANYON_HOT void direct_states_at_heights(const Scene& scene, const GridLayer& grid, const Vec3& sat,
                                         std::vector<DirectState>& state) {
  const double z0 = grid.z;
  if (!(sat.z() - std::max(grid.top_z(), scene.max_top()) > 1e3)) {
    state.assign(grid.size(), DirectState::Uncertain);
    return;
  }
  // The squares: over the box of the receivers' feet Q on the plane z0.
  thread_local std::vector<Vec2> feet;
  feet.resize(grid.size());
  Vec2 q_lo(1e300, 1e300), q_hi(-1e300, -1e300);
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const Vec3 r = grid.cell(i, j);
      const Vec2 q = foot_on_floor(r.head<2>(), r.z(), sat, z0);
      feet[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
           static_cast<std::size_t>(i)] = q;
      q_lo = q_lo.cwiseMin(q), q_hi = q_hi.cwiseMax(q);
    }
  }
  // The feet spread by the layer's relief times cot(elevation) away from the satellite: near
  // the horizon over steep ground that is tens of kilometres. Past kMaxSquares (32 B each, per
  // thread) the exact test decides every receiver of this satellite instead: the same answers,
  // slower, and only for satellites within a degree or so of the horizon.
  constexpr double kMaxSquares = 8.0e6;
  const double nx = std::ceil((q_hi.x() - q_lo.x()) / grid.spacing) + 1;
  const double ny = std::ceil((q_hi.y() - q_lo.y()) / grid.spacing) + 1;
  if (!(nx * ny <= std::max(kMaxSquares, 4.0 * static_cast<double>(grid.size())))) {
    state.assign(grid.size(), DirectState::Uncertain);
    return;
  }
  thread_local HeightBounds b;
  b.x0 = q_lo.x(), b.y0 = q_lo.y(), b.s = grid.spacing, b.z0 = z0;
  b.nx = static_cast<int>(nx);
  b.ny = static_cast<int>(ny);
  const std::size_t squares = static_cast<std::size_t>(b.nx) * static_cast<std::size_t>(b.ny);
  b.sq.assign(squares, HeightBounds::Square{});
  thread_local std::vector<std::size_t> square_of;
  square_of.resize(grid.size());
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                            static_cast<std::size_t>(i);
      const Vec2& q = feet[c];
      // The nearest square: q >= (x0, y0), so truncating adds a half without lround's call.
      const int qi = std::min(static_cast<int>((q.x() - b.x0) / b.s + 0.5), b.nx - 1);
      const int qj = std::min(static_cast<int>((q.y() - b.y0) / b.s + 0.5), b.ny - 1);
      const std::size_t k = b.at(qi, qj);
      square_of[c] = k;
      const double z = grid.height(i, j);
      HeightBounds::Square& square = b.sq[k];
      square.z_min = std::min(square.z_min, z), square.z_max = std::max(square.z_max, z);
    }
  }
  b.coarsen();

  // The squares' centres as a planar layer: what the sweep and the reach are taken over (every
  // Q is inside its rectangle).
  GridLayer floor;
  floor.x0 = b.x0, floor.y0 = b.y0, floor.spacing = b.s, floor.nx = b.nx, floor.ny = b.ny;
  floor.z = z0;
  thread_local Rasteriser raster;
  raster.target(b.nx, b.ny, 0.5 + kMarginM / grid.spacing);
  const auto project = [&](const Vec2& x, double h) {
    const Vec2 r = project_onto_level(x, h, sat, z0);
    return Vec2((r.x() - b.x0) / b.s, (r.y() - b.y0) / b.s);
  };
  const ShadowReach reach(floor, sat, scene.max_top());
  thread_local std::vector<std::vector<Vec2>> shape;
  for (int k : prisms_in_sweep(scene, floor, sat)) {
    const Prism& p = scene.prisms()[static_cast<std::size_t>(k)];
    if (p.top < z0) continue;  // wholly below every receiver
    if (!reach.may_reach(p.min, p.max, p.top)) continue;
    {
      // The box of the prism's shadow: the projection is affine in the point for a fixed
      // height, so it maps the footprint's box onto the box of the projected vertices.
      Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
      for (double h : {std::max(p.base, z0), p.top}) {
        const Vec2 a = project_onto_level(p.min, h, sat, z0);
        const Vec2 c = project_onto_level(p.max, h, sat, z0);
        lo = lo.cwiseMin(a.cwiseMin(c)), hi = hi.cwiseMax(a.cwiseMax(c));
      }
      if (!b.any_open(lo, hi, p.top)) continue;
    }
    shape.resize(p.rings.size());
    for (std::size_t r = 0; r < p.rings.size(); ++r) {
      shape[r].clear();
      for (const Vec2& v : p.rings[r]) shape[r].push_back(project(v, p.top));
    }
    RoofSink roof{b, p.top};
    raster.fill_into({shape.data(), p.rings.size()}, DirectState::Blocked, roof);
    shape.resize(1);
    shape[0].resize(4);
    for (const Wall& w : scene.walls_of(k)) {
      if (w.top < z0) continue;
      if (!reach.may_reach(w.a, w.b, w.top, 0)) continue;
      if (!((sat.head<2>() - w.a).dot(w.normal) > 0)) continue;  // faces away (or edge-on)
      // Below the top of a terrain block sharing its face, the line from Q goes on into that
      // block and leaves it higher up: that part of the wall never gives the exit height.
      const double low = std::max({w.base, z0, scene.shared_to(w)});
      if (!(low < w.top)) continue;
      shape[0][0] = project(w.a, low);
      shape[0][1] = project(w.b, low);
      shape[0][2] = project(w.b, w.top);
      shape[0][3] = project(w.a, w.top);
      WallSink wall{b, w.a, w.normal, sat, w.top};
      raster.fill_into({shape.data(), 1}, DirectState::Blocked, wall);
    }
  }

  state.resize(grid.size());
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                            static_cast<std::size_t>(i);
      const std::size_t k = square_of[c];
      const double z = grid.height(i, j);
      DirectState s = DirectState::Uncertain;
      if (z > b.sq[k].hi + kHeightMarginM)
        s = DirectState::Visible;
      else if (z <= b.sq[k].lo - kHeightMarginM)
        s = DirectState::Blocked;
      state[c] = s;
    }
  }
}

}  // namespace canyon::raytrace::detail
