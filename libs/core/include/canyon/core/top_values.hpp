#pragma once
// Exact percentiles of values that arrive one at a time, per slot (a map cell's errors, epoch
// by epoch), without keeping them all: for percentiles at q >= q_min of at most N values, only
// each slot's largest K = 1 + max over n <= N of (n - 1 - floor(q_min (n - 1))) values can be
// order statistics a percentile interpolates between (K = ceil((1 - q_min)(N - 1)) + 1), so a
// bounded min-heap of K values per slot gives the same double as sorting all of them
// (core/percentile.hpp; K is found with the quantile rule in use, type 7 or type 5).
//
// What this saves depends on q_min: p95 of 60 values needs the top 4, p50 the top 31. No
// one-pass method does better for an exact median: selecting the median of N values in one
// pass needs storage for about N/2 of them (Munro and Paterson, "Selection and sorting with
// limited storage", Theoretical Computer Science 12, 1980).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "canyon/core/percentile.hpp"

namespace canyon {

class TopValues {
 public:
  // `slots` independent streams of at most `max_values` values each; percentiles at q >= q_min.
  // `rule`: how the percentiles interpolate (core/percentile.hpp).
  TopValues(std::size_t slots, std::size_t max_values, double q_min,
            QuantileRule rule = QuantileRule::Linear);

  // Adds v (not NaN) to slot's stream. Calls for distinct slots may run concurrently; more than
  // max_values values in one slot throw std::logic_error.
  void add(std::size_t slot, float v) {
    std::uint32_t& n = seen_[slot];
    if (n >= max_values_) overflow();
    float* heap = values_.data() + slot * k_;
    if (n < k_) {
      heap[n] = v;
      ++n;
      std::push_heap(heap, heap + n, std::greater<>());
      return;
    }
    ++n;
    if (v > heap[0]) {  // the smallest held value leaves
      std::pop_heap(heap, heap + k_, std::greater<>());
      heap[k_ - 1] = v;
      std::push_heap(heap, heap + k_, std::greater<>());
    }
  }

  std::size_t count(std::size_t slot) const { return seen_[slot]; }
  // Values held per slot (K) and the bytes held for all slots.
  std::size_t capacity() const { return k_; }
  std::size_t bytes() const;

  // The slot's held values in ascending order, in `scratch`.
  std::span<const float> held_sorted(std::size_t slot, std::vector<float>& scratch) const;
  // The q-percentile (q_min <= q <= 1) of every value added to the slot, from its held values
  // as held_sorted gave them (sorted once for several percentiles); NaN when none was added.
  double percentile(std::size_t slot, std::span<const float> held_ascending, double q) const;

 private:
  [[noreturn]] void overflow() const;

  std::size_t k_ = 0, max_values_ = 0;
  double q_min_ = 0;
  QuantileRule rule_ = QuantileRule::Linear;
  std::vector<float> values_;  // slot * k_: a min-heap (std::greater) of the slot's largest values
  std::vector<std::uint32_t> seen_;  // values added per slot
};

}  // namespace canyon
