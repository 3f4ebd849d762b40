// The one slot rule of every reader (issue 39): a slot is named by its id or by an instant
// inside it, in any time scale canyon reads; the instants are compared as times. The reference
// is the calendar: GPST - UTC = 18 s in 2026 (IERS Bulletin C: no leap second since 2017).
#include "canyon/store/slot_choice.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "canyon/store/tile_store.hpp"
#include "store_index.hpp"
#include "test_data.hpp"

using namespace canyon;

namespace {

const store::SlotDef k14{"20260427T140000Z", "2026-04-27T14:00:00Z", "2026-04-27T15:00:00Z", 4};
const store::SlotDef k15{"20260427T150000Z", "2026-04-27T15:00:00Z", "2026-04-27T16:00:00Z", 4};

bool in(const std::string& text, const store::SlotDef& slot) {
  return store::SlotChoice::parse(text).matches(slot);
}

}  // namespace

TEST(SlotChoice, AnIdNamesOnlyItsSlot) {
  const auto c = store::SlotChoice::parse("20260427T140000Z");
  EXPECT_TRUE(c.is_id());
  EXPECT_TRUE(c.matches(k14));
  EXPECT_FALSE(c.matches(k15));
  EXPECT_EQ(store::slot_id_from_start(k15.start_utc), k15.id);
}

TEST(SlotChoice, InstantsInEveryScaleAreComparedAsTimes) {
  EXPECT_TRUE(in("2026-04-27T14:30:00Z", k14));
  // 16:30 at +02:00 is 14:30 UTC (report refused it before: it compared text).
  EXPECT_TRUE(in("2026-04-27T16:30:00+02:00", k14));
  EXPECT_FALSE(in("2026-04-27T16:30:00+02:00", k15));
  // 15:00:10 GPST is 14:59:52 UTC: still the 14-15 UTC slot.
  EXPECT_TRUE(in("2026-04-27T15:00:10 GPST", k14));
  EXPECT_FALSE(in("2026-04-27T15:00:10 GPST", k15));
  // 15:00:20 GPST is 15:00:02 UTC.
  EXPECT_TRUE(in("2026-04-27T15:00:20 GPST", k15));
  // A slot holds start <= t < end: its end is the next slot's.
  EXPECT_FALSE(in("2026-04-27T15:00:00Z", k14));
  EXPECT_TRUE(in("2026-04-27T15:00:00Z", k15));
  // Fractions of a second are times too (as text "14:59:59.5Z" > "15:00:00Z" would be wrong).
  EXPECT_TRUE(in("2026-04-27T14:59:59.5Z", k14));
}

TEST(SlotChoice, TextNamingNoSlotIsRefusedWithTheRule) {
  for (const char* bad : {"tomorrow", "2026-04-27T14:30:00", "20260427T1400Z", ""}) {
    try {
      store::SlotChoice::parse(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("neither a slot id"), std::string::npos) << e.what();
    }
  }
}

TEST(TileStore, SlotAtReadsOnlyPublishedSlotsThroughOneRule) {
  test::ScratchDir dir;
  {
    store::StoreIndex idx(dir.file("index.gpkg"));
    idx.define_slots({k14, k15});
    idx.define_heights({{0, 2.0, "h002m", "ground", {}}, {1, 30.0, "h030m", "ground", {}}});
    const long run = idx.begin_run({"job", "job.toml", "h", "[]", "", "host", 0});
    idx.set_expected(run, {});
    // Only the 14 h slot is published (its mosaics: two variables at 2 m, one at 30 m).
    idx.publish(k14.id, "v1", run,
                {{0, "error_p95_m", "mosaics/a/h002m/error_p95_m.vrt"},
                 {0, "cp", "mosaics/a/h002m/cp.vrt"},
                 {1, "cp", "mosaics/a/h030m/cp.vrt"}});
  }
  const store::TileStore store = store::TileStore::open(dir.file("."));
  const auto published = store.published_slots();
  ASSERT_EQ(published.size(), 1u);
  EXPECT_EQ(published[0].id(), k14.id);
  EXPECT_EQ(published[0].version(), "v1");

  for (const char* name :
       {"20260427T140000Z", "2026-04-27T16:30:00+02:00", "2026-04-27T15:00:10 GPST"}) {
    const store::PublishedSlot s = store.slot_at(store::SlotChoice::parse(name));
    EXPECT_EQ(s.id(), k14.id) << name;
  }
  // The unpublished slot is not read, and the message lists what is published.
  try {
    store.slot_at(store::SlotChoice::parse("2026-04-27T15:30:00Z"));
    ADD_FAILURE() << "an unpublished slot was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("published: 20260427T140000Z"), std::string::npos)
        << e.what();
  }

  const store::PublishedSlot s = store.slot_at(store::SlotChoice::parse(k14.id));
  ASSERT_EQ(s.layers().size(), 2u);
  const store::PublishedLayer& low = s.layer(2.0);
  EXPECT_TRUE(low.has("error_p95_m"));
  EXPECT_EQ(low.variables(), (std::vector<std::string>{"cp", "error_p95_m"}));
  EXPECT_EQ(low.path("cp"), store.dir() + "/mosaics/a/h002m/cp.vrt");
  EXPECT_EQ(low.relative_path("cp"), "mosaics/a/h002m/cp.vrt");
  EXPECT_FALSE(s.layer(30.0).has("error_p95_m"));
  EXPECT_THROW(s.layer(30.0).path("error_p95_m"), std::runtime_error);
  EXPECT_THROW(s.layer(10.0), std::runtime_error);  // no such layer
  EXPECT_EQ(&s.layer_at_index(1), &s.layer(30.0));
}
