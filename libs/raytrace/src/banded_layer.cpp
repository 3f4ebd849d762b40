#include "canyon/raytrace/banded_layer.hpp"

#include <algorithm>
#include <cmath>

namespace canyon::raytrace {

Banding band_cells(const std::vector<double>& cell_z, double band_m) {
  Banding b;
  if (cell_z.empty()) return b;
  const double lo = *std::min_element(cell_z.begin(), cell_z.end());
  std::vector<long> index(cell_z.size());
  long max_k = 0;
  for (std::size_t c = 0; c < cell_z.size(); ++c) {
    index[c] = std::lround((cell_z[c] - lo) / band_m);
    max_k = std::max(max_k, index[c]);
  }
  // Only the bands that have cells, numbered in ascending elevation.
  std::vector<int> number(static_cast<std::size_t>(max_k) + 1, -1);
  for (long k : index) number[static_cast<std::size_t>(k)] = 0;
  for (std::size_t k = 0; k < number.size(); ++k) {
    if (number[k] < 0) continue;
    number[k] = static_cast<int>(b.band_z.size());
    // The lowest band is the lowest elevation itself: a flat layer keeps its exact z.
    b.band_z.push_back(lo + static_cast<double>(k) * band_m);
  }
  b.band_of_cell.resize(cell_z.size());
  for (std::size_t c = 0; c < cell_z.size(); ++c)
    b.band_of_cell[c] = number[static_cast<std::size_t>(index[c])];
  return b;
}

namespace {

// Bounding rectangles of one band's cells within square blocks of `block` cells.
std::vector<CellRect> block_rects(const GridLayer& grid, const Banding& banding, int band,
                                  int block) {
  const int bx = (grid.nx + block - 1) / block, by = (grid.ny + block - 1) / block;
  std::vector<CellRect> r(static_cast<std::size_t>(bx) * static_cast<std::size_t>(by),
                          CellRect{grid.nx, grid.ny, -1, -1});
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                            static_cast<std::size_t>(i);
      if (banding.band_of_cell[c] != band) continue;
      CellRect& q = r[static_cast<std::size_t>(j / block) * static_cast<std::size_t>(bx) +
                      static_cast<std::size_t>(i / block)];
      q.i0 = std::min(q.i0, i), q.i1 = std::max(q.i1, i);
      q.j0 = std::min(q.j0, j), q.j1 = std::max(q.j1, j);
    }
  }
  r.erase(std::remove_if(r.begin(), r.end(), [](const CellRect& q) { return q.i1 < 0; }), r.end());
  return r;
}

double traced_cells(const std::vector<CellRect>& rects) {
  double a = 0;
  for (const CellRect& q : rects) a += double(q.i1 - q.i0 + 1) * double(q.j1 - q.j0 + 1);
  return a;
}

}  // namespace

std::vector<CellRect> band_rectangles(const GridLayer& grid, const Banding& banding, int band,
                                      double call_cost_cells) {
  // A band of a slope is a strip: its bounding rectangle over the whole layer can be most of
  // the layer, so every band would trace every cell. Blocks bound the waste to the strip's
  // width within each block, at the price of one engine call per block (a call costs about
  // `call_cost_cells` cells of tracing: the per-satellite set-up over the scene's walls).
  // Pick the block size with the least estimated cost; the answer is the same for any.
  std::vector<CellRect> best;
  double best_cost = 0;
  for (int block : {std::max(grid.nx, grid.ny), 64, 32, 16}) {
    std::vector<CellRect> r = block_rects(grid, banding, band, block);
    const double cost = traced_cells(r) + call_cost_cells * static_cast<double>(r.size());
    if (best.empty() || cost < best_cost) best = std::move(r), best_cost = cost;
  }
  return best;
}

void trace_banded(const Engine& engine, const GridLayer& grid, const Banding& banding,
                  const std::vector<Vec3>& sats, GridResult& out, GridResult& scratch,
                  const std::vector<std::vector<CellRect>>& rects) {
  if (banding.band_z.size() == 1) {
    GridLayer g = grid;
    g.z = banding.band_z.front();
    engine.trace_grid(g, sats, out);
    return;
  }
  const std::size_t cells = grid.size();
  out.resize(cells, sats.size());
  out.inside.assign(cells, 0);
  out.inside_of = {};
  // Bands in ascending elevation (band_cells numbers them so) sharing one memo: the work of a
  // wall's reflections towards a satellite done for a lower band serves the higher ones.
  std::unique_ptr<TraceMemo> memo;
  for (std::size_t b = 0; b < banding.band_z.size(); ++b) {
    for (const CellRect& q : rects[b]) {
      GridLayer sub;
      sub.spacing = grid.spacing;
      sub.x0 = grid.x0 + q.i0 * grid.spacing;
      sub.y0 = grid.y0 + q.j0 * grid.spacing;
      sub.nx = q.i1 - q.i0 + 1;
      sub.ny = q.j1 - q.j0 + 1;
      sub.z = banding.band_z[b];
      engine.trace_grid(sub, sats, scratch, memo);
      for (int j = q.j0; j <= q.j1; ++j) {
        for (int i = q.i0; i <= q.i1; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx) +
                                static_cast<std::size_t>(i);
          if (static_cast<std::size_t>(banding.band_of_cell[c]) != b) continue;
          const std::size_t sc =
              static_cast<std::size_t>(j - q.j0) * static_cast<std::size_t>(sub.nx) +
              static_cast<std::size_t>(i - q.i0);
          out.inside[c] = scratch.inside[sc];
          for (std::size_t s = 0; s < sats.size(); ++s) {
            out.cls[out.at(s, c)] = scratch.cls[scratch.at(s, sc)];
            out.extra_path_m[out.at(s, c)] = scratch.extra_path_m[scratch.at(s, sc)];
            out.wall[out.at(s, c)] = scratch.wall[scratch.at(s, sc)];
          }
        }
      }
    }
  }
}

std::vector<std::vector<CellRect>> banding_rectangles(const GridLayer& grid,
                                                      const Banding& banding) {
  // Measured (docs/benchmarks.md, "Bands that share their work"): since the bands share their
  // leg-2 work through the engine's memo a call costs less, and 500 cells per call is among the
  // fastest of 0-4,000 on both Kwun Tong (1 m) and Shibuya (2 m); 2,000 was before the memo.
  constexpr double kCallCostCells = 500.0;
  std::vector<std::vector<CellRect>> rects;
  for (std::size_t b = 0; b < banding.band_z.size(); ++b)
    rects.push_back(band_rectangles(grid, banding, static_cast<int>(b), kCallCostCells));
  return rects;
}

void trace_banded(const Engine& engine, const GridLayer& grid, const Banding& banding,
                  const std::vector<Vec3>& sats, GridResult& out, GridResult& scratch) {
  trace_banded(engine, grid, banding, sats, out, scratch, banding_rectangles(grid, banding));
}

}  // namespace canyon::raytrace
