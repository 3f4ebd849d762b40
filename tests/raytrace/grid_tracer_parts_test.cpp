// The fast engine's whole-layer shortcuts, each against brute force on the shared Manhattan
// model: they may only skip work whose answer is known, never change an answer.
//  - a wall's reflection region (the cells visited for it) holds every cell where the exact
//    image-method test finds a reflection point on that wall, and a tile it calls inside or
//    outside is wholly so;
//  - Scene::prisms_touching lists every prism that a segment within the hull can hit;
//  - a face shadow raster's Visible / Blocked cells agree with the exact leg test (both legs).
// (`EnginesAgree` checks the assembled engine against the CGAL reference.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "canyon/city/city_model.hpp"
#include "face_shadow.hpp"
#include "manhattan_sky.hpp"
#include "wall_image.hpp"

using namespace canyon;
using namespace canyon::raytrace;

namespace {

struct Manhattan {
  city::CityModel model;
  std::unique_ptr<Scene> scene;
  std::vector<Vec3> sats;
  GridLayer grid;  // 200 x 200 m at 1 m
};

const Manhattan& manhattan() {
  static const Manhattan m = [] {
    Manhattan x;
    x.model = city::load_city({test::shared("city/manhattan_ues_osm.geojson")});
    x.scene = std::make_unique<Scene>(x.model);
    x.grid.spacing = 1.0;
    x.grid.nx = x.grid.ny = 200;
    x.grid.x0 = 588110.0;
    x.grid.y0 = 4514560.0;
    const SceneFrame frame(x.model.crs, x.grid.x0 + 100, x.grid.y0 + 100, 0.0);
    x.sats = test::manhattan_satellites(frame, "2026-04-27T14:00:00Z");
    return x;
  }();
  return m;
}

}  // namespace

// Every 41st cell against every wall and every 3rd satellite (a brute force over 12,646 walls):
// where reflect() succeeds, the cell must be in the wall's region span for its row.
TEST(GridTracerParts, ReflectionRegionHoldsEveryReflectingCell) {
  const Manhattan& m = manhattan();
  ASSERT_GE(m.sats.size(), 20u);
  std::size_t found = 0, missed = 0;
  for (double z : {2.0, 30.0}) {
    GridLayer g = m.grid;
    g.z = z;
    for (std::size_t si = 0; si < m.sats.size(); si += 3) {
      const Vec3& s = m.sats[si];
      for (std::size_t wi = 0; wi < m.scene->walls().size(); ++wi) {
        const Wall& w = m.scene->walls()[wi];
        const detail::WallImage im = detail::make_image(w, static_cast<int>(wi), s);
        if (!(im.ds > 0)) continue;
        const auto region = detail::reflection_region(im, w.b, g);
        for (std::size_t c = 0; c < g.size(); c += 41) {
          const int i = static_cast<int>(c % g.nx), j = static_cast<int>(c / g.nx);
          detail::Candidate cand;
          if (!detail::reflect(im, g.cell(i, j), s, cand)) continue;
          ++found;
          ASSERT_TRUE(region.has_value()) << "wall " << wi;
          if (region->everywhere) continue;
          int i0 = 0, i1 = -1;
          detail::quad_row_span(*region, j, 1e-3, i0, i1);
          if (i < i0 || i > i1) ++missed;
        }
      }
    }
  }
  EXPECT_EQ(missed, 0u);
  EXPECT_GT(found, 2000u);  // not a vacuous check
}

// A tile the region test calls Outside holds no cell whose reflection point is on the face, and
// one it calls Inside only such cells (16 x 16 tiles, as the grid tracer uses).
TEST(GridTracerParts, TileSidesAgreeWithTheImageTest) {
  const Manhattan& m = manhattan();
  const GridLayer& g = m.grid;
  std::size_t inside = 0, outside = 0, wrong = 0;
  for (std::size_t si = 0; si < m.sats.size(); si += 4) {
    const Vec3& s = m.sats[si];
    for (std::size_t wi = 0; wi < m.scene->walls().size(); wi += 7) {
      const Wall& w = m.scene->walls()[wi];
      const detail::WallImage im = detail::make_image(w, static_cast<int>(wi), s);
      if (!(im.ds > 0)) continue;
      const auto region = detail::reflection_region(im, w.b, g);
      if (!region || region->everywhere) continue;
      for (int j0 = 0; j0 < g.ny; j0 += 16) {
        for (int i0 = 0; i0 < g.nx; i0 += 16) {
          const int i1 = std::min(g.nx, i0 + 16) - 1, j1 = std::min(g.ny, j0 + 16) - 1;
          const auto side = detail::box_side(*region, Vec2(i0, j0), Vec2(i1, j1), 1e-3);
          if (side == detail::BoxSide::Across) continue;
          const bool want = side == detail::BoxSide::Inside;
          (want ? inside : outside) += 1;
          for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
              double dr;
              if (detail::on_face(im, g.cell(i, j), dr) != want) ++wrong;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(inside, 20u);  // not vacuous: both answers occur
  EXPECT_GT(outside, 1000u);
  std::printf("tiles: %zu inside, %zu outside\n", inside, outside);
}

// Random convex hulls over the model and random segments inside them (end points are convex
// combinations of the hull's points, heights within the range): every prism the exact test
// says a segment hits must be in the hull's list. Every other hull also has a random sloping
// floor, and its segments are above it (both end points: the segment and the floor are linear).
TEST(GridTracerParts, PrismsTouchingListsEveryPrismASegmentCanHit) {
  const Manhattan& m = manhattan();
  const Scene& scene = *m.scene;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t hits = 0, floor_hits = 0, missing = 0, listed = 0, hulls = 0;
  for (int h = 0; h < 300; ++h) {
    const Vec2 centre(m.grid.x0 + 200 * unit(rng), m.grid.y0 + 200 * unit(rng));
    std::vector<Vec2> pts;
    const int n = 2 + static_cast<int>(5 * unit(rng));
    for (int k = 0; k < n; ++k) {
      pts.push_back(centre + Vec2(160 * unit(rng) - 80, 160 * unit(rng) - 80));
    }
    const double z_lo = 60 * unit(rng), z_hi = z_lo + 100 * unit(rng);
    std::optional<Scene::Floor> floor;
    if (h % 2) {
      floor = Scene::Floor{centre, Vec2(unit(rng) - 0.5, unit(rng) - 0.5), z_lo + 20 * unit(rng)};
    }
    const auto above = [&](const Vec2& x) {
      return floor ? std::max(z_lo, floor->z0 + floor->gradient.dot(x - floor->origin)) : z_lo;
    };
    std::vector<int> list;
    scene.prisms_touching(pts, z_lo, z_hi, list, floor);
    ++hulls;
    listed += list.size();
    const auto inside = [&] {
      std::vector<double> wts(pts.size());
      double sum = 0;
      for (double& x : wts) sum += (x = unit(rng));
      Vec2 p(0, 0);
      for (std::size_t k = 0; k < pts.size(); ++k) p += pts[k] * (wts[k] / sum);
      return p;
    };
    for (int k = 0; k < 20; ++k) {
      const Vec2 a = inside(), b = inside();
      const double za = above(a), zb = above(b);
      if (za > z_hi || zb > z_hi) continue;
      // Over a floor: within 4 m of it (where a floor set too high would lose prisms).
      const auto height = [&](double z) {
        return z + std::min(z_hi - z, (floor ? 4.0 : z_hi - z) * unit(rng));
      };
      const Vec3 p(a.x(), a.y(), height(za));
      const Vec3 q(b.x(), b.y(), height(zb));
      for (std::size_t i = 0; i < scene.prisms().size(); ++i) {
        if (!segment_hits_prism(scene.prisms()[i], p, q)) continue;
        ++hits;
        floor_hits += floor.has_value();
        if (std::find(list.begin(), list.end(), static_cast<int>(i)) == list.end()) ++missing;
      }
    }
  }
  EXPECT_EQ(missing, 0u);
  EXPECT_GT(hits, 500u);
  EXPECT_GT(floor_hits, 200u);
  // A list is a superset, not everything (1,231 prisms in the model).
  EXPECT_LT(listed / hulls, scene.prisms().size() / 4);
}

// Walls facing each of 8 satellites (low to high): the face raster of every prism not wholly
// behind the wall's plane (neighbours crossing the plane included: clipped, with an Uncertain
// band where they touch the face), against the exact test of a leg at a random face point P:
// leg 2 from 1 mm off P towards the satellite; leg 1 from the receiver R on the 30 m layer
// whose reflection point is P (R on the line from the mirrored satellite through P) to 1 mm
// short of P.
void face_shadow_agrees(bool leg1) {
  const Manhattan& m = manhattan();
  const Scene& scene = *m.scene;
  constexpr double kLayer = 30.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t points = 0, uncertain = 0, blocked = 0, wrong = 0;
  std::vector<Vec3> sats = m.sats;
  std::sort(sats.begin(), sats.end(), [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); });
  for (std::size_t k = 0; k < sats.size(); k += sats.size() / 8) {
    const Vec3& s = sats[k];
    for (std::size_t wi = 0; wi < scene.walls().size(); wi += 97) {
      const Wall& w = scene.walls()[wi];
      if (!((s.head<2>() - w.a).dot(w.normal) > 0) || w.top < kLayer) continue;
      const double low = std::max(w.base, kLayer);
      std::vector<int> front;
      for (std::size_t p = 0; p < scene.prisms().size(); ++p) {
        bool any = false;
        for (const Vec2& v : scene.prisms()[p].rings[0]) any |= (v - w.a).dot(w.normal) > 1e-7;
        if (any) front.push_back(static_cast<int>(p));
      }
      // Parts of prisms nearer the plane than 1e-7 m are out of the legs' reach when the legs
      // end >= 1e-6 m out (1 mm x the sine of the incidence, the same for both legs); else
      // nothing is.
      const double ds = (s.head<2>() - w.a).dot(w.normal);
      const double sine = ds / (s - Vec3(w.a.x(), w.a.y(), w.base)).norm();
      Vec3 mirrored = s;
      mirrored.head<2>() -= 2.0 * ds * w.normal;
      detail::FaceLeg leg{s};
      if (leg1) leg = {mirrored, true, kLayer};
      const detail::FaceShadow face(scene, w, leg, low, front, 0.5e-3 * sine >= 1e-6 ? 1e-7 : 0.0);
      for (int n = 0; n < 200; ++n) {
        const double u = unit(rng), h = low + (w.top - low) * unit(rng);
        const Vec2 xy = w.a + (w.b - w.a) * u;
        const Vec3 p(xy.x(), xy.y(), h);
        Vec3 from, to;
        if (leg1) {
          from = mirrored + (p - mirrored) * ((mirrored.z() - kLayer) / (mirrored.z() - h));
          if (scene.prism_containing(from) >= 0) continue;  // receivers in buildings: untraced
          to = detail::leg1_end(from, p);
        } else {
          from = detail::leg2_start(p, s);
          to = s;
        }
        const detail::DirectState st = face.at(u, h);
        ++points;
        if (st == detail::DirectState::Uncertain) {
          ++uncertain;
          continue;
        }
        int hint = -1;
        const bool hit = scene.segment_blocked_among(front, from, to, hint) >= 0;
        blocked += hit;
        if (hit != (st == detail::DirectState::Blocked)) ++wrong;
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(blocked, points / 20);  // low satellites: faces in the shadow of the opposite side
  // Every prism not behind the wall is on these rasters (the engine's are fewer: those under
  // the leg sweep): 1 m cells with half-cell margins, bands where neighbours touch the face.
  // Measured 22.9 % (leg 2) and 33.0 % (leg 1: more neighbours sharing the wall's plane are in
  // reach of legs that descend to the layer); a raster that is mostly Uncertain would be
  // correct and useless.
  EXPECT_LT(uncertain, points * 2 / 5);
  std::printf("face shadow, leg %d: %zu points, %.1f %% uncertain, %.1f %% blocked\n", leg1 ? 1 : 2,
              points, 100.0 * uncertain / points, 100.0 * blocked / points);
}

TEST(GridTracerParts, FaceShadowAgreesWithTheExactLegTestLeg2) {
  face_shadow_agrees(false);
}

TEST(GridTracerParts, FaceShadowAgreesWithTheExactLegTestLeg1) {
  face_shadow_agrees(true);
}

// A result reused from one call to the next (as the map stage does across epochs) gives what a
// new one gives, whether the layer is the one traced before (its inside mask kept) or not:
// another height, another origin, another scene over the same model.
TEST(GridTracerParts, ReusedResultEqualsANewOne) {
  const Manhattan& m = manhattan();
  const auto fast = make_fast_engine(*m.scene);
  const std::vector<Vec3> sats(m.sats.begin(), m.sats.begin() + 6);
  GridLayer low = m.grid, high = m.grid, shifted = m.grid;
  low.z = 2.0, high.z = 30.0, shifted.z = 30.0;
  low.nx = low.ny = high.nx = high.ny = shifted.nx = shifted.ny = 80;
  shifted.x0 += 37.0;
  const auto same = [](const GridResult& a, const GridResult& b) {
    return a.cls == b.cls && a.wall == b.wall && a.inside == b.inside &&
           std::equal(a.extra_path_m.begin(), a.extra_path_m.end(), b.extra_path_m.begin(),
                      [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); });
  };
  GridResult kept;
  std::size_t inside_low = 0, inside_high = 0;
  for (const GridLayer* g : {&low, &high, &high, &shifted, &low}) {
    fast->trace_grid(*g, sats, kept);
    const GridResult fresh = fast->trace_grid(*g, sats);
    EXPECT_TRUE(same(kept, fresh)) << "layer at z " << g->z << ", x0 " << g->x0;
    std::size_t& n = g == &low ? inside_low : inside_high;
    n = static_cast<std::size_t>(std::count(fresh.inside.begin(), fresh.inside.end(), 1));
  }
  EXPECT_GT(inside_low, inside_high);  // the masks differ: a stale one would be caught
  const Scene other(m.model);          // same model, another scene: its own mask
  make_fast_engine(other)->trace_grid(high, sats, kept);
  EXPECT_TRUE(same(kept, fast->trace_grid(high, sats)));
}
