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
#include <span>
#include <vector>

#include "hot_path.hpp"
#include "shadow_raster.hpp"

namespace canyon::raytrace::detail {

// Scanline fill of one polygon (rings in grid units: cell (i, j) centred at (i, j)) into
// `state`, even-odd over its rings; `eps` is the margin in grid units.
class Rasteriser {
 public:
  Rasteriser(std::vector<DirectState>& state, int nx, int ny, double eps) {
    target(state, nx, ny, eps);
  }
  Rasteriser() = default;  // target() before the first fill
  // Fill into `state` (nx x ny cells, margin eps) from now on. A rasteriser kept from one
  // raster to the next keeps its scratch storage: no allocation per raster.
  void target(std::vector<DirectState>& state, int nx, int ny, double eps) {
    state_ = &state, nx_ = nx, ny_ = ny, eps_ = eps;
  }
  // The same for fill_into only (no state raster of its own).
  void target(int nx, int ny, double eps) { state_ = nullptr, nx_ = nx, ny_ = ny, eps_ = eps; }

  // `inside`: the state the polygon's interior gets (Uncertain for a polygon that may not be a
  // real shadow).
  CANYON_HOT void fill(std::span<const std::vector<Vec2>> rings,
                       DirectState inside = DirectState::Blocked) {
    StateSink sink{state_->data(), nx_};
    fill_into(rings, inside, sink);
  }

  // The same scanlines, each run of cells handed to `sink(j, i0, i1, state)` (row j, columns
  // i0..i1, at least `state`) instead of raising a state raster: for rasters that keep more than
  // a state per cell (exit_height_raster.hpp).
  template <class Sink>
  CANYON_HOT void fill_into(std::span<const std::vector<Vec2>> rings, DirectState inside,
                            Sink& sink) {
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
    if (j0 > j1) return;
    // Each edge's slope and margin once (a polygon spans many rows); the rows within the
    // margin of a vertex, where crossings are ambiguous: the whole row of this polygon is left
    // to the exact test there.
    edges_.clear();
    vertex_rows_.clear();
    for (const auto& ring : rings) {
      const std::size_t n = ring.size();
      for (std::size_t k = 0, p = n - 1; k < n; p = k++) {
        const Vec2& a = ring[p];
        const Vec2& b = ring[k];
        const int r0 = static_cast<int>(std::ceil(b.y() - eps_));
        const int r1 = static_cast<int>(std::floor(std::min(b.y() + eps_, 1e9)));
        for (int r = std::max(r0, j0); r <= std::min(r1, j1); ++r) vertex_rows_.push_back(r);
        if (a.y() == b.y()) continue;  // crosses no row off its vertices' rows
        const double k_x = (b.x() - a.x()) / (b.y() - a.y());
        // The margin measured along the row: eps across the edge is eps * (1 + |dx / dy|)
        // along it (a conservative bound for shallow edges).
        edges_.push_back({a.x(), a.y(), b.y(), k_x, eps_ * (1.0 + std::abs(k_x))});
      }
    }
    std::sort(vertex_rows_.begin(), vertex_rows_.end());
    auto next_vertex_row = vertex_rows_.begin();
    for (int j = j0; j <= j1; ++j) {
      while (next_vertex_row != vertex_rows_.end() && *next_vertex_row < j) ++next_vertex_row;
      if (next_vertex_row != vertex_rows_.end() && *next_vertex_row == j) {
        mark(x_lo - eps_, x_hi + eps_, DirectState::Uncertain, j, sink);
      } else {
        row(j, sink);
      }
    }
  }

  // Every cell whose centre is in [x0, x1] x [y0, y1] gets at least Uncertain.
  CANYON_HOT void mark_uncertain(double x0, double x1, double y0, double y1) {
    const int j0 = std::max(0, static_cast<int>(std::ceil(y0)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor(std::min(y1, 1e9))));
    StateSink sink{state_->data(), nx_};
    for (int j = j0; j <= j1; ++j) mark(x0, x1, DirectState::Uncertain, j, sink);
  }

 private:
  struct Edge {
    double ax, ay, by, k, half_width;  // from (ax, ay) to height by; dx/dy; margin along a row
  };
  struct Crossing {
    double x, half_width;  // grid units
  };

  // Raises the states of a state raster.
  struct StateSink {
    DirectState* state;
    int nx;
    void operator()(int j, int i0, int i1, DirectState s) const {
      DirectState* out = state + static_cast<std::size_t>(j) * static_cast<std::size_t>(nx);
      for (int i = i0; i <= i1; ++i) out[i] = std::max(out[i], s);
    }
  };

  // Row j, which no vertex is near: where the edges cross it, even-odd.
  template <class Sink>
  CANYON_HOT void row(int j, Sink& sink) {
    const double y = j;
    crossings_.clear();
    for (const Edge& e : edges_) {
      if ((e.ay < y) == (e.by < y)) continue;
      crossings_.push_back({e.ax + (y - e.ay) * e.k, e.half_width});
    }
    // Insertion sort: a row crosses few edges (two for a convex polygon).
    for (std::size_t k = 1; k < crossings_.size(); ++k) {
      const Crossing c = crossings_[k];
      std::size_t m = k;
      for (; m > 0 && crossings_[m - 1].x > c.x; --m) crossings_[m] = crossings_[m - 1];
      crossings_[m] = c;
    }
    for (const Crossing& c : crossings_) {
      mark(c.x - c.half_width, c.x + c.half_width, DirectState::Uncertain, j, sink);
    }
    for (std::size_t k = 0; k + 1 < crossings_.size(); k += 2) {
      mark(crossings_[k].x + crossings_[k].half_width,
           crossings_[k + 1].x - crossings_[k + 1].half_width, inside_, j, sink,
           /*open=*/true);
    }
  }

  // Cells of row j whose centre lies in [lo, hi] (in (lo, hi) when `open`) get at least `s`.
  template <class Sink>
  void mark(double lo, double hi, DirectState s, int j, Sink& sink, bool open = false) {
    if (!(lo <= hi)) return;
    int i0 = static_cast<int>(std::max(-1.0, std::ceil(lo)));
    int i1 = static_cast<int>(std::min(static_cast<double>(nx_), std::floor(hi)));
    if (open) {
      if (i0 == lo) ++i0;
      if (i1 == hi) --i1;
    }
    i0 = std::max(i0, 0);
    i1 = std::min(i1, nx_ - 1);
    if (i0 <= i1) sink(j, i0, i1, s);
  }

  std::vector<DirectState>* state_ = nullptr;
  int nx_ = 0, ny_ = 0;
  double eps_ = 0;
  DirectState inside_ = DirectState::Blocked;
  std::vector<Edge> edges_;
  std::vector<int> vertex_rows_;
  std::vector<Crossing> crossings_;
};

}  // namespace canyon::raytrace::detail
