#include "unit_predictor.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "canyon/receiver/raim.hpp"
#include "canyon/receiver/receiver_profile.hpp"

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
  const auto& rx = in.job().receiver;
  const double max_pdop = rx.max_pdop;
  const receiver::SignalTreatment treatment = receiver::signal_treatment_from_string(rx.signals);
  const receiver::Cn0Model cn0{rx.cn0_zenith_dbhz, rx.cn0_horizon_loss_db, rx.cn0_mask_dbhz};
  const receiver::RaimOptions raim{rx.raim_sigma_m, rx.raim_false_alarm};
  UnitResult out;
  raytrace::GridResult r;  // one result for every epoch: its storage is reused
  for (const EpochSky& e : epochs) {
    const std::size_t n = e.scene.size();
    out.pairs += static_cast<double>(n) * static_cast<double>(cells);
    ts.engine().trace_grid(grid, e.scene, r);
    // C/N0 mask: whether each satellite's direct and reflected-only signals are strong enough,
    // from its elevation and range at the tile's centre (shared by the tile's cells: over 1 km
    // the elevation changes by < 0.01 deg and the range by < 1 km of 20,000).
    std::vector<std::uint8_t> direct_ok(n, 1), reflected_ok(n, 1);
    if (treatment == receiver::SignalTreatment::Cn0Mask) {
      const raytrace::Vec3 centre = grid.cell(grid.nx / 2, grid.ny / 2);
      for (std::size_t s = 0; s < n; ++s) {
        const raytrace::Vec3 v = e.scene[s] - centre;
        const double el = std::atan2(v.z(), std::hypot(v.x(), v.y())), range = v.norm();
        direct_ok[s] =
            receiver::signal_cn0_dbhz(cn0, el, range, false, rx.attenuation_db) >= cn0.mask_dbhz;
        reflected_ok[s] =
            receiver::signal_cn0_dbhz(cn0, el, range, true, rx.attenuation_db) >= cn0.mask_dbhz;
      }
    }
#pragma omp parallel
    {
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
          used[s] = r.cls[k] == raytrace::SignalClass::BLOCKED ? 0
                    : r.cls[k] == raytrace::SignalClass::NLOS  ? reflected_ok[s]
                                                               : direct_ok[s];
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
            treatment == receiver::SignalTreatment::Raim
                ? receiver::raim_fix(*e.fixer, used.data(), e.weights.data(), error.data(), raim)
                      .fix
                : e.fixer->solve(used.data(), e.weights.data(), error.data());
        if (!f.ok || (max_pdop > 0 && !(f.pdop <= max_pdop))) continue;
        // The open-sky floor adds in quadrature (0 for the paper's receiver).
        const auto err =
            static_cast<float>(receiver::with_error_floor(f.error_h_m, rx.error_floor_m));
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
