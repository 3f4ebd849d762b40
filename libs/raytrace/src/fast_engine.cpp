// Fast engine. Whole layers: one satellite per thread (grid_tracer.hpp): the direct path from
// the satellite's shadow raster, reflection candidates only on each wall's reflection region,
// legs tested against short per-wall prism lists. One pair (`trace`, for probes): every wall
// facing the satellite is a candidate and the legs walk the scene index. Both end in the same
// exact 2.5D tests (Scene::segment_blocked, the image method of wall_image.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "canyon/raytrace/engine.hpp"
#include "grid_tracer.hpp"
#include "wall_image.hpp"

namespace canyon::raytrace {
namespace {

using detail::Candidate;
using detail::WallImage;

// The memo's lists and rasters, all satellites together, at most (a unit's other buffers are
// tens of MB: docs/scaling.md). Measured peaks: 84 MB for a 2 m tile of Shibuya (5,169
// structures), 5 MB for a 1 m tile of Kwun Tong.
constexpr std::size_t kMemoBudgetBytes = std::size_t{256} << 20;

// The fast engine's memo: each satellite's leg-2 work (grid_tracer.hpp), for one scene and one
// set of satellite positions.
struct FastMemo final : TraceMemo {
  std::uint64_t scene = 0;
  std::vector<Vec3> sats;
  std::vector<detail::SatelliteMemo> per_sat;
};

class FastEngine final : public Engine {
 public:
  explicit FastEngine(const Scene& scene) : scene_(scene) {}
  const char* name() const override { return "fast"; }

  // One pair: every wall facing the satellite is a candidate, tried by increasing extra path;
  // the legs walk the scene index.
  TraceResult trace(const Vec3& r, const Vec3& s) const override {
    TraceResult out;
    if (scene_.prism_containing(r) >= 0) {
      out.receiver_inside = true;
      out.cls = SignalClass::BLOCKED;
      return out;
    }
    out.blocked_by = scene_.segment_blocked(r, s);
    std::vector<Candidate> candidates;
    Candidate c;
    for (std::size_t i = 0; i < scene_.walls().size(); ++i) {
      const WallImage im = detail::make_image(scene_.walls()[i], static_cast<int>(i), s);
      if (im.ds > 0 && detail::reflect(im, r, s, c)) candidates.push_back(c);
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.extra < b.extra || (a.extra == b.extra && a.wall < b.wall);
    });
    for (const Candidate& cand : candidates) {
      if (scene_.segment_blocked(r, detail::leg1_end(r, cand.point)) >= 0) continue;
      if (scene_.segment_blocked(detail::leg2_start(cand.point, s), s) >= 0) continue;
      out.reflection = Reflection{cand.wall, cand.point, cand.extra};
      break;
    }
    const bool direct = out.blocked_by < 0;
    out.cls = direct ? (out.reflection ? SignalClass::MULTIPATH : SignalClass::LOS)
                     : (out.reflection ? SignalClass::NLOS : SignalClass::BLOCKED);
    return out;
  }

  using Engine::trace_grid;
  void trace_grid(const GridLayer& grid, const std::vector<Vec3>& sats,
                  GridResult& out) const override {
    run(grid, sats, out, nullptr);
  }

  void trace_grid(const GridLayer& grid, const std::vector<Vec3>& sats, GridResult& out,
                  std::unique_ptr<TraceMemo>& memo) const override {
    auto* m = dynamic_cast<FastMemo*>(memo.get());
    // Positions compared exactly: the work is that of these satellites only.
    if (!m || m->scene != scene_.id() || m->sats != sats) {
      auto fresh = std::make_unique<FastMemo>();
      fresh->scene = scene_.id();
      fresh->sats = sats;
      fresh->per_sat.resize(sats.size());
      for (auto& m_s : fresh->per_sat) m_s.budget_bytes = kMemoBudgetBytes / sats.size();
      m = fresh.get();
      memo = std::move(fresh);
    }
    run(grid, sats, out, m);
  }

 private:
  void run(const GridLayer& grid, const std::vector<Vec3>& sats, GridResult& out,
           FastMemo* memo) const {
    // Every pair is written by its satellite's thread (which also spreads the first touch of
    // fresh pages over the threads).
    const GridResult::InsideOf layer{scene_.id(), grid};
    const bool known = out.inside_of == layer;
    out.resize(grid.size(), sats.size(), known);
    if (!known) {
      // Receivers inside buildings trace nothing.
      const long cells = static_cast<long>(out.cells);
#pragma omp parallel for schedule(static)
      for (long c = 0; c < cells; ++c) {
        const Vec3 r = grid.cell(static_cast<int>(c % grid.nx), static_cast<int>(c / grid.nx));
        out.inside[static_cast<std::size_t>(c)] = scene_.prism_containing(r) >= 0 ? 1 : 0;
      }
      out.inside_of = layer;
    }
    // Longest first: a low satellite costs up to 10x a high one (its reflection regions are
    // long), so the threads take them by increasing elevation and finish together.
    const Vec3 centre = grid.cell(grid.nx / 2, grid.ny / 2);
    std::vector<std::size_t> order(sats.size());
    std::vector<double> sine(sats.size());
    for (std::size_t s = 0; s < sats.size(); ++s) {
      order[s] = s;
      sine[s] = (sats[s] - centre).normalized().z();
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return sine[a] < sine[b]; });
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < static_cast<long>(order.size()); ++k) {
      const std::size_t s = order[static_cast<std::size_t>(k)];
      detail::trace_satellite(scene_, grid, sats[s], s, out, memo ? &memo->per_sat[s] : nullptr);
    }
  }

  const Scene& scene_;
};

}  // namespace

std::unique_ptr<Engine> make_fast_engine(const Scene& scene) {
  return std::make_unique<FastEngine>(scene);
}

}  // namespace canyon::raytrace
