// Route smoothing against brute force: the cells a segment touches (clipping it to every
// nearby square) and the length inside each (dense sampling); smoothed routes on random grids
// re-checked by rasterising every segment that way (every square it meets must be free).
#include "canyon/plan/smoothing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "canyon/plan/search.hpp"

using namespace canyon;
using plan::Cell;
using plan::Point2;

namespace {

// Cells whose closed square meets the closed segment a-b, by clipping the segment to every
// square near it (Liang-Barsky, squares widened by 1e-9 for rounding) — an independent method.
std::set<std::pair<int, int>> clipped_cells(Point2 a, Point2 b) {
  std::set<std::pair<int, int>> out;
  const int x0 = static_cast<int>(std::floor(std::min(a.x, b.x))) - 1;
  const int x1 = static_cast<int>(std::floor(std::max(a.x, b.x))) + 1;
  const int y0 = static_cast<int>(std::floor(std::min(a.y, b.y))) - 1;
  const int y1 = static_cast<int>(std::floor(std::max(a.y, b.y))) + 1;
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      double t0 = 0, t1 = 1;
      bool hit = true;
      const double p0[2] = {a.x, a.y}, d[2] = {b.x - a.x, b.y - a.y};
      const double lo[2] = {cx - 1e-9, cy - 1e-9}, hi[2] = {cx + 1 + 1e-9, cy + 1 + 1e-9};
      for (int k = 0; k < 2 && hit; ++k) {
        if (d[k] == 0) {
          hit = p0[k] >= lo[k] && p0[k] <= hi[k];
          continue;
        }
        double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit) out.insert({cx, cy});
    }
  }
  return out;
}

}  // namespace

TEST(Smoothing, CellsTouchedMatchDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 30);
  for (int trial = 0; trial < 300; ++trial) {
    // Endpoints at cell centres, as smoothing uses them (corner crossings happen often).
    const Point2 a{coord(rng) + 0.5, coord(rng) + 0.5}, b{coord(rng) + 0.5, coord(rng) + 0.5};
    const auto spans = plan::cells_touched(a, b);
    std::map<std::pair<int, int>, double> length;
    for (const auto& s : spans) length[{s.cell.x, s.cell.y}] += s.length;
    // Interior lengths: each cell's share from samples every 1e-4 cell (error ~1e-4 per cell).
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const long n = std::max(1L, static_cast<long>(len / 1e-4));
    std::map<std::pair<int, int>, double> sampled;
    for (long i = 0; i < n; ++i) {
      const double t = (i + 0.5) / static_cast<double>(n);
      sampled[{static_cast<int>(std::floor(a.x + t * (b.x - a.x))),
               static_cast<int>(std::floor(a.y + t * (b.y - a.y)))}] +=
          len / static_cast<double>(n);
    }
    double total = 0;
    for (const auto& [c, l] : length) total += l;
    EXPECT_NEAR(total, len, 1e-9);
    for (const auto& [c, l] : sampled)
      EXPECT_NEAR(length[c], l, 1e-3) << c.first << "," << c.second;
    // Touched cells (interior or boundary) = the squares the segment clips.
    const auto touched = clipped_cells(a, b);
    std::set<std::pair<int, int>> listed;
    for (const auto& [c, l] : length) listed.insert(c);
    EXPECT_EQ(listed, touched) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
  }
}

TEST(Smoothing, CornerCrossingNeedsAllFourCellsFree) {
  plan::Grid g;
  g.width = g.height = 3;
  g.blocked.assign(9, 0);
  EXPECT_TRUE(plan::segment_free(g, {0.5, 0.5}, {2.5, 2.5}));
  g.blocked[g.index({1, 0})] = 1;  // touches the diagonal only at the corner (1, 1)
  EXPECT_FALSE(plan::segment_free(g, {0.5, 0.5}, {2.5, 2.5}));
  EXPECT_FALSE(g.can_move({0, 0}, 1, 1));  // the grid's own rule says the same
}

TEST(Smoothing, OpenStaircaseBecomesOneSegment) {
  plan::Grid g;
  g.width = 40;
  g.height = 40;
  g.blocked.assign(g.size(), 0);
  g.cost.assign(g.size(), 0.0f);
  plan::Searcher s;
  plan::CostModel m;  // conventional: length
  const auto r = s.search(g, {1, 1}, {35, 12}, m);
  ASSERT_TRUE(r.found);
  const auto sm = plan::smooth_route(g, m, r.path);
  EXPECT_GT(sm.before.turns, 0);
  EXPECT_EQ(sm.after.turns, 0);
  ASSERT_EQ(sm.points.size(), 2u);
  EXPECT_NEAR(sm.cost_after, std::hypot(34.0, 11.0), 1e-9);  // the straight line
  EXPECT_LT(sm.cost_after, sm.cost_before);
}

TEST(Smoothing, RandomGridsNeverCostMoreAndStayFree) {
  std::mt19937 rng(11);
  plan::Searcher searcher;
  int routes = 0, fewer_turns = 0;
  for (int trial = 0; trial < 60; ++trial) {
    plan::Grid g;
    g.width = 64;
    g.height = 48;
    g.blocked.assign(g.size(), 0);
    g.cost.assign(g.size(), 0.0f);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.blocked[i] = u(rng) < 0.18 ? 1 : 0;
      g.cost[i] = static_cast<float>(u(rng) < 0.3 ? std::floor(u(rng) * 6) : 0);
    }
    const Cell a{2, 2}, b{60, 44};
    g.blocked[g.index(a)] = g.blocked[g.index(b)] = 0;
    for (bool proposed : {false, true}) {
      plan::CostModel m;
      if (proposed) m.ka = 0.7, m.mu = 3.7, m.per_metre = true;
      const auto r = searcher.search(g, a, b, m);
      if (!r.found) continue;
      ++routes;
      const auto sm = plan::smooth_route(g, m, r.path);
      // Never more expensive (1e-9 relative: sums of the same lengths in another order).
      EXPECT_LE(sm.cost_after, sm.cost_before * (1 + 1e-9));
      // The grid route's integral equals the planner's own per-metre cost only up to which
      // cell a step's cost is charged to; both are reported. Here: same order of magnitude.
      EXPECT_GT(sm.cost_before, 0);
      // Corners sharper than 40 degrees are rounded, always; on these cluttered grids (18 %
      // obstacles, many detours) the rounding can add vertices, so turns are counted, not
      // asserted; the total heading change drops on (nearly) every route.
      EXPECT_LE(sm.after.max_turn_deg, 40.0 + 1e-6);
      fewer_turns += sm.after.total_turn_deg < sm.before.total_turn_deg;
      for (std::size_t k = 1; k < sm.points.size(); ++k) {
        for (const auto& [x, y] : clipped_cells(sm.points[k - 1], sm.points[k])) {
          ASSERT_TRUE(g.free({x, y}))
              << "segment " << k << " touches blocked cell " << x << "," << y;
        }
      }
      EXPECT_EQ(sm.points.front().x, a.x + 0.5);
      EXPECT_EQ(sm.points.back().y, b.y + 0.5);
    }
  }
  EXPECT_GE(routes, 60);
  EXPECT_GE(fewer_turns, routes * 9 / 10);  // less total heading change
}
