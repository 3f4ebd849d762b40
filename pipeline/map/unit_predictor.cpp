#include "unit_predictor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "canyon/core/top_values.hpp"
#include "canyon/predict/cell_statistics.hpp"
#include "canyon/raytrace/banded_layer.hpp"
#include "unit_variables.hpp"

namespace canyon::map {

namespace {

// Every epoch of the slot: trace the layer (every cell at its own elevation where they differ:
// one call per satellite either way), then the per-cell prediction (libs/predict) of every cell,
// accumulated into the cell's statistics and, for its percentiles, into its largest errors so far
// (`largest`: the epochs with a fix). `inside` marks cells in a building (or below the ground).
void accumulate_epochs(const MapInputs& in, const TileScene& ts, const raytrace::GridLayer& grid,
                       const UnitRef& u, std::vector<predict::CellStatistics>& stats,
                       TopValues& largest, LayerIntegrity* integrity,
                       std::vector<std::uint8_t>& inside, UnitResult& out) {
  const std::size_t cells = grid.size();
  const long ncells = static_cast<long>(cells);
  raytrace::GridResult r;  // reused for every epoch
  const auto& epochs = in.epochs(u.slot);
  const std::size_t nepochs = epochs.size();
  for (std::size_t k = 0; k < nepochs; ++k) {
    const EpochSky& e = epochs[k];
    out.pairs += static_cast<double>(e.scene.size()) * static_cast<double>(cells);
    const double traced_from = omp_get_wtime();
    ts.engine().trace_grid(grid, e.scene, r);
    const double predicted_from = omp_get_wtime();
    out.trace_s += predicted_from - traced_from;
    const predict::EpochModel& model = *e.model;
    long hpl_computed = 0, hpl_reused = 0;
#pragma omp parallel reduction(+ : hpl_computed, hpl_reused)
    {
      predict::EpochModel::Scratch scratch;
      // With [integrity]: every satellite's outcome (which were used, at what C/N0) for the
      // protection level.
      std::vector<predict::SatelliteOutcome> outcomes(integrity ? e.scene.size() : 0);
      LayerIntegrity::Scratch levels;
#pragma omp for schedule(static)
      for (long c = 0; c < ncells; ++c) {
        const auto cell = static_cast<std::size_t>(c);
        if (r.inside[cell]) {
          inside[cell] = 1;
          continue;
        }
        const predict::CellRays rays{&r.cls[cell], &r.extra_path_m[cell], &r.wall[cell], r.cells,
                                     &ts.scene().walls()};
        const predict::CellPrediction p =
            model.predict(rays, scratch, integrity ? outcomes.data() : nullptr);
        stats[cell].add(p);
        if (p.fix) largest.add(cell, static_cast<float>(p.error_h_m));
        if (integrity)
          integrity->add(cell, e.integrity, rays.cls, rays.stride, outcomes.data(), p.fix, levels);
      }
      hpl_computed += levels.computed;
      hpl_reused += levels.reused;
    }
    out.hpl_computed += hpl_computed;
    out.hpl_reused += hpl_reused;
    out.predict_s += omp_get_wtime() - predicted_from;
  }
}

}  // namespace

UnitResult predict_unit(const MapInputs& in, const MapLayout& layout, const TileScene& ts,
                        const UnitRef& u, city::ContactMethod cp_method) {
  const Tile& tile = layout.tiles()[static_cast<std::size_t>(u.tile)];
  const raytrace::GridLayer plane = layout.layer(tile, 0);
  const MapInputs::Elevations elevations = in.layer_elevations(plane, u.height);
  // Contact points take the buildings standing at a cell's elevation from one index per 0.5 m
  // band of the cells' elevations.
  const raytrace::Banding banding = raytrace::band_cells(elevations.z);
  // The cells at their own elevations (the tracer's sloping path, exit_height_raster.hpp in
  // libs/raytrace); a layer at one elevation stays a plane (the same answers, and the planar
  // rasters' speed).
  raytrace::GridLayer grid = plane;
  const auto [z_lo, z_hi] = std::minmax_element(elevations.z.begin(), elevations.z.end());
  if (z_lo != elevations.z.end() && *z_lo == *z_hi)
    grid.z = *z_lo;
  else
    grid = raytrace::with_heights(plane, elevations.z);
  const std::size_t cells = grid.size();
  const long ncells = static_cast<long>(cells);

  // Per-cell statistics over the slot's epochs, in grid order (row j from the south).
  std::vector<predict::CellStatistics> stats(cells);
  std::vector<std::uint8_t> inside = elevations.below_ground;
  UnitResult out;
  // p50 and p95 exact without every epoch's error: each cell's largest ~half (31 floats of 60
  // epochs; core/top_values.hpp says why an exact median needs that many).
  TopValues largest(cells, in.epochs(u.slot).size(), 0.50, in.job().time.quantile_rule());
  std::unique_ptr<LayerIntegrity> integrity;
  if (in.error_model())
    integrity =
        std::make_unique<LayerIntegrity>(*in.error_model(), in.job().integrity, cells,
                                         in.epochs(u.slot).size(), in.job().time.quantile_rule());
  out.integrity = integrity != nullptr;
  accumulate_epochs(in, ts, grid, u, stats, largest, integrity.get(), inside, out);

  // Contact points at the worst error radius, among the buildings standing at the cell's
  // elevation (one index per band). The radius is capped at the halo: walls farther than that
  // are not in the tile's scene, and an untiled run applies the same cap.
  std::vector<std::unique_ptr<city::ContactPointIndex>> cp_index;
  for (double z : banding.band_z)
    cp_index.push_back(std::make_unique<city::ContactPointIndex>(ts.model(), z));
  const double cap = in.halo_m();
  out.cols = grid.nx;
  out.rows = grid.ny;
  for (const MapVariable& v : unit_bands(out.integrity)) (out.*v.member).assign(cells, kNoData);
  // The contact radius statistic (parsed once by the job reader).
  using Radius = store::ErrorStatistic;
  const Radius stat = in.job().contact.error_stat;
  out.mask.assign(cells, 0);
  const city::Terrain& terrain = *ts.model().terrain;
  const int nepochs = static_cast<int>(in.epochs(u.slot).size());
  long obstacles = 0, nofix = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : obstacles, nofix)
  for (long c = 0; c < ncells; ++c) {
    thread_local std::vector<float> sorted;
    const auto cell = static_cast<std::size_t>(c);
    const int i = static_cast<int>(c % grid.nx), j = static_cast<int>(c / grid.nx);
    const std::size_t o =
        static_cast<std::size_t>(grid.ny - 1 - j) * static_cast<std::size_t>(grid.nx) +
        static_cast<std::size_t>(i);
    const predict::CellStatistics& st = stats[cell];
    {
      const raytrace::Vec3 g = grid.cell(i, j);
      out.ground_m[o] = static_cast<float>(terrain.at(g.x(), g.y()));
    }
    if (inside[cell]) {
      out.mask[o] = kObstacle;
      ++obstacles;
      continue;
    }
    out.nofix_frac[o] = static_cast<float>(nepochs - st.fixes) / static_cast<float>(nepochs);
    if (integrity) {
      const LayerIntegrity::Bands b = integrity->bands(cell, sorted, kNoData);
      out.hpl_p95_m[o] = b.hpl_p95_m;
      out.hpl_max_m[o] = b.hpl_max_m;
      out.availability[o] = b.availability;
    }
    if (st.fixes == 0) {
      out.mask[o] = kNoFix;
      ++nofix;
      continue;
    }
    const std::span<const float> held = largest.held_sorted(cell, sorted);
    out.error_p50_m[o] = static_cast<float>(largest.percentile(cell, held, 0.50));
    out.error_p95_m[o] = static_cast<float>(largest.percentile(cell, held, 0.95));
    if (st.fixes < nepochs) out.mask[o] = kNoFixSome;
    out.error_max_m[o] = st.worst;
    out.error_mean_m[o] = st.mean();
    out.n_sats_used[o] = st.min_used;
    out.hdop[o] = st.max_hdop;
    const raytrace::Vec3 p = grid.cell(i, j);
    // The contact radius: the job's statistic of the error over the slot.
    const double radius = stat == Radius::Max    ? st.worst
                          : stat == Radius::Mean ? st.mean()
                          : stat == Radius::P50  ? out.error_p50_m[o]
                                                 : out.error_p95_m[o];
    out.cp[o] =
        static_cast<float>(cp_index[static_cast<std::size_t>(banding.band_of_cell[cell])]->count(
            p.x(), p.y(), std::min<double>(radius, cap), cp_method));
  }
  out.obstacle_cells = obstacles;
  out.nofix_cells = nofix;
  return out;
}

}  // namespace canyon::map
