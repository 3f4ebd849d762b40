#pragma once
// Scanline fill of polygons into a raster of states, with a margin (private to libs/raytrace).
// Cell (i, j) is centred at (i, j) in the raster's units. A cell whose centre is inside a
// polygon and farther than the margin from its edges (measured along the row, widened for
// shallow edges) gets Blocked; a cell within the margin of an edge, or on a row within the
// margin of a vertex, gets at least Uncertain; the others keep their state (states only rise:
// Visible < Uncertain < Blocked, so filling several polygons gives their union).
//
// With a margin of half a cell (plus rounding), no edge passes through a cell that is not
// Uncertain: such a cell is wholly inside or wholly outside the polygon.

#include <algorithm>
#include <cmath>
#include <vector>

#include "shadow_raster.hpp"

namespace canyon::raytrace::detail {

// Scanline fill of one polygon (rings in grid units: cell (i, j) centred at (i, j)) into
// `state`, even-odd over its rings; `eps` is the margin in grid units.
class Rasteriser {
 public:
  Rasteriser(std::vector<DirectState>& state, int nx, int ny, double eps)
      : state_(state), nx_(nx), ny_(ny), eps_(eps) {}

  // `inside`: the state the polygon's interior gets (Uncertain for a polygon that may not be a
  // real shadow).
  void fill(const std::vector<std::vector<Vec2>>& rings,
            DirectState inside = DirectState::Blocked) {
    inside_ = inside;
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (const auto& ring : rings) {
      for (const Vec2& v : ring) {
        x_lo = std::min(x_lo, v.x()), x_hi = std::max(x_hi, v.x());
        y_lo = std::min(y_lo, v.y()), y_hi = std::max(y_hi, v.y());
      }
    }
    if (x_hi < -eps_ || x_lo > nx_ - 1 + eps_) return;
    const int j0 = std::max(0, static_cast<int>(std::ceil(y_lo - eps_)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor(y_hi + eps_)));
    for (int j = j0; j <= j1; ++j) row(rings, j, x_lo, x_hi);
  }

  // Every cell whose centre is in [x0, x1] x [y0, y1] gets at least Uncertain.
  void mark_uncertain(double x0, double x1, double y0, double y1) {
    const int j0 = std::max(0, static_cast<int>(std::ceil(y0)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor(std::min(y1, 1e9))));
    for (int j = j0; j <= j1; ++j) mark(x0, x1, DirectState::Uncertain, j);
  }

 private:
  struct Crossing {
    double x, half_width;  // grid units
  };

  void row(const std::vector<std::vector<Vec2>>& rings, int j, double x_lo, double x_hi) {
    const double y = j;
    crossings_.clear();
    for (const auto& ring : rings) {
      const std::size_t n = ring.size();
      for (std::size_t k = 0, p = n - 1; k < n; p = k++) {
        const Vec2& a = ring[p];
        const Vec2& b = ring[k];
        // A vertex on (or within the margin of) the row's line: crossings there are ambiguous,
        // so the whole row of this polygon is left to the exact test.
        if (std::abs(b.y() - y) <= eps_) {
          mark(x_lo - eps_, x_hi + eps_, DirectState::Uncertain, j);
          return;
        }
        if ((a.y() < y) == (b.y() < y)) continue;
        const double dy = b.y() - a.y(), dx = b.x() - a.x();
        const double x = a.x() + (y - a.y()) * dx / dy;
        // The margin measured along the row: eps across the edge is eps * (1 + |dx / dy|)
        // along it (a conservative bound for shallow edges).
        crossings_.push_back({x, eps_ * (1.0 + std::abs(dx / dy))});
      }
    }
    std::sort(crossings_.begin(), crossings_.end(),
              [](const Crossing& p, const Crossing& q) { return p.x < q.x; });
    for (const Crossing& c : crossings_) {
      mark(c.x - c.half_width, c.x + c.half_width, DirectState::Uncertain, j);
    }
    for (std::size_t k = 0; k + 1 < crossings_.size(); k += 2) {
      mark(crossings_[k].x + crossings_[k].half_width,
           crossings_[k + 1].x - crossings_[k + 1].half_width, inside_, j,
           /*open=*/true);
    }
  }

  // Cells of row j whose centre lies in [lo, hi] (in (lo, hi) when `open`) get at least `s`.
  void mark(double lo, double hi, DirectState s, int j, bool open = false) {
    if (!(lo <= hi)) return;
    int i0 = static_cast<int>(std::max(-1.0, std::ceil(lo)));
    int i1 = static_cast<int>(std::min(static_cast<double>(nx_), std::floor(hi)));
    if (open) {
      if (i0 == lo) ++i0;
      if (i1 == hi) --i1;
    }
    i0 = std::max(i0, 0);
    i1 = std::min(i1, nx_ - 1);
    DirectState* out = state_.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_);
    for (int i = i0; i <= i1; ++i) out[i] = std::max(out[i], s);
  }

  std::vector<DirectState>& state_;
  int nx_, ny_;
  double eps_;
  DirectState inside_ = DirectState::Blocked;
  std::vector<Crossing> crossings_;
};

}  // namespace canyon::raytrace::detail
