#include "unit_predictor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "canyon/predict/cell_statistics.hpp"

namespace canyon::map {

namespace {

// Every epoch of the slot: trace the layer, then the per-cell prediction (libs/predict) of
// every cell, accumulated into the cell's statistics. `inside` marks cells in a building.
void accumulate_epochs(const MapInputs& in, const TileScene& ts, const raytrace::GridLayer& grid,
                       const UnitRef& u, std::vector<predict::CellStatistics>& stats,
                       std::vector<std::uint8_t>& inside, UnitResult& out) {
  const std::size_t cells = grid.size();
  const long ncells = static_cast<long>(cells);
  raytrace::GridResult r;  // one result for every epoch: its storage is reused
  for (const EpochSky& e : in.epochs(u.slot)) {
    out.pairs += static_cast<double>(e.scene.size()) * static_cast<double>(cells);
    ts.engine().trace_grid(grid, e.scene, r);
    const predict::EpochModel& model = *e.model;
#pragma omp parallel
    {
      predict::EpochModel::Scratch scratch;
#pragma omp for schedule(static)
      for (long c = 0; c < ncells; ++c) {
        const auto cell = static_cast<std::size_t>(c);
        if (r.inside[cell]) {
          inside[cell] = 1;
          continue;
        }
        stats[cell].add(model.predict(&r.cls[cell], &r.extra_path_m[cell], r.cells, scratch));
      }
    }
  }
}

}  // namespace

UnitResult predict_unit(const MapInputs& in, const MapLayout& layout, const TileScene& ts,
                        const UnitRef& u, city::ContactMethod cp_method) {
  const Tile& tile = layout.tiles()[static_cast<std::size_t>(u.tile)];
  const double z = in.layer_z(u.height);
  const raytrace::GridLayer grid = layout.layer(tile, z);
  const std::size_t cells = grid.size();
  const long ncells = static_cast<long>(cells);

  // Per-cell statistics over the slot's epochs, in grid order (row j from the south).
  std::vector<predict::CellStatistics> stats(cells);
  std::vector<std::uint8_t> inside(cells, 0);
  UnitResult out;
  accumulate_epochs(in, ts, grid, u, stats, inside, out);

  // Contact points at the worst error radius. The radius is capped at the halo: walls farther
  // than that are not in the tile's scene, and an untiled run applies the same cap.
  const city::ContactPointIndex cp_index(ts.model(), z);
  const double cap = in.halo_m();
  out.cols = grid.nx;
  out.rows = grid.ny;
  for (auto* v : {&out.error_max_m, &out.error_mean_m, &out.cp, &out.n_sats_used, &out.hdop})
    v->assign(cells, kNoData);
  out.mask.assign(cells, 0);
  const int nepochs = static_cast<int>(in.epochs(u.slot).size());
  long obstacles = 0, nofix = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : obstacles, nofix)
  for (long c = 0; c < ncells; ++c) {
    const auto cell = static_cast<std::size_t>(c);
    const int i = static_cast<int>(c % grid.nx), j = static_cast<int>(c / grid.nx);
    const std::size_t o =
        static_cast<std::size_t>(grid.ny - 1 - j) * static_cast<std::size_t>(grid.nx) +
        static_cast<std::size_t>(i);
    const predict::CellStatistics& st = stats[cell];
    if (inside[cell]) {
      out.mask[o] = kObstacle;
      ++obstacles;
      continue;
    }
    if (st.fixes == 0) {
      out.mask[o] = kNoFix;
      ++nofix;
      continue;
    }
    if (st.fixes < nepochs) out.mask[o] = kNoFixSome;
    out.error_max_m[o] = st.worst;
    out.error_mean_m[o] = st.mean();
    out.n_sats_used[o] = st.min_used;
    out.hdop[o] = st.max_hdop;
    const raytrace::Vec3 p = grid.cell(i, j);
    out.cp[o] = static_cast<float>(
        cp_index.count(p.x(), p.y(), std::min<double>(st.worst, cap), cp_method));
  }
  out.obstacle_cells = obstacles;
  out.nofix_cells = nofix;
  return out;
}

}  // namespace canyon::map
