// 3D planning against an independent Dijkstra over the same (cell, layer) graph, written here
// (std::map-free flat arrays, std::priority_queue, no heuristic), and against the paper's 2D +
// height routes lifted into the same graph: 3D can only be cheaper or equal.
#include "canyon/plan/search3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>

#include "canyon/plan/search.hpp"

using namespace canyon;
using plan::Cell;

namespace {

double dijkstra_3d(const plan::LayerStack& s, Cell a, Cell b, const plan::CostModel& m) {
  const int w = s.layers[0]->width, h = s.layers[0]->height, L = static_cast<int>(s.layers.size());
  const auto id = [&](int x, int y, int k) { return (k * h + y) * w + x; };
  std::vector<double> dist(static_cast<std::size_t>(w * h * L),
                           std::numeric_limits<double>::infinity());
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  dist[static_cast<std::size_t>(id(a.x, a.y, 0))] = 0;
  q.push({0, id(a.x, a.y, 0)});
  const auto cp = [&](int k, Cell c) {
    const auto& g = *s.layers[static_cast<std::size_t>(k)];
    return m.ka > 0 ? static_cast<double>(g.cost[g.index(c)]) : 0.0;
  };
  while (!q.empty()) {
    const auto [d, v] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(v)]) continue;
    const int k = v / (w * h), y = (v % (w * h)) / w, x = v % w;
    const auto& g = *s.layers[static_cast<std::size_t>(k)];
    const auto push = [&](int nx, int ny, int nk, double len) {
      const double nd = d + plan::step_cost(m, len, cp(nk, {nx, ny}));
      auto& slot = dist[static_cast<std::size_t>(id(nx, ny, nk))];
      if (nd < slot) {
        slot = nd;
        q.push({nd, id(nx, ny, nk)});
      }
    };
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        // No corner cutting, written out: target free, and for a diagonal both orthogonals.
        if (!g.free({x + dx, y + dy})) continue;
        if (dx && dy && (!g.free({x + dx, y}) || !g.free({x, y + dy}))) continue;
        push(x + dx, y + dy, k, (dx && dy ? std::sqrt(2.0) : 1.0) * m.cell_m);
      }
    for (int nk : {k - 1, k + 1}) {
      if (nk < 0 || nk >= L || !s.layers[static_cast<std::size_t>(nk)]->free({x, y})) continue;
      push(x, y, nk,
           std::abs(s.heights_m[static_cast<std::size_t>(nk)] -
                    s.heights_m[static_cast<std::size_t>(k)]));
    }
  }
  return dist[static_cast<std::size_t>(id(b.x, b.y, 0))];
}

}  // namespace

TEST(Search3d, MatchesDijkstraAndNeverLosesToTwoDPlusHeight) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  plan::Searcher searcher;
  int cases = 0, strictly_better = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<plan::Grid> grids(4);
    const std::vector<double> heights = {2, 10, 30, 60};
    for (std::size_t k = 0; k < grids.size(); ++k) {
      auto& g = grids[k];
      g.width = 36;
      g.height = 28;
      g.blocked.assign(g.size(), 0);
      g.cost.assign(g.size(), 0.0f);
      for (std::size_t i = 0; i < g.size(); ++i) {
        // Fewer obstacles and less CP higher up, as over a city.
        g.blocked[i] = u(rng) < 0.25 / static_cast<double>(k + 1) ? 1 : 0;
        g.cost[i] = static_cast<float>(
            u(rng) < 0.5 / static_cast<double>(k + 1) ? std::floor(u(rng) * 5) : 0);
      }
    }
    const Cell a{1, 1}, b{34, 26};
    for (auto& g : grids) g.blocked[g.index(a)] = g.blocked[g.index(b)] = 0;
    plan::LayerStack stack;
    for (const auto& g : grids) stack.layers.push_back(&g);
    stack.heights_m = heights;
    for (bool per_metre : {false, true}) {
      plan::CostModel m;
      m.cell_m = 2.0;
      m.ka = 0.7;
      m.per_metre = per_metre;
      const auto r = plan::search_3d(stack, a, b, m);
      const double ref = dijkstra_3d(stack, a, b, m);
      if (!std::isfinite(ref)) {
        EXPECT_FALSE(r.found);
        continue;
      }
      ASSERT_TRUE(r.found);
      ++cases;
      EXPECT_NEAR(r.cost, ref, 1e-9 * ref);  // optimal (admissible, consistent heuristic)
      EXPECT_EQ(r.path.front(), (plan::Node3{a, 0}));
      EXPECT_EQ(r.path.back(), (plan::Node3{b, 0}));
      // Every 2D + height route, lifted into the 3D graph, costs at least as much.
      double best_2d = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 4; ++k) {
        const auto s2 = searcher.search(grids[static_cast<std::size_t>(k)], a, b, m);
        if (!s2.found) continue;
        const double lifted = plan::lifted_route_cost(stack, k, s2.path, m);
        EXPECT_LE(r.cost, lifted * (1 + 1e-12)) << "layer " << k;
        best_2d = std::min(best_2d, lifted);
      }
      strictly_better += r.cost < best_2d * (1 - 1e-9);
    }
  }
  EXPECT_GE(cases, 60);
  EXPECT_GT(strictly_better, 0);  // the extra freedom is used somewhere
  std::printf("%d cases, 3D strictly cheaper than the best 2D + height route in %d\n", cases,
              strictly_better);
}

TEST(Search3d, LiftedCostOfAFlatRouteIsItsClimbCruiseAndDescent) {
  plan::Grid g;
  g.width = 5;
  g.height = 1;
  g.blocked.assign(5, 0);
  g.cost.assign(5, 1.0f);
  plan::LayerStack s{{&g, &g}, {10, 40}};
  plan::CostModel m;
  m.cell_m = 2;
  m.ka = 0.5;
  m.mu = 2;
  m.per_metre = false;
  const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 0}};
  // Per step: (1 - ka) length + ka mu cp. Climb 30 m, two 2 m steps, descent 30 m.
  EXPECT_DOUBLE_EQ(plan::lifted_route_cost(s, 1, path, m),
                   (0.5 * 30 + 1) + 2 * (0.5 * 2 + 1) + (0.5 * 30 + 1));
  EXPECT_THROW(plan::search_3d(plan::LayerStack{{&g, &g}, {40, 10}}, {0, 0}, {4, 0}, m),
               std::invalid_argument);
}
