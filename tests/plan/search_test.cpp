// Grid search against independent references: the Moving AI optimal lengths of the shared
// Boston and Paris maps (8-connected, no corner cutting), and a plain Dijkstra written here
// (std::priority_queue, no heuristic, no shared code) for the proposed cost on random grids.
#include "canyon/plan/search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>

#include "canyon/core/error.hpp"
#include "canyon/plan/landmarks.hpp"
#include "canyon/plan/moving_ai.hpp"
#include "canyon/plan/shortest_path_tree.hpp"
#include "grid_moves.hpp"  // the open lists (internal to libs/plan)
#include "test_data.hpp"

using namespace canyon;

namespace {

// A random w x h grid: each cell blocked with probability p, then its cost from `cost(u)` with u
// a uniform [0, 1) draw (in that order per cell: the tests' random sequences depend on it).
template <class CostOf>
plan::Grid random_grid(std::mt19937& rng, int w, int h, double p, CostOf cost) {
  std::uniform_real_distribution<double> u(0, 1);
  plan::Grid g;
  g.width = w;
  g.height = h;
  g.blocked.resize(g.size());
  g.cost.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.blocked[i] = u(rng) < p;
    g.cost[i] = static_cast<float>(cost([&] { return u(rng); }));
  }
  return g;
}

}  // namespace

TEST(GridSearch, ConventionalMatchesMovingAiOptimalLengths) {
  plan::Searcher searcher;
  long problems = 0;
  for (const char* name : {"Boston_0_256", "Boston_0_512", "Paris_1_256"}) {
    const auto grid = plan::read_moving_ai_map(test::shared(std::string("grids/") + name + ".map"));
    const auto scen =
        plan::read_moving_ai_scen(test::shared(std::string("grids/") + name + ".map.scen"));
    ASSERT_FALSE(scen.empty());
    double worst = 0;
    for (const auto& p : scen) {
      const auto r = searcher.search(grid, p.start, p.goal, {});
      ASSERT_TRUE(r.found) << name << " " << p.start.x << "," << p.start.y;
      // The scen files give 8 decimals; 1e-4 also covers the sum of many sqrt(2) steps.
      worst = std::max(worst, std::abs(r.length_m - p.optimal));
      EXPECT_NEAR(r.cost, r.length_m, 1e-9);
      ++problems;
    }
    EXPECT_LT(worst, 1e-4) << name;
    std::printf("%s: %zu problems, worst |length - optimal| = %.2e\n", name, scen.size(), worst);
  }
  EXPECT_GT(problems, 1000);
}

namespace {
// Reference: Dijkstra over the same moves and cost, from scratch.
double dijkstra(const plan::Grid& g, plan::Cell s, plan::Cell t, const plan::CostModel& m) {
  std::vector<double> dist(g.size(), INFINITY);
  using Q = std::pair<double, std::size_t>;
  std::priority_queue<Q, std::vector<Q>, std::greater<Q>> q;
  dist[g.index(s)] = 0;
  q.push({0, g.index(s)});
  while (!q.empty()) {
    auto [d, k] = q.top();
    q.pop();
    if (d > dist[k]) continue;
    const int x = static_cast<int>(k % static_cast<std::size_t>(g.width));
    const int y = static_cast<int>(k / static_cast<std::size_t>(g.width));
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        const plan::Cell n{x + dx, y + dy};
        if (!g.free(n)) continue;
        if (dx && dy && (!g.free({x + dx, y}) || !g.free({x, y + dy}))) continue;
        const double len = (dx && dy ? std::sqrt(2.0) : 1.0) * m.cell_m;
        const double cp = g.cost[g.index(n)];
        const double step = m.per_metre ? ((1 - m.ka) + m.ka * m.mu * cp) * len
                                        : (1 - m.ka) * len + m.ka * m.mu * cp;
        if (d + step < dist[g.index(n)]) {
          dist[g.index(n)] = d + step;
          q.push({d + step, g.index(n)});
        }
      }
    }
  }
  return dist[g.index(t)];
}
}  // namespace

TEST(GridSearch, ProposedCostEqualsDijkstraOnRandomGrids) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  plan::Searcher searcher;
  long compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    plan::Grid g = random_grid(rng, 40 + trial % 7, 35 + trial % 5, 0.25,
                               [](auto next) { return std::floor(next() * 6); });  // CP 0..5
    plan::CostModel m;
    m.cell_m = 2.0;
    m.ka = 0.7;
    m.per_metre = trial % 2 == 1;
    const plan::Cell s{static_cast<int>(u(rng) * g.width), static_cast<int>(u(rng) * g.height)};
    const plan::Cell t{static_cast<int>(u(rng) * g.width), static_cast<int>(u(rng) * g.height)};
    g.blocked[g.index(s)] = g.blocked[g.index(t)] = 0;
    const double ref = dijkstra(g, s, t, m);
    const auto r = searcher.search(g, s, t, m);
    if (!std::isfinite(ref)) {
      EXPECT_FALSE(r.found);
      continue;
    }
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.cost, ref, 1e-9 * std::max(1.0, ref)) << "trial " << trial;
    // The path is valid and its cost is what the search reports.
    const auto path_cost = [&](const plan::SearchResult& res) {
      double cost = 0;
      for (std::size_t i = 1; i < res.path.size(); ++i) {
        const auto a = res.path[i - 1], b = res.path[i];
        EXPECT_LE(std::abs(a.x - b.x), 1);
        EXPECT_LE(std::abs(a.y - b.y), 1);
        EXPECT_TRUE(g.free(b));
        const bool diag = a.x != b.x && a.y != b.y;
        if (diag) {
          EXPECT_TRUE(g.free({b.x, a.y}) && g.free({a.x, b.y})) << "corner cut";
        }
        const double len = (diag ? std::sqrt(2.0) : 1.0) * m.cell_m;
        const double cp = g.cost[g.index(b)];
        cost += m.per_metre ? ((1 - m.ka) + m.ka * m.mu * cp) * len
                            : (1 - m.ka) * len + m.ka * m.mu * cp;
      }
      return cost;
    };
    EXPECT_NEAR(path_cost(r), r.cost, 1e-9 * std::max(1.0, r.cost));
    // The paper's Manhattan bound (not admissible on 8-connected grids; searched with the 4-ary
    // heap): a valid route, costed as reported, never cheaper than the optimum.
    m.heuristic = plan::Heuristic::Manhattan;
    const auto paper = searcher.search(g, s, t, m);
    ASSERT_TRUE(paper.found);
    EXPECT_EQ(paper.path.front(), s);
    EXPECT_EQ(paper.path.back(), t);
    EXPECT_NEAR(path_cost(paper), paper.cost, 1e-9 * std::max(1.0, paper.cost));
    EXPECT_GE(paper.cost, ref - 1e-9 * std::max(1.0, ref));
    // Dijkstra mode (no heuristic) agrees and expands at least as many nodes.
    m.heuristic = plan::Heuristic::None;
    const auto d = searcher.search(g, s, t, m);
    EXPECT_NEAR(d.cost, ref, 1e-9 * std::max(1.0, ref));
    EXPECT_GE(d.expanded, r.expanded);
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

TEST(GridSearch, NoCornerCuttingAndBlockedEnds) {
  plan::Grid g;
  g.width = g.height = 3;
  g.blocked = {0, 1, 0,  //
               0, 0, 0,  //
               0, 0, 0};
  plan::Searcher s;
  // Around the obstacle at (1,0): with corner cutting (0,0)-(1,1)-(2,0) would be 2 sqrt 2;
  // without, both diagonals clip (1,0), so the route is four orthogonal steps.
  const auto r = s.search(g, {0, 0}, {2, 0}, {});
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.length_m, 4.0, 1e-12);
  EXPECT_EQ(r.path.size(), 5u);
  EXPECT_FALSE(s.search(g, {1, 0}, {2, 2}, {}).found);  // start in an obstacle
}

TEST(MovingAi, BadFilesNameFileAndLine) {
  test::ScratchDir dir;
  const auto bad = dir.write("bad.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.X.\n");
  try {
    plan::read_moving_ai_map(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("unknown terrain 'X'"), std::string::npos);
  }
  const auto short_map = dir.write("short.map", "type octile\nheight 3\nwidth 3\nmap\n...\n");
  EXPECT_THROW(plan::read_moving_ai_map(short_map), InputError);
}

TEST(ShortestPathTree, RoutesCostWhatASearchFinds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  plan::Searcher searcher;
  long compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    plan::Grid g = random_grid(rng, 50, 40, 0.2, [](auto next) { return std::floor(next() * 5); });
    plan::CostModel m;
    m.cell_m = 1.5;
    m.ka = trial % 3 == 0 ? 0.0 : 0.7;  // conventional and proposed
    m.per_metre = trial % 2 == 1;
    const plan::Cell depot{25, 20};
    g.blocked[g.index(depot)] = 0;
    const plan::ShortestPathTree from(g, depot, m, plan::TreeDirection::FromRoot);
    const plan::ShortestPathTree to(g, depot, m, plan::TreeDirection::ToRoot);
    for (int k = 0; k < 20; ++k) {
      const plan::Cell c{static_cast<int>(u(rng) * g.width), static_cast<int>(u(rng) * g.height)};
      const auto out = searcher.search(g, depot, c, m);
      const auto back = searcher.search(g, c, depot, m);
      const auto t_out = from.route(c), t_back = to.route(c);
      ASSERT_EQ(out.found, t_out.found);
      ASSERT_EQ(back.found, t_back.found);
      if (!out.found) continue;
      EXPECT_NEAR(t_out.cost, out.cost, 1e-9 * std::max(1.0, out.cost));
      EXPECT_NEAR(t_back.cost, back.cost, 1e-9 * std::max(1.0, back.cost));
      EXPECT_EQ(t_out.path.front(), depot);
      EXPECT_EQ(t_out.path.back(), c);
      EXPECT_EQ(t_back.path.front(), c);
      EXPECT_EQ(t_back.path.back(), depot);
      ++compared;
    }
  }
  EXPECT_GT(compared, 150);
}

// Landmarks derive the tree towards a landmark from the tree from it (per-step cost): a route's
// reverse costs the same but for the CP of its two ends, so
//   cost(v -> L) = cost(L -> v) - ka mu CP(v) + ka mu CP(L)
// at every cell. Checked against a second Dijkstra in the other direction, on every cell of
// random grids; the per-metre variant breaks the identity (which is why it keeps two trees).
TEST(ShortestPathTree, ReverseTreeIsTheForwardTreeShiftedByEndCosts) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0, 1);
  long compared = 0, per_metre_differs = 0;
  for (int trial = 0; trial < 6; ++trial) {
    plan::Grid g = random_grid(rng, 60, 45, 0.2, [](auto next) { return std::floor(next() * 6); });
    plan::CostModel m;
    m.cell_m = 2;
    m.ka = 0.7;
    m.per_metre = trial >= 4;
    const plan::Cell root{30, 22};
    g.blocked[g.index(root)] = 0;
    const plan::ShortestPathTree from(g, root, m, plan::TreeDirection::FromRoot);
    const plan::ShortestPathTree to(g, root, m, plan::TreeDirection::ToRoot);
    const double w = m.ka * m.mu;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const plan::Cell c{x, y};
        ASSERT_EQ(from.reaches(c), to.reaches(c));
        if (!from.reaches(c)) continue;
        const double shifted =
            from.route(c).cost - w * g.cost[g.index(c)] + w * g.cost[g.index(root)];
        const double back = to.route(c).cost;
        if (m.per_metre) {
          per_metre_differs += std::abs(shifted - back) > 1e-6;
          continue;
        }
        EXPECT_NEAR(shifted, back, 1e-9 * std::max(1.0, back)) << x << "," << y;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 4000);
  EXPECT_GT(per_metre_differs, 100);
}

TEST(Landmarks, AltBoundedSearchStaysOptimalAndExpandsLess) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0, 1);
  plan::Searcher searcher;
  long plain = 0, alt = 0, compared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    plan::Grid g =
        random_grid(rng, 90, 70, 0.2, [](auto next) { return std::floor(next() * next() * 8); });
    plan::CostModel m;
    m.cell_m = 2;
    m.ka = 0.7;
    m.per_metre = trial % 2 == 1;
    const plan::Landmarks lm(g, m, 4);
    ASSERT_EQ(lm.size(), 4u);
    for (int k = 0; k < 25; ++k) {
      const plan::Cell s{static_cast<int>(u(rng) * g.width), static_cast<int>(u(rng) * g.height)};
      const plan::Cell t{static_cast<int>(u(rng) * g.width), static_cast<int>(u(rng) * g.height)};
      const auto a = searcher.search(g, s, t, m);
      const auto b = searcher.search(g, s, t, m, &lm);
      ASSERT_EQ(a.found, b.found);
      if (!a.found) continue;
      EXPECT_NEAR(b.cost, a.cost, 1e-9 * std::max(1.0, a.cost));
      plain += a.expanded;
      alt += b.expanded;
      ++compared;
    }
  }
  std::printf("ALT: %ld searches, %ld nodes expanded with landmarks vs %ld without\n", compared,
              alt, plain);
  EXPECT_GT(compared, 80);
  EXPECT_LT(alt, plain);
}

// The open lists against std::sort: the 4-ary heap pops any keys in order; the radix heap pops
// in order when every key pushed is at least the last one popped (Dijkstra, consistent A*),
// interleaving pushes and pops as a search does, with ties and keys from 0 to 1e6.
TEST(OpenLists, PopInKeyOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<plan::detail::OpenEntry> storage;
  plan::detail::QuadHeap quad(storage);
  std::vector<double> keys;
  for (int i = 0; i < 5000; ++i) {
    keys.push_back(i % 7 == 0 ? 42.0 : std::floor(u(rng) * 1e6) / 8);
    quad.push(keys.back(), static_cast<unsigned>(i));
  }
  std::sort(keys.begin(), keys.end());
  for (double k : keys) {
    ASSERT_FALSE(quad.empty());
    EXPECT_EQ(quad.pop().first, k);
  }
  EXPECT_TRUE(quad.empty());

  plan::detail::RadixHeap radix;
  std::vector<double> pushed, popped;
  double last = 0;
  for (int round = 0; round < 2000; ++round) {
    for (int k = 0; k < 3; ++k) {
      const double key = last + (k == 0 ? 0.0 : std::floor(u(rng) * 64) * 0.125 * (1 + round));
      radix.push(key, 0);
      pushed.push_back(key);
    }
    last = radix.pop().first;
    popped.push_back(last);
  }
  while (!radix.empty()) popped.push_back(radix.pop().first);
  ASSERT_EQ(popped.size(), pushed.size());
  EXPECT_TRUE(std::is_sorted(popped.begin(), popped.end()));
  std::sort(pushed.begin(), pushed.end());
  EXPECT_EQ(popped, pushed);
}
