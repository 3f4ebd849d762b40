// The plan stage on a small synthetic store written with the store library: height selection
// reproduces a hand-computed P(h) table; obstacles and clearance are respected; bad requests
// fail alone with a reason.
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "canyon/core/error.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/tile_store.hpp"
#include "departure_window.hpp"
#include "manifest.hpp"
#include "plan_comparison.hpp"
#include "route_planner.hpp"
#include "slot_layers.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

constexpr int kCols = 20, kRows = 5;
constexpr double kPixel = 2.0, kLeft = 500000, kTop = 4500010;

// One slot, heights 10 m and 50 m, one tile: CP 2 / error 30 m at 10 m, CP 0 / error 5 m at
// 50 m; at 10 m the column x = 10 is a wall except its bottom row. With `second_slot`, slot "T"
// (15:00-16:00) follows with the same walls but CP 0 / error 5 m at both heights.
std::string synthetic_store(const test::ScratchDir& dir, bool second_slot = false) {
  const std::string store = dir.file("store");
  OGRSpatialReference srs;
  srs.importFromEPSG(32618);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  store::GridDefinition gd;
  gd.crs_wkt = wkt;
  CPLFree(wkt);
  gd.srs_id = 32618;
  gd.srs_name = "WGS 84 / UTM zone 18N";
  gd.origin_x = kLeft;
  gd.origin_y = kTop - kRows * kPixel;
  gd.resolution_m = kPixel;
  gd.tile_size = 256;
  gd.cells_x = kCols;
  gd.cells_y = kRows;
  store::TileStore ts = store::TileStore::open_writer(store);
  ts.define_grid(gd, {{0, 0, kLeft, gd.origin_y, kLeft + kCols * kPixel, kTop, kCols, kRows}});
  std::vector<store::SlotDef> slots = {{"S", "2026-04-27T14:00:00Z", "2026-04-27T15:00:00Z", 4}};
  if (second_slot) slots.push_back({"T", "2026-04-27T15:00:00Z", "2026-04-27T16:00:00Z", 4});
  ts.define_slots(slots);
  ts.define_heights({{0, 10.0, "h010m", "ground", {}}, {1, 50.0, "h050m", "ground", {}}});
  store::StoreRun run = ts.begin_run({"synthetic", "-", "-", "[]", "", "", 2});
  std::vector<std::pair<store::UnitKey, std::string>> expected;
  for (const auto& sl : slots) {
    expected.push_back({{sl.id, 0, 0, 0}, sl.id + "f0"});
    expected.push_back({{sl.id, 1, 0, 0}, sl.id + "f1"});
  }
  run.expect(expected);
  store::RasterGrid g{gd.crs_wkt, kLeft, kTop, kPixel, kCols, kRows};
  const std::vector<store::VariableDef> variables = {{"error_max_m", "m", "", "values", 1},
                                                     {"error_mean_m", "m", "", "values", 2},
                                                     {"cp", "", "", "values", 3},
                                                     {"n_sats_used", "", "", "values", 4},
                                                     {"hdop", "", "", "values", 5},
                                                     {"error_p95_m", "m", "", "values", 6},
                                                     {"mask", "", "", "mask", 1}};
  ts.define_variables(variables);
  for (std::size_t unit = 0; unit < 2 * slots.size(); ++unit) {
    const int h = static_cast<int>(unit % 2);
    const std::string slot = slots[unit / 2].id;
    const bool busy = h == 0 && slot == "S";  // the only layer with CP and large errors
    const std::size_t n = kCols * kRows;
    std::vector<float> err(n, busy ? 30.f : 5.f), cp(n, busy ? 2.f : 0.f), ones(n, 1.f);
    std::vector<unsigned char> mask(n, 0);
    if (h == 0) {
      for (int row = 0; row < kRows - 1; ++row) {
        mask[static_cast<std::size_t>(row * kCols + 10)] = 1;
        err[static_cast<std::size_t>(row * kCols + 10)] =
            cp[static_cast<std::size_t>(row * kCols + 10)] = -9999.f;
      }
    }
    store::UnitData d;
    d.grid = g;
    d.bands = {{"error_max_m", "m", "", err.data()},
               {"error_mean_m", "m", "", err.data()},
               {"cp", "", "", cp.data()},
               {"n_sats_used", "", "", ones.data()},
               {"hdop", "", "", ones.data()},
               {"error_p95_m", "m", "", err.data()}};
    d.mask = mask.data();
    store::UnitRow u;
    u.key = {slot, h, 0, 0};
    u.fingerprint = slot + (h == 0 ? "f0" : "f1");
    u.run_id = run.id();
    ts.write_unit(u, d, variables);
  }
  EXPECT_EQ(ts.publish_complete_slots(run.id()), static_cast<long>(slots.size()));
  return store;
}

planner::Endpoints ends(int sx, int sy, int dx, int dy) {  // cell centres (x from west, y row)
  const auto x = [](int c) { return kLeft + (c + 0.5) * kPixel; };
  const auto y = [](int r) { return kTop - (r + 0.5) * kPixel; };
  return {x(sx), y(sy), x(dx), y(dy)};
}

}  // namespace

TEST(PlanStage, HeightSelectionMatchesHandComputedTable) {
  test::ScratchDir dir;
  const auto layers = planner::load_slot_layers(synthetic_store(dir), "2026-04-27T14:20:00Z", {});
  ASSERT_EQ(layers.layers.size(), 2u);
  EXPECT_EQ(layers.slot_id, "S");
  planner::Request req;
  req.id = "r";
  plan::Searcher searcher;
  planner::PlannerOptions o;
  o.planners = {planner::PlannerKind::Proposed, planner::PlannerKind::Conventional};
  // Row 4 (the southern row) is open at both heights: a straight 17-step route, 34 m.
  const auto r = planner::plan_request(layers, {{}, {}}, req, ends(1, 4, 18, 4), o, searcher);
  ASSERT_EQ(r.status, "ok") << r.reason;
  ASSERT_EQ(r.routes.size(), 4u);
  EXPECT_DOUBLE_EQ(r.d0_m, 34.0);
  // Hand-computed: d(h) = 34 + 2h; P(h) = 0.3 d(h) / 34 + 0.7 * 3.7 * meanCP.
  const double p10 = 0.3 * 54.0 / 34.0 + 0.7 * 3.7 * 2.0;  // 5.656...
  const double p50 = 0.3 * 134.0 / 34.0 + 0.0;             // 1.182...
  const auto& a = r.routes[0];
  const auto& b = r.routes[1];
  EXPECT_EQ(a.planner, planner::PlannerKind::Proposed);
  EXPECT_DOUBLE_EQ(a.horizontal_m, 34.0);
  EXPECT_DOUBLE_EQ(a.distance_m, 54.0);
  EXPECT_DOUBLE_EQ(a.mean_cp, 2.0);
  EXPECT_DOUBLE_EQ(a.mean_error_m, 30.0);
  EXPECT_NEAR(a.p, p10, 1e-12);
  EXPECT_NEAR(b.p, p50, 1e-12);
  EXPECT_FALSE(a.chosen);
  EXPECT_TRUE(b.chosen);  // P(50) < P(10)
  // By P(h) (the default, Table 4's rule) the conventional baseline's own routes give the same
  // P values and the same choice; by its shortest d(h) it takes the 10 m layer.
  EXPECT_NEAR(r.routes[2].p, p10, 1e-12);
  EXPECT_NEAR(r.routes[3].p, p50, 1e-12);
  EXPECT_FALSE(r.routes[2].chosen);
  EXPECT_TRUE(r.routes[3].chosen);
  o.baseline_by_p = false;
  const auto s = planner::plan_request(layers, {{}, {}}, req, ends(1, 4, 18, 4), o, searcher);
  EXPECT_TRUE(s.routes[1].chosen);  // the proposed planner is not affected
  EXPECT_TRUE(s.routes[2].chosen);
  EXPECT_FALSE(s.routes[3].chosen);
}

TEST(PlanStage, ObstaclesClearanceAndBadRequests) {
  test::ScratchDir dir;
  const std::string store = synthetic_store(dir);
  const auto layers = planner::load_slot_layers(store, "2026-04-27T14:00:00Z", {});
  plan::Searcher searcher;
  planner::PlannerOptions o;
  o.planners = {planner::PlannerKind::Conventional};
  planner::Request req;
  req.id = "r";
  // Row 0 at 10 m must go round the wall at x = 10 through row 4.
  const auto r = planner::plan_request(layers, {{}, {}}, req, ends(1, 0, 18, 0), o, searcher);
  ASSERT_TRUE(r.routes[0].found);
  // Down 4 rows and back up 4 beside the wall: 8 diagonal + 9 straight steps.
  EXPECT_NEAR(r.routes[0].horizontal_m, (8 * std::sqrt(2.0) + 9) * kPixel, 1e-9);
  for (const auto& c : r.routes[0].path) EXPECT_FALSE(c.x == 10 && c.y < 4);
  // With 2 m of clearance the only gap (row 4 beside the wall) closes at 10 m.
  planner::LayerOptions lo;
  lo.clearance_m = 2.0;
  const auto closed = planner::load_slot_layers(store, "2026-04-27T14:00:00Z", lo);
  const auto r2 = planner::plan_request(closed, {{}, {}}, req, ends(1, 0, 18, 0), o, searcher);
  EXPECT_FALSE(r2.routes[0].found);
  EXPECT_TRUE(r2.routes[1].found);  // 50 m is open
  // Bad requests fail alone, with a reason.
  planner::Request bad = req;
  bad.error = "m.csv:3: start_lat 'x' is not a number";
  EXPECT_EQ(planner::plan_request(layers, {{}, {}}, bad, ends(1, 0, 18, 0), o, searcher).status,
            "failed");
  const auto outside = planner::plan_request(layers, {{}, {}}, req, ends(1, 0, 40, 0), o, searcher);
  EXPECT_EQ(outside.status, "failed");
  EXPECT_NE(outside.reason.find("outside the store"), std::string::npos);
  // Take-off is vertical from the ground: a start inside the wall fails the request.
  const auto in_wall =
      planner::plan_request(layers, {{}, {}}, req, ends(10, 1, 18, 0), o, searcher);
  EXPECT_EQ(in_wall.status, "failed");
  EXPECT_NE(in_wall.reason.find("start is inside a building"), std::string::npos);
  EXPECT_TRUE(in_wall.routes.empty());
  // The batch first moves such an endpoint to the nearest free cell within --snap-m: from the
  // wall cell (10, 1) the free cells (9, 1) and (11, 1) are 2 m away (one cell); the first in
  // row order wins. Within 1.5 m there is none: refused, saying how far the nearest is.
  const planner::Endpoints w = ends(10, 1, 18, 0);
  double beyond = -1;
  const auto moved = planner::snap_endpoint(layers, w.start_x, w.start_y, 3.0, beyond);
  ASSERT_TRUE(moved);
  EXPECT_NEAR(moved->x, ends(9, 1, 0, 0).start_x, 1e-9);
  EXPECT_NEAR(moved->y, w.start_y, 1e-9);
  EXPECT_NEAR(moved->shift_m, 2.0, 1e-9);
  const auto moved_route = planner::plan_request(
      layers, {{}, {}}, req, {moved->x, moved->y, w.dest_x, w.dest_y}, o, searcher);
  EXPECT_EQ(moved_route.status, "ok");
  EXPECT_FALSE(planner::snap_endpoint(layers, w.start_x, w.start_y, 1.5, beyond));
  EXPECT_NEAR(beyond, 2.0, 1e-9);
  // A free endpoint is not moved.
  EXPECT_FALSE(planner::snap_endpoint(layers, w.dest_x, w.dest_y, 3.0, beyond));
  EXPECT_EQ(beyond, 0);
  EXPECT_THROW(planner::load_slot_layers(store, "2026-05-01T00:00:00Z", {}), std::runtime_error);
}

TEST(PlanStage, DepartureWindowPicksTheSlotWithTheLowestP) {
  test::ScratchDir dir;
  const std::string store = synthetic_store(dir, /*second_slot=*/true);
  const store::TileStore ts = store::TileStore::open(store);
  planner::Request fixed;
  fixed.id = "fixed";
  fixed.departure_utc = "2026-04-27T14:10:00Z";
  planner::Request window = fixed;
  window.id = "window";
  window.departure_end_utc = "2026-04-27T15:30:00Z";
  planner::Request late = fixed;  // a window no slot overlaps
  late.id = "late";
  late.departure_utc = "2026-04-28T00:00:00Z";
  late.departure_end_utc = "2026-04-28T01:00:00Z";
  const auto e = planner::expand_departure_windows({fixed, window, late}, ts.slot_states());
  ASSERT_EQ(e.requests.size(), 4u);                                // fixed, window x {S, T}, late
  EXPECT_EQ(e.requests[1].departure_utc, "2026-04-27T14:10:00Z");  // the window's start in S
  EXPECT_EQ(e.requests[2].departure_utc, "2026-04-27T15:00:00Z");  // T's start
  EXPECT_NE(e.requests[3].error.find("no published slot overlaps the departure window"),
            std::string::npos);

  planner::PlannerOptions o;
  o.planners = {planner::PlannerKind::Proposed};
  plan::Searcher searcher;
  std::vector<planner::RequestResult> results;
  std::vector<std::string> slot_ids;
  for (const auto& r : e.requests) {
    if (!r.error.empty()) {
      results.push_back(planner::plan_request({}, {}, r, {}, o, searcher));
      slot_ids.push_back("");
      continue;
    }
    const auto layers = planner::load_slot_layers(store, r.departure_utc, {});
    std::vector<std::vector<float>> dist(layers.layers.size());
    results.push_back(planner::plan_request(layers, dist, r, ends(1, 2, 18, 2), o, searcher));
    slot_ids.push_back(layers.slot_id);
  }
  const auto chosen = planner::choose_departures(e, results);
  ASSERT_EQ(chosen.size(), 3u);
  EXPECT_EQ(slot_ids[chosen[0]], "S");  // a fixed departure has no choice
  // In S the 10 m layer has CP 2, in T none: T wins, at 10 m (shorter climb than 50 m).
  EXPECT_EQ(slot_ids[chosen[1]], "T");
  const double key_s = planner::departure_key(results[1]),
               key_tt = planner::departure_key(results[2]);
  EXPECT_LT(key_tt, key_s);
  EXPECT_DOUBLE_EQ(planner::departure_key(results[chosen[1]]), std::min(key_s, key_tt));
  for (const auto& r : results[chosen[1]].routes)
    if (r.chosen) {
      EXPECT_DOUBLE_EQ(r.height_m, 10.0);
    }
  EXPECT_EQ(results[chosen[2]].status, "failed");
  // Equal keys: the earliest slot is kept.
  const std::vector<planner::RequestResult> same = {results[0], results[2], results[2], results[3]};
  EXPECT_EQ(planner::choose_departures(e, same)[1], 1u);
}

// Fuzzing regression: a number too large for a double made nlohmann throw out_of_range, which
// no reader caught; it is bad input like any other JSON error.
TEST(PlanStage, GeoJsonNumberOverflowIsAnInputError) {
  test::ScratchDir dir;
  const std::string path =
      dir.write("m.geojson",
                R"({"type":"FeatureCollection","features":[{"x":6666666666666666e66666666666}]})");
  try {
    planner::read_manifest_geojson(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": not JSON:"), std::string::npos) << e.what();
  }
}

TEST(PlanStage, ManifestCsvIsRfc4180) {
  test::ScratchDir dir;
  // Quoted commas, doubled quotes and a line break inside an id; a row after them; then an
  // unterminated quote, which fails that request only.
  const std::string path =
      dir.write("m.csv",
                "id,start_lat,start_lon,dest_lat,dest_lon,departure\n"
                "\"a, b\",40.78,-73.95,40.77,-73.96,2026-04-27T14:00:00Z\n"
                "\"say \"\"hi\"\"\nthere\",40.78,-73.95,40.77,-73.96,2026-04-27T14:00:00Z\n"
                "plain,40.78,-73.95,40.77,-73.96,2026-04-27T14:00:00Z\n"
                "\"open,40.78,-73.95,40.77,-73.96,2026-04-27T14:00:00Z\n");
  const auto rs = planner::read_manifest(path);
  ASSERT_EQ(rs.size(), 4u);
  EXPECT_EQ(rs[0].id, "a, b");
  EXPECT_TRUE(rs[0].error.empty()) << rs[0].error;
  EXPECT_EQ(rs[1].id, "say \"hi\"\nthere");
  EXPECT_TRUE(rs[1].error.empty()) << rs[1].error;
  EXPECT_EQ(rs[2].id, "plain");
  EXPECT_EQ(rs[2].line, 5);  // after the quoted line break
  EXPECT_EQ(rs[3].error, path + ":6: unterminated quoted field");
  // Read in chunks, the same requests.
  planner::ManifestReader reader(path);
  std::vector<planner::Request> chunk, all;
  while (reader.next(chunk, 1))
    for (auto& r : chunk) all.push_back(r);
  ASSERT_EQ(all.size(), rs.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].id, rs[i].id);
}

// Climb and descent from the real ground (the map's ground_m band). One row of 20 cells at
// 2 m over ground rising 0.5 m per cell eastwards (0 .. 9.5 m), no obstacles, CP 0. A layer 10 m
// above the ground climbs 10 m at each end and follows the ground: 9.5 m of rise on the way
// east. A fixed altitude of 30 m climbs from the start's ground (0.5 m) and descends to the
// destination's (9.0 m), flat in between.
TEST(PlanStage, ClimbAndDescentFromTheRealGround) {
  planner::SlotLayers L;
  L.left = kLeft, L.top = kTop, L.pixel = kPixel;
  for (int x = 0; x < 20; ++x) L.ground_m.push_back(0.5f * static_cast<float>(x));
  for (const double h : {10.0, 30.0}) {
    planner::SlotLayer layer;
    layer.height_m = h;
    if (h == 30.0) layer.elevation_m = 30.0;
    layer.grid.width = 20, layer.grid.height = 1;
    layer.grid.blocked.assign(20, 0);
    layer.grid.cost.assign(20, 0.f);
    layer.error_m.assign(20, 1.f);
    layer.cp.assign(20, 0.f);
    L.layers.push_back(layer);
  }
  plan::Searcher searcher;
  planner::PlannerOptions o;
  o.planners = {planner::PlannerKind::Conventional};
  planner::Request req;
  req.id = "slope";
  const auto r = planner::plan_request(L, {{}, {}}, req, ends(1, 0, 18, 0), o, searcher);
  ASSERT_EQ(r.status, "ok") << r.reason;
  ASSERT_EQ(r.routes.size(), 2u);
  const auto& follow = r.routes[0];
  const auto& fixed = r.routes[1];
  ASSERT_TRUE(follow.found && fixed.found);
  EXPECT_NEAR(follow.horizontal_m, 17 * kPixel, 1e-9);
  EXPECT_NEAR(follow.vertical_m, 10 + 10 + (9.0 - 0.5), 1e-6);
  EXPECT_NEAR(follow.distance_m, 34 + 28.5, 1e-6);
  EXPECT_NEAR(fixed.vertical_m, (30 - 0.5) + (30 - 9.0), 1e-6);
  EXPECT_NEAR(fixed.distance_m, 34 + 50.5, 1e-6);
  // Without the ground band (a store from before it) the climbs are the layers' heights.
  L.ground_m.clear();
  const auto flat = planner::plan_request(L, {{}, {}}, req, ends(1, 0, 18, 0), o, searcher);
  EXPECT_NEAR(flat.routes[0].distance_m, 34 + 20, 1e-9);
  EXPECT_NEAR(flat.routes[1].distance_m, 34 + 60, 1e-9);
}

// The bootstrap intervals of paired.csv against the normal theory they approximate: for 400
// draws of N(10, 2), the 95 % interval of the mean is 10 +- 1.96 * 2 / 20 (half width 0.196);
// the percentile bootstrap's half width agrees within 15 % (its own Monte-Carlo and sampling
// noise at 2,000 resamples), and it is centred on the sample mean within 0.03. The relative
// change of a sample against itself is 0 with a zero-width interval; against twice itself,
// +100 %. The same inputs give the same interval (fixed seed).
TEST(PlanComparison, BootstrapIntervalsAgreeWithNormalTheory) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(10.0, 2.0);
  std::vector<double> x(400);
  for (double& v : x) v = n(rng);
  double mean = 0, var = 0;
  for (double v : x) mean += v / 400;
  for (double v : x) var += (v - mean) * (v - mean) / 399;
  const planner::Estimate e = planner::bootstrap_mean(x);
  EXPECT_NEAR(e.value, mean, 1e-12);
  const double half = 1.96 * std::sqrt(var / 400);
  EXPECT_NEAR(0.5 * (e.high - e.low), half, 0.15 * half);
  EXPECT_NEAR(0.5 * (e.high + e.low), mean, 0.03);
  const planner::Estimate again = planner::bootstrap_mean(x);
  EXPECT_EQ(again.low, e.low);
  EXPECT_EQ(again.high, e.high);
  const planner::Estimate same = planner::bootstrap_relative(x, x);
  EXPECT_DOUBLE_EQ(same.value, 0.0);
  EXPECT_NEAR(same.low, 0.0, 1e-12);
  EXPECT_NEAR(same.high, 0.0, 1e-12);
  std::vector<double> twice = x;
  for (double& v : twice) v *= 2;
  const planner::Estimate doubled = planner::bootstrap_relative(twice, x);
  EXPECT_NEAR(doubled.value, 100.0, 1e-9);
  EXPECT_NEAR(doubled.low, 100.0, 1e-9);
  // One value: no interval.
  EXPECT_TRUE(std::isnan(planner::bootstrap_mean({3.0}).low));
}

// Requests one planner did not solve at a height leave that height's comparison (counted as
// excluded) but stay in the others.
TEST(PlanComparison, MeansOverTheRequestsEveryPlannerSolved) {
  using planner::PlannerKind;
  const auto route = [](PlannerKind k, double h, bool found, bool chosen, double d) {
    return planner::RouteFigures{k, h, found, chosen, d, d / 100, d / 1000, 0};
  };
  std::vector<planner::RequestFigures> q = {
      {"a",
       {route(PlannerKind::Proposed, 10, true, true, 100),
        route(PlannerKind::Conventional, 10, true, true, 80)}},
      {"b",
       {route(PlannerKind::Proposed, 10, true, true, 300),
        route(PlannerKind::Conventional, 10, false, false, 0)}},
      {"c", {}},  // failed outright
  };
  const auto c = planner::compare(q, {PlannerKind::Proposed, PlannerKind::Conventional});
  ASSERT_EQ(c.rows.size(), 4u);  // height 10 and chosen, two planners each
  EXPECT_EQ(c.rows[0].basis, "height");
  EXPECT_EQ(c.rows[0].n, 1);
  EXPECT_EQ(c.rows[0].excluded, 1);  // b (c was never planned at 10 m)
  EXPECT_DOUBLE_EQ(c.rows[0].mean_distance_m, 100);
  EXPECT_DOUBLE_EQ(c.rows[1].mean_distance_m, 80);
  EXPECT_EQ(c.rows[2].basis, "chosen");
  EXPECT_EQ(c.rows[2].n, 1);
  EXPECT_EQ(c.rows[2].excluded, 2);  // b and c
  ASSERT_FALSE(c.paired.empty());
  EXPECT_EQ(c.paired[0].metric, "distance_m");
  EXPECT_DOUBLE_EQ(c.paired[0].difference.value, 20);
  EXPECT_DOUBLE_EQ(c.paired[0].relative_pct.value, 25);
}
