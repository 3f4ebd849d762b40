#include "unit_predictor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace canyon::map {

UnitResult predict_unit(const MapInputs& in, const MapLayout& layout, const TileScene& ts,
                        const UnitRef& u, city::ContactMethod cp_method) {
  const Tile& tile = layout.tiles()[static_cast<std::size_t>(u.tile)];
  const double z = in.layer_z(u.height);
  const raytrace::GridLayer grid = layout.layer(tile, z);
  const std::size_t cells = grid.size();
  const long ncells = static_cast<long>(cells);

  // Per-cell accumulators over the slot's epochs, in grid order (row j from the south).
  std::vector<float> worst(cells, -1.f), sum(cells, 0.f), min_used(cells, 1e9f),
      max_hdop(cells, 0.f);
  std::vector<int> fixes(cells, 0);
  std::vector<std::uint8_t> inside(cells, 0);
  const auto& epochs = in.epochs(u.slot);
  const auto& envelope = in.envelope();
  const double max_pdop = in.job().receiver.max_pdop;
  UnitResult out;
  for (const EpochSky& e : epochs) {
    const std::size_t n = e.scene.size();
    out.pairs += static_cast<double>(n) * static_cast<double>(cells);
    const raytrace::GridResult r = ts.engine().trace_grid(grid, e.scene);
#pragma omp parallel
    {
      receiver::LinearFixer::Cache cache;
      std::vector<std::uint8_t> used(n);
      std::vector<double> error(n);
#pragma omp for schedule(static)
      for (long c = 0; c < ncells; ++c) {
        const auto cell = static_cast<std::size_t>(c);
        if (r.inside[cell]) {
          inside[cell] = 1;
          continue;
        }
        for (std::size_t s = 0; s < n; ++s) {
          const std::size_t k = r.at(s, cell);
          used[s] = r.cls[k] != raytrace::SignalClass::BLOCKED;
          switch (r.cls[k]) {
            case raytrace::SignalClass::MULTIPATH:
              error[s] = envelope.error_m(r.extra_path_m[k]);
              break;
            case raytrace::SignalClass::NLOS:
              error[s] = r.extra_path_m[k];
              break;
            default:
              error[s] = 0.0;
          }
        }
        const receiver::LinearFix f =
            e.fixer->solve_cached(used.data(), e.weights.data(), error.data(), cache);
        if (!f.ok || (max_pdop > 0 && !(f.pdop <= max_pdop))) continue;
        const auto err = static_cast<float>(f.error_h_m);
        worst[cell] = std::max(worst[cell], err);
        sum[cell] += err;
        ++fixes[cell];
        min_used[cell] = std::min(min_used[cell], static_cast<float>(f.n_used));
        max_hdop[cell] = std::max(max_hdop[cell], static_cast<float>(f.hdop));
      }
    }
  }

  // Contact points at the worst error radius. The radius is capped at the halo: walls farther
  // than that are not in the tile's scene, and an untiled run applies the same cap.
  const city::ContactPointIndex cp_index(ts.model(), z);
  const double cap = in.halo_m();
  out.cols = grid.nx;
  out.rows = grid.ny;
  for (auto* v : {&out.error_max_m, &out.error_mean_m, &out.cp, &out.n_sats_used, &out.hdop})
    v->assign(cells, kNoData);
  out.mask.assign(cells, 0);
  const int nepochs = static_cast<int>(epochs.size());
  long obstacles = 0, nofix = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : obstacles, nofix)
  for (long c = 0; c < ncells; ++c) {
    const auto cell = static_cast<std::size_t>(c);
    const int i = static_cast<int>(c % grid.nx), j = static_cast<int>(c / grid.nx);
    const std::size_t o =
        static_cast<std::size_t>(grid.ny - 1 - j) * static_cast<std::size_t>(grid.nx) +
        static_cast<std::size_t>(i);
    if (inside[cell]) {
      out.mask[o] = kObstacle;
      ++obstacles;
      continue;
    }
    if (fixes[cell] == 0) {
      out.mask[o] = kNoFix;
      ++nofix;
      continue;
    }
    if (fixes[cell] < nepochs) out.mask[o] = kNoFixSome;
    out.error_max_m[o] = worst[cell];
    out.error_mean_m[o] = sum[cell] / static_cast<float>(fixes[cell]);
    out.n_sats_used[o] = min_used[cell];
    out.hdop[o] = max_hdop[cell];
    const raytrace::Vec3 p = grid.cell(i, j);
    out.cp[o] = static_cast<float>(
        cp_index.count(p.x(), p.y(), std::min<double>(worst[cell], cap), cp_method));
  }
  out.obstacle_cells = obstacles;
  out.nofix_cells = nofix;
  return out;
}

}  // namespace canyon::map
