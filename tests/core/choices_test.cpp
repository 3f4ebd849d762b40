// One table per enumerated setting (core/choices.hpp): parsing and printing are inverses over
// the whole table, and the messages list every spelling in table order.
#include "canyon/core/choices.hpp"

#include <gtest/gtest.h>

#include "canyon/city/contact_points.hpp"
#include "canyon/store/error_statistic.hpp"

using namespace canyon;

TEST(Choices, ParseAndSpellingAreInversesOverTheTable) {
  for (const auto& c : store::kErrorStatistics) {
    EXPECT_EQ(parse_choice(store::kErrorStatistics, c.text), c.value);
    EXPECT_EQ(spelling(store::kErrorStatistics, c.value), c.text);
  }
  EXPECT_FALSE(parse_choice(store::kErrorStatistics, "p99"));
  EXPECT_FALSE(parse_choice(store::kErrorStatistics, "P95"));  // spellings are exact
  EXPECT_EQ(store::error_variable(store::ErrorStatistic::P50), "error_p50_m");
  EXPECT_EQ(city::contact_method_from_string("corners"), city::ContactMethod::SampledCorners);
  EXPECT_STREQ(city::to_string(city::ContactMethod::ExactWalls), "exact");
}

TEST(Choices, MessagesListEverySpelling) {
  EXPECT_EQ(choices_text(store::kErrorStatistics), "p50, p95, mean, max");
  EXPECT_EQ(expected_choices(store::kErrorStatistics),
            "expected \"p50\", \"p95\", \"mean\" or \"max\"");
  EXPECT_EQ(choice_names(city::kContactMethods), (std::vector<std::string>{"exact", "corners"}));
  try {
    require_choice(store::kErrorStatistics, "p99", "error statistic");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown error statistic 'p99' (p50, p95, mean, max)");
  }
}
