// Percentiles from each slot's largest values only (core/top_values.hpp) against the reference:
// every value kept, sorted, core/percentile.hpp. Both take the same two order statistics
// through the same arithmetic, so the comparison is exact (EXPECT_EQ on doubles): any
// difference means a wrong order statistic was held or picked.
#include "canyon/core/top_values.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "canyon/core/percentile.hpp"

using namespace canyon;

namespace {

enum class Order { Random, Ascending, Descending, FewDistinct };

std::vector<float> stream(std::mt19937& rng, std::size_t n, Order order) {
  std::vector<float> v(n);
  std::lognormal_distribution<float> error(1.5f, 1.0f);  // metres: like a cell's errors
  std::uniform_int_distribution<int> level(0, 3);
  for (float& x : v)
    x = order == Order::FewDistinct ? 2.5f * static_cast<float>(level(rng)) : error(rng);
  if (order == Order::Ascending) std::sort(v.begin(), v.end());
  if (order == Order::Descending) std::sort(v.rbegin(), v.rend());
  return v;
}

}  // namespace

TEST(TopValues, HoldsTheFewestValuesAnExactPercentileNeeds) {
  // K = ceil((1 - q)(N - 1)) + 1, worked by hand: p95 of 60 epochs needs the top 4 (ranks 56..59
  // of 0..59 at n = 60, and no count below 60 needs more), p50 of 60 the top 31.
  EXPECT_EQ(TopValues(1, 60, 0.95).capacity(), 4u);
  EXPECT_EQ(TopValues(1, 60, 0.50).capacity(), 31u);
  EXPECT_EQ(TopValues(1, 120, 0.95).capacity(), 7u);
  EXPECT_EQ(TopValues(1, 4, 0.50).capacity(), 3u);
  EXPECT_EQ(TopValues(1, 1, 0.50).capacity(), 1u);
  EXPECT_EQ(TopValues(1, 60, 1.0).capacity(), 1u);
  EXPECT_EQ(TopValues(1, 60, 0.0).capacity(), 60u);
  const TopValues map_tile(256 * 256, 60, 0.50);
  EXPECT_EQ(map_tile.bytes(), 256u * 256u * (31u * 4u + 4u));
}

TEST(TopValues, PercentilesEqualThoseOfEveryValueSorted) {
  std::mt19937 rng(20261223);
  std::vector<float> scratch;
  int compared = 0;
  for (std::size_t max_values : {1u, 2u, 3u, 4u, 5u, 13u, 60u, 61u, 120u, 181u}) {
    for (double q_min : {0.0, 0.5, 0.9, 0.95}) {
      for (int o = 0; o < 8; ++o) {
        const Order order = static_cast<Order>(o % 4);
        const QuantileRule rule = o < 4 ? QuantileRule::Linear : QuantileRule::Midpoint;
        // Every count of values up to the maximum (epochs without a fix add none), 3 slots each.
        const std::size_t slots = 3 * (max_values + 1);
        TopValues top(slots, max_values, q_min, rule);
        std::vector<std::vector<float>> all(slots);
        for (std::size_t s = 0; s < slots; ++s) {
          all[s] = stream(rng, s / 3, order);
          for (float v : all[s]) top.add(s, v);
        }
        for (std::size_t s = 0; s < slots; ++s) {
          std::vector<float> sorted = all[s];
          std::sort(sorted.begin(), sorted.end());
          ASSERT_EQ(top.count(s), sorted.size());
          const auto held = top.held_sorted(s, scratch);
          for (double q : {q_min, 0.5, 0.95, 0.975, 1.0}) {
            if (q < q_min) continue;
            const double want = percentile_of_sorted(std::span<const float>(sorted), q, rule);
            const double got = top.percentile(s, held, q);
            if (sorted.empty()) {
              EXPECT_TRUE(std::isnan(got));
            } else {
              EXPECT_EQ(got, want) << "max " << max_values << " q_min " << q_min << " n "
                                   << sorted.size() << " q " << q << " rule " << o / 4;
            }
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 20000);
}

// Type 5 (Hazen) by hand: value i of n at (i + 0.5) / n, the extremes beyond the first and
// last middles; against type 7 where they differ.
TEST(TopValues, MidpointRuleReadsEachValueAsItsStratum) {
  const std::vector<double> four{1, 2, 3, 4};
  const std::span<const double> v(four);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.5, QuantileRule::Midpoint), 2.5);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.375, QuantileRule::Midpoint), 2.0);  // 2nd middle
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.05, QuantileRule::Midpoint), 1.0);   // below 1/8
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.95, QuantileRule::Midpoint), 4.0);   // above 7/8
  EXPECT_DOUBLE_EQ(percentile_of_sorted(v, 0.95, QuantileRule::Linear), 3.85);
  std::vector<double> twenty(20);
  for (int i = 0; i < 20; ++i) twenty[static_cast<std::size_t>(i)] = i;
  // p95 of 20: h = 0.95 * 20 - 0.5 = 18.5 (type 7: 0.95 * 19 = 18.05).
  EXPECT_DOUBLE_EQ(
      percentile_of_sorted(std::span<const double>(twenty), 0.95, QuantileRule::Midpoint), 18.5);
  EXPECT_DOUBLE_EQ(percentile_of_sorted(std::span<const double>(twenty), 0.95), 18.05);
  // The top-K bound follows the rule: p95 of 8 values is the largest alone under type 5.
  EXPECT_EQ(TopValues(1, 8, 0.95, QuantileRule::Midpoint).capacity(), 1u);
  EXPECT_EQ(TopValues(1, 8, 0.95).capacity(), 2u);
}

TEST(TopValues, RefusesWhatItCannotAnswer) {
  TopValues top(2, 3, 0.5);
  std::vector<float> scratch;
  for (float v : {1.f, 2.f, 3.f}) top.add(0, v);
  EXPECT_THROW(top.add(0, 4.f), std::logic_error);  // a fourth value in a slot sized for three
  const auto held = top.held_sorted(0, scratch);
  EXPECT_EQ(top.percentile(0, held, 0.5), 2.0);
  EXPECT_THROW(top.percentile(0, held, 0.25), std::invalid_argument);            // below q_min
  EXPECT_TRUE(std::isnan(top.percentile(1, top.held_sorted(1, scratch), 0.5)));  // none added
  top.add(1, 5.f);
  const std::vector<float> slot0{1.f, 2.f, 3.f};
  EXPECT_THROW(top.percentile(1, slot0, 0.5), std::invalid_argument);  // slot 0's values
  EXPECT_THROW(TopValues(1, 3, 1.5), std::invalid_argument);
}
