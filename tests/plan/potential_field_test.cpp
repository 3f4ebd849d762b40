// The potential-field baseline and its local-minimum escape on a grid with a trap: a U-shaped
// wall open away from the goal, the start inside it. Steepest descent stops at the bottom of
// the U (the paper's failure); the best-first escape floods the U, leaves by its mouth and
// reaches the goal, every move a legal one (8-connected, no corner cutting), and a goal walled
// off is reported as such rather than looped on.
#include "canyon/plan/potential_field.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using canyon::plan::Cell;
using canyon::plan::Grid;

namespace {

// 40 x 30 cells; the U: a wall at x = 25 (the side facing the goal) from y = 8 to 22, arms along
// y = 8 and y = 22 from x = 12 to 25. The goal lies east at (37, 15).
Grid trap() {
  Grid g;
  g.width = 40;
  g.height = 30;
  g.blocked.assign(g.size(), 0);
  for (int y = 8; y <= 22; ++y) g.blocked[g.index({25, y})] = 1;
  for (int x = 12; x <= 25; ++x) g.blocked[g.index({x, 8})] = g.blocked[g.index({x, 22})] = 1;
  return g;
}

void expect_legal(const Grid& g, const std::vector<Cell>& path) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int dx = path[k].x - path[k - 1].x, dy = path[k].y - path[k - 1].y;
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx || dy)) << k;
    ASSERT_TRUE(g.can_move(path[k - 1], dx, dy)) << k;
  }
}

}  // namespace

TEST(PotentialField, TrappedWithoutEscapeArrivesWithIt) {
  const Grid g = trap();
  const auto dist = canyon::plan::obstacle_distance(g);
  const Cell start{15, 15}, goal{37, 15};
  canyon::plan::PotentialOptions plain;
  plain.escape = false;
  const auto stuck = canyon::plan::potential_field(g, dist, start, goal, plain);
  EXPECT_FALSE(stuck.found);
  EXPECT_EQ(stuck.reason.rfind("local minimum at (", 0), 0u) << stuck.reason;
  EXPECT_EQ(stuck.local_minima, 1);
  // The minimum is inside the U, in front of its closed side.
  EXPECT_GT(stuck.path.back().x, 15);
  EXPECT_LT(stuck.path.back().x, 25);

  const auto out = canyon::plan::potential_field(g, dist, start, goal);
  ASSERT_TRUE(out.found) << out.reason;
  EXPECT_GE(out.local_minima, 1);
  EXPECT_GT(out.flooded, 0);
  EXPECT_EQ(out.path.front(), start);
  EXPECT_EQ(out.path.back(), goal);
  expect_legal(g, out.path);
  // It had to leave by the mouth (x < 12) or around an arm's end: west of the U's open side.
  bool left_the_u = false;
  for (const Cell& c : out.path) left_the_u |= c.x < 12 || c.y < 8 || c.y > 22;
  EXPECT_TRUE(left_the_u);
  double length = 0;
  for (std::size_t k = 1; k < out.path.size(); ++k)
    length += (out.path[k].x != out.path[k - 1].x && out.path[k].y != out.path[k - 1].y)
                  ? 1.41421356237
                  : 1.0;
  EXPECT_NEAR(out.length_cells, length, 1e-6);
}

TEST(PotentialField, WalledOffGoalFailsWithAReason) {
  Grid g = trap();
  // Wall the goal in: a closed ring around (37, 15).
  for (int x = 34; x <= 39; ++x) g.blocked[g.index({x, 12})] = g.blocked[g.index({x, 18})] = 1;
  for (int y = 12; y <= 18; ++y) g.blocked[g.index({34, y})] = 1;
  const auto dist = canyon::plan::obstacle_distance(g);
  const auto out = canyon::plan::potential_field(g, dist, {15, 15}, {37, 15});
  EXPECT_FALSE(out.found);
  EXPECT_NE(out.reason.find("no lower cell and no goal reachable"), std::string::npos)
      << out.reason;
}
