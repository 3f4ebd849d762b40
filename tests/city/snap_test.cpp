// Points at walls (snap.hpp): moved out by the depth plus the clearance when at most snap_m
// inside, refused (naming the building and the depth) beyond; courtyards are outside; between
// two close buildings the point goes where there is room.
#include "canyon/city/snap.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace canyon::city;

namespace {

Building box(const std::string& id, double x0, double y0, double x1, double y1, double top = 20) {
  Building b;
  b.id = id;
  b.footprint.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  b.base_m = 0;
  b.top_m = top;
  return b;
}

bool inside_any(const CityModel& m, double x, double y) {
  for (const auto& b : m.buildings) {
    const auto& r = b.footprint.outer;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& p : r)
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    bool in = x > x0 && x < x1 && y > y0 && y < y1;
    for (const auto& h : b.footprint.holes) {
      double hx0 = 1e300, hx1 = -1e300, hy0 = 1e300, hy1 = -1e300;
      for (const auto& p : h)
        hx0 = std::min(hx0, p.x), hx1 = std::max(hx1, p.x), hy0 = std::min(hy0, p.y),
        hy1 = std::max(hy1, p.y);
      if (x > hx0 && x < hx1 && y > hy0 && y < hy1) in = false;
    }
    if (in) return true;
  }
  return false;
}

}  // namespace

// A 40 x 40 m block; points 0.5, 2.9 and 3.5 m inside its west wall (x = 0), well away from
// the other walls: the first two move due west to 0.25 m outside (shift = depth + 0.25 m), the
// third stays inside with its depth; snap_m = 0 refuses even 0.5 m.
TEST(Snap, DepthsAgainstTheTolerance) {
  CityModel m;
  m.buildings = {box("block", 0, 0, 40, 40)};
  for (double depth : {0.5, 2.9}) {
    const SnapResult s = snap_outside(m, depth, 20, 1.5, 3.0);
    EXPECT_TRUE(s.was_inside && s.moved) << depth;
    EXPECT_EQ(s.building, "block");
    EXPECT_NEAR(s.depth_m, depth, 1e-9);
    EXPECT_NEAR(s.x, -kSnapClearanceM, 1e-9);
    EXPECT_NEAR(s.y, 20, 1e-9);
    EXPECT_NEAR(s.shift_m, depth + kSnapClearanceM, 1e-9);
  }
  const SnapResult deep = snap_outside(m, 3.5, 20, 1.5, 3.0);
  EXPECT_TRUE(deep.was_inside);
  EXPECT_FALSE(deep.moved);
  EXPECT_NEAR(deep.depth_m, 3.5, 1e-9);
  EXPECT_EQ(deep.x, 3.5);
  const SnapResult off = snap_outside(m, 0.5, 20, 1.5, 0.0);
  EXPECT_TRUE(off.was_inside);
  EXPECT_FALSE(off.moved);
  // Above the roof the point is not inside anything.
  EXPECT_FALSE(snap_outside(m, 10, 20, 25, 3.0).was_inside);
  // Outside already: untouched.
  const SnapResult out = snap_outside(m, -1, 20, 1.5, 3.0);
  EXPECT_FALSE(out.was_inside || out.moved);
  EXPECT_EQ(out.x, -1);
}

// A courtyard is outside; a point in the ring 1 m from the courtyard's wall moves into the
// courtyard (its nearest free point), not 9 m out to the street.
TEST(Snap, CourtyardIsOutsideAndTheNearestWayOut) {
  CityModel m;
  Building ring = box("ring", 0, 0, 40, 40);
  ring.footprint.holes = {{{10, 10}, {10, 30}, {30, 30}, {30, 10}}};  // clockwise
  m.buildings = {ring};
  EXPECT_FALSE(snap_outside(m, 20, 20, 1.5, 3.0).was_inside);
  const SnapResult s = snap_outside(m, 9, 20, 1.5, 3.0);
  ASSERT_TRUE(s.moved);
  EXPECT_NEAR(s.x, 10 + kSnapClearanceM, 1e-9);
  EXPECT_NEAR(s.shift_m, 1 + kSnapClearanceM, 1e-9);
  EXPECT_FALSE(inside_any(m, s.x, s.y));
}

// Two buildings with a 2 m gap: a point 0.4 m inside A's wall facing the gap moves into the
// gap. With a 0.3 m gap (less than twice the clearance) there is no room there: the point goes
// out by another wall, farther, still outside both and the clearance from every wall.
TEST(Snap, BetweenTwoCloseBuildings) {
  CityModel wide;
  wide.buildings = {box("A", 0, 0, 20, 20), box("B", 22, 0, 42, 20)};
  const SnapResult s = snap_outside(wide, 19.6, 10, 1.5, 3.0);
  ASSERT_TRUE(s.moved);
  EXPECT_NEAR(s.x, 20 + kSnapClearanceM, 1e-9);
  EXPECT_FALSE(inside_any(wide, s.x, s.y));

  CityModel narrow;
  narrow.buildings = {box("A", 0, 0, 20, 20), box("B", 20.3, 0, 40.3, 20)};
  const SnapResult t = snap_outside(narrow, 19.6, 18, 1.5, 3.0);
  ASSERT_TRUE(t.moved);
  EXPECT_FALSE(inside_any(narrow, t.x, t.y));
  EXPECT_NEAR(t.y, 20 + kSnapClearanceM, 1e-9);  // out by the north wall, 2 m away
  EXPECT_NEAR(t.shift_m, 2 + kSnapClearanceM, 1e-9);
  // In the middle of that gap's depth, no wall within 3 m has room: refused.
  const SnapResult u = snap_outside(narrow, 19.6, 10, 1.5, 3.0);
  EXPECT_TRUE(u.was_inside);
  EXPECT_FALSE(u.moved);
}
