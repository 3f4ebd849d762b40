// The column decomposition of LoD2 solids against the solids themselves, on the shared PLATEAU
// bridges and viaducts of Shibuya (over the PLATEAU LoD1 buildings and the ground through their
// bases): the fast engine traces the columns, the reference engine the original faces (CGAL),
// for the direct path from receivers 1.5 m above the streets under and beside the viaducts to
// every satellite above 5 deg at two epochs.
//
// Bound (solid_columns.hpp): at 1 m columns and 0.25 m levels a column's outline is within
// step / sqrt 2 = 0.71 m of the solid's, its base and top within dz / 2 = 0.125 m plus the
// face's rise across half a column (decks slope by a few per cent: < 0.05 m). A ray that one
// engine finds blocked and the other not must therefore pass within that box of the solid's
// surface: moving the receiver (and with it the whole ray, the satellite being effectively at
// infinity) by at most (0.75, 0.75, 0.2) m must change the reference engine's answer. Each
// disagreement is checked that way (the 26 corners, edges and faces of that box); those it
// does not explain are printed, and must be fewer than 1 in 1,000 pairs.
// Most PLATEAU viaducts here are not closed surfaces (decks without soffits, free-standing
// faces): their columns follow the closing rule of solid_columns.hpp instead of a volume the
// source does not give, and the rays they alone block are counted apart (measured on this
// data: 2.7 % of pairs; agreement otherwise 99.1 %, 0.08 % unexplained; docs/terrain.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "canyon/city/city_model.hpp"
#include "canyon/raytrace/engine.hpp"
#include "canyon/raytrace/scene_frame.hpp"
#include "manhattan_sky.hpp"
#include "test_data.hpp"

using namespace canyon;
using namespace canyon::raytrace;

TEST(Lod2Columns, DecompositionAgreesWithTheOriginalFacesWithinItsBound) {
  const city::CityModel m = city::load_city({test::shared("city/shibuya_plateau_lod1.gpkg"),
                                             test::shared("city/shibuya_plateau_bridges.gpkg")});
  ASSERT_GT(m.report.solid_columns, 1000u);
  ASSERT_FALSE(m.solids->empty());

  // Receivers: every 3 m over the viaducts' extent, 1.5 m above the ground, where no prism is,
  // within 15 m of a column that is raised over it (under a deck or beside one).
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  std::vector<const city::Building*> columns;
  for (const auto& b : m.buildings) {
    if (b.solid < 0) continue;
    columns.push_back(&b);
    for (const auto& p : b.footprint.outer)
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
  }
  // No terrain occluders: the comparison isolates the decomposition.
  const Scene scene(m);
  const auto fast = make_fast_engine(scene);
  const auto reference = make_reference_engine(scene);
  const SceneFrame frame(m.crs, 0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0);

  std::vector<Vec3> receivers;
  for (double y = y0; y <= y1; y += 6) {
    for (double x = x0; x <= x1; x += 6) {
      bool near = false;
      for (const auto* c : columns) {
        const auto& r = c->footprint.outer;
        for (std::size_t k = 0; k < r.size() && !near; k += 1)
          near = std::hypot(r[k].x - x, r[k].y - y) < 15;
        if (near) break;
      }
      if (!near) continue;
      const Vec3 p(x, y, m.terrain->at(x, y) + 1.5);
      if (scene.prism_containing(p) >= 0) continue;
      receivers.push_back(p);
    }
  }
  ASSERT_GT(receivers.size(), 300u);

  const auto ref_blocked = [&](const Vec3& r, const Vec3& dir) {
    const TraceResult t = reference->trace(r, r + dir);
    return t.receiver_inside || t.blocked_by != -1;
  };
  std::size_t pairs = 0, agree = 0, explained = 0, unexplained = 0, blocked_by_columns = 0,
              by_closing_rule = 0;
  for (const char* iso : {"2026-04-27T19:30:00Z", "2026-04-27T21:30:00Z"}) {
    const std::vector<Vec3> sats = test::manhattan_satellites(frame, iso);
    for (const Vec3& r : receivers) {
      for (const Vec3& s : sats) {
        const Vec3 dir = s - r;
        const TraceResult f = fast->trace(r, s);
        if (f.receiver_inside) continue;
        ++pairs;
        const bool fb = f.blocked_by != -1;
        if (fb && f.blocked_by < scene.building_prisms() &&
            m.buildings[static_cast<std::size_t>(
                            scene.prisms()[static_cast<std::size_t>(f.blocked_by)].building)]
                    .solid >= 0)
          ++blocked_by_columns;
        const bool rb = ref_blocked(r, dir);
        if (fb == rb) {
          ++agree;
          continue;
        }
        // Columns of a surface that bounds no volume there are the closing rule's, not the
        // source's: a ray the fast engine finds blocked by one is counted apart.
        if (fb && f.blocked_by < scene.building_prisms() &&
            m.buildings[static_cast<std::size_t>(
                            scene.prisms()[static_cast<std::size_t>(f.blocked_by)].building)]
                .open_surface) {
          ++by_closing_rule;
          continue;
        }
        bool flips = false;
        for (int dx = -1; dx <= 1 && !flips; ++dx)
          for (int dy = -1; dy <= 1 && !flips; ++dy)
            for (int dz = -1; dz <= 1 && !flips; ++dz) {
              if (!dx && !dy && !dz) continue;
              flips = ref_blocked(r + Vec3(0.75 * dx, 0.75 * dy, 0.2 * dz), dir) != rb;
            }
        if (flips) {
          ++explained;
        } else {
          ++unexplained;
          if (unexplained <= 30) {
            const TraceResult t = reference->trace(r, s);
            const auto id = [&](int p) -> std::string {
              if (p < 0 || p >= scene.building_prisms()) return p == -1 ? "-" : "terrain";
              return m
                  .buildings[static_cast<std::size_t>(
                      scene.prisms()[static_cast<std::size_t>(p)].building)]
                  .id;
            };
            std::printf(
                "unexplained: receiver (%.2f, %.2f, %.2f) dir (%.4f, %.4f, %.4f): fast %s "
                "(%s), reference %s (%s)\n",
                r.x(), r.y(), r.z(), dir.normalized().x(), dir.normalized().y(),
                dir.normalized().z(), fb ? "blocked" : "visible", id(f.blocked_by).c_str(),
                rb ? "blocked" : "visible", id(t.blocked_by).c_str());
          }
        }
      }
    }
  }
  std::printf(
      "LoD2 columns vs faces: %zu receivers, %zu pairs, %zu agree (%.3f %%), %zu "
      "explained by the bound, %zu blocked by columns of unclosed surfaces, %zu not "
      "explained; %zu pairs blocked by columns\n",
      receivers.size(), pairs, agree, 100.0 * agree / pairs, explained, by_closing_rule,
      unexplained, blocked_by_columns);
  EXPECT_GT(blocked_by_columns, pairs / 100);  // the viaducts matter here
  // Closed volumes: the engines agree, or the bound explains why not, on >= 99.9 % of pairs.
  EXPECT_LE(unexplained * 1000, pairs);
  EXPECT_GE((agree + explained) * 100, (pairs - by_closing_rule) * 99);
  // The closing rule (a 1 m slab under a deck top without soffit; free vertical faces one
  // column wide) blocks a ray the bare faces let through on a few per cent of pairs: bounded
  // here so that a change to it shows.
  EXPECT_LE(by_closing_rule * 100, pairs * 5);
}
