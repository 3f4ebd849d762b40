// Fast engine vs CGAL reference engine on the shared Manhattan model: a 500 x 500 m area at 2 m
// spacing, heights 2, 30 and 60 m, every satellite above 5 deg at two epochs of the shared
// multi-GNSS broadcast file. Required: the same class on >= 99.9 % of (cell, satellite) pairs
// and extra path within 1 cm where both find a reflection. Disagreements are printed with their
// geometry so they can be explained (grazing rays, corners).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "canyon/city/city_model.hpp"
#include "canyon/gnss/nav_file.hpp"
#include "canyon/gnss/sky.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_sky.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::raytrace;

namespace {

struct Fixture {
  city::CityModel model;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<SceneFrame> frame;
  GridLayer grid;
};

Fixture& manhattan() {
  static Fixture f = [] {
    Fixture x;
    x.model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
    x.scene = std::make_unique<Scene>(x.model);
    // 250 x 250 cells of 2 m in the middle of the model.
    x.grid.spacing = 2.0;
    x.grid.nx = x.grid.ny = 250;
    x.grid.x0 = 587960.0;
    x.grid.y0 = 4514410.0;
    x.frame = std::make_unique<SceneFrame>(x.model.crs, x.grid.x0 + 250, x.grid.y0 + 250, 0.0);
    return x;
  }();
  return f;
}

std::vector<Vec3> satellites_at(const std::string& iso) {
  return test::manhattan_satellites(*manhattan().frame, iso);
}

}  // namespace

TEST(EnginesAgree, FastMatchesReferenceOnManhattan) {
  Fixture& f = manhattan();
  const auto fast = make_fast_engine(*f.scene);
  const auto reference = make_reference_engine(*f.scene);
  std::size_t pairs = 0, same = 0, both_reflect = 0, extra_ok = 0, inside_mismatch = 0;
  double fast_s = 0, ref_s = 0;
  int printed = 0;
  for (const char* epoch : {"2026-04-27T14:00:00Z", "2026-04-27T20:00:00Z"}) {
    const auto sats = satellites_at(epoch);
    ASSERT_GE(sats.size(), 20u) << epoch;
    for (double z : {2.0, 30.0, 60.0}) {
      GridLayer g = f.grid;
      g.z = z;
      auto t0 = std::chrono::steady_clock::now();
      const GridResult a = fast->trace_grid(g, sats);
      auto t1 = std::chrono::steady_clock::now();
      const GridResult b = reference->trace_grid(g, sats);
      auto t2 = std::chrono::steady_clock::now();
      fast_s += std::chrono::duration<double>(t1 - t0).count();
      ref_s += std::chrono::duration<double>(t2 - t1).count();
      for (std::size_t c = 0; c < g.size(); ++c) {
        if (a.inside[c] != b.inside[c]) ++inside_mismatch;
        if (a.inside[c] || b.inside[c]) continue;  // obstacles, not (cell, satellite) pairs
        for (std::size_t s = 0; s < sats.size(); ++s) {
          const std::size_t k = a.at(s, c);
          ++pairs;
          if (a.cls[k] == b.cls[k]) ++same;
          const bool ra = !std::isnan(a.extra_path_m[k]), rb = !std::isnan(b.extra_path_m[k]);
          if (ra && rb) {
            ++both_reflect;
            if (std::abs(a.extra_path_m[k] - b.extra_path_m[k]) <= 0.01) ++extra_ok;
          }
          if ((a.cls[k] != b.cls[k] ||
               (ra && rb && std::abs(a.extra_path_m[k] - b.extra_path_m[k]) > 0.01)) &&
              printed < 25) {
            ++printed;
            const Vec3 r = g.cell(static_cast<int>(c % g.nx), static_cast<int>(c / g.nx));
            const Vec3 d = (sats[s] - r).normalized();
            std::printf(
                "disagree %s z=%.0f cell (%.1f, %.1f) sat %zu el %.2f: fast %s (wall %d, %.3f m) "
                "reference %s (wall %d, %.3f m)\n",
                epoch, z, r.x(), r.y(), s, std::asin(d.z()) * 180 / M_PI, to_string(a.cls[k]),
                a.wall[k], a.extra_path_m[k], to_string(b.cls[k]), b.wall[k], b.extra_path_m[k]);
          }
        }
      }
    }
  }
  const double agreement = static_cast<double>(same) / static_cast<double>(pairs);
  std::printf(
      "pairs %zu, same class %.5f %%, both reflect %zu, extra within 1 cm %.5f %%, "
      "inside mismatches %zu; fast %.2f s (%.2f M pairs/s), reference %.2f s (%.3f M pairs/s)\n",
      pairs, 100 * agreement, both_reflect,
      100.0 * static_cast<double>(extra_ok) / static_cast<double>(both_reflect), inside_mismatch,
      fast_s, static_cast<double>(pairs) / fast_s / 1e6, ref_s,
      static_cast<double>(pairs) / ref_s / 1e6);
  EXPECT_GT(pairs, 2'000'000u);
  EXPECT_GE(agreement, 0.999);
  EXPECT_GE(static_cast<double>(extra_ok) / static_cast<double>(both_reflect), 0.999);
  EXPECT_EQ(inside_mismatch, 0u);
}
