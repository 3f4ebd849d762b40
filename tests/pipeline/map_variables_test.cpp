// The map's one variable table (pipeline/map/unit_variables.hpp) and what must agree with it:
// the error statistics the job and the planner name, the QGIS styles, the store's band order
// and the store format document.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "canyon/store/error_statistic.hpp"
#include "style_classes.hpp"
#include "unit_variables.hpp"

using namespace canyon;

TEST(MapVariables, EveryErrorStatisticHasItsBand) {
  std::set<std::string> metres;
  for (const auto& v : map::map_variables())
    if (v.unit == "m") metres.insert(std::string(v.name));
  for (const auto& s : store::kErrorStatistics)
    EXPECT_TRUE(metres.count(store::error_variable(s.value))) << s.text;
}

TEST(MapVariables, StoreDefinitionsFollowTheTable) {
  const auto& table = map::map_variables();
  const auto defs = map::unit_variables(true);
  ASSERT_EQ(defs.size(), table.size() + 1);
  // Without [integrity] the same bands less the integrity ones, which all come last.
  const auto plain = map::unit_variables(false);
  std::size_t n_plain = 0;
  for (const auto& v : table) n_plain += v.integrity ? 0 : 1;
  ASSERT_EQ(plain.size(), n_plain + 1);
  ASSERT_LT(n_plain, table.size());
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(table[i].integrity, i >= n_plain) << i;
  for (std::size_t i = 0; i < n_plain; ++i) EXPECT_EQ(plain[i].name, defs[i].name);
  EXPECT_EQ(plain.back().name, "mask");
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(defs[i].name, table[i].name);
    EXPECT_EQ(defs[i].file, "values");
    EXPECT_EQ(defs[i].band, static_cast<int>(i) + 1);
    EXPECT_NE(table[i].member, nullptr);
    EXPECT_TRUE(names.insert(defs[i].name).second) << "twice: " << defs[i].name;
  }
  EXPECT_EQ(defs.back().name, "mask");
  EXPECT_EQ(defs.back().file, "mask");
  // The mask's description lists the bits the mask files carry, in bit order.
  EXPECT_EQ(defs.back().description, "bit flags: 1 " + std::string(map::kMaskBits[0]) + ", 2 " +
                                         std::string(map::kMaskBits[1]) + ", 4 " +
                                         std::string(map::kMaskBits[2]));
}

TEST(MapVariables, EveryBandHasAQgisStyle) {
  for (const auto& v : map::map_variables())
    EXPECT_FALSE(gis::style_classes(std::string(v.name)).empty()) << v.name;
}

TEST(MapVariables, TheStoreFormatDocumentListsEveryBandInOrder) {
  std::ifstream in(std::string(CANYON_SOURCE_DIR) + "/schemas/store.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  std::size_t at = 0;
  for (const auto& v : map::map_variables()) {
    const std::size_t found = doc.find("`" + std::string(v.name) + "`", at);
    ASSERT_NE(found, std::string::npos) << v.name << " missing (or out of band order)";
    at = found;
  }
}
