#include "canyon/core/top_values.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "canyon/core/percentile.hpp"

namespace canyon {

namespace {

// K for q_min over every count up to max_values, with the very arithmetic percentile_rank uses
// (a rounding of q (n - 1) can only move floor() one way, and does for every q above q_min the
// same way, so the bound holds for those too).
std::size_t held_needed(std::size_t max_values, double q_min, QuantileRule rule) {
  std::size_t k = 1;
  for (std::size_t n = 1; n <= max_values; ++n) {
    const PercentileRank r = percentile_rank(n, q_min, rule);
    k = std::max(k, n - r.lo);  // ranks lo .. n - 1 from the top: n - lo values
  }
  return k;
}

}  // namespace

TopValues::TopValues(std::size_t slots, std::size_t max_values, double q_min, QuantileRule rule)
    : max_values_(max_values), q_min_(q_min), rule_(rule) {
  if (!(q_min >= 0 && q_min <= 1))
    throw std::invalid_argument("TopValues: q_min " + std::to_string(q_min) + " not in [0, 1]");
  k_ = std::min(held_needed(max_values, q_min, rule), std::max<std::size_t>(max_values, 1));
  values_.assign(slots * k_, 0.f);
  seen_.assign(slots, 0);
}

std::size_t TopValues::bytes() const {
  return values_.size() * sizeof(float) + seen_.size() * sizeof(std::uint32_t);
}

void TopValues::overflow() const {
  throw std::logic_error("TopValues: more than " + std::to_string(max_values_) +
                         " values added to one slot");
}

std::span<const float> TopValues::held_sorted(std::size_t slot, std::vector<float>& scratch) const {
  const std::size_t held = std::min<std::size_t>(seen_[slot], k_);
  const float* heap = values_.data() + slot * k_;
  scratch.assign(heap, heap + held);
  std::sort(scratch.begin(), scratch.end());
  return scratch;
}

double TopValues::percentile(std::size_t slot, std::span<const float> held_ascending,
                             double q) const {
  const std::size_t count = seen_[slot];
  if (count == 0) return NAN;
  if (held_ascending.size() != std::min(count, k_))
    throw std::invalid_argument("TopValues: percentile given another slot's held values");
  if (!(q >= q_min_ && q <= 1))
    throw std::invalid_argument("TopValues: percentile at q " + std::to_string(q) +
                                " below the q_min it keeps values for");
  const PercentileRank r = percentile_rank(count, q, rule_);
  // Rank i of all `count` values is held at i - (count - held): held_needed keeps lo held.
  const std::size_t skipped = count - held_ascending.size();
  return interpolate_at(r, held_ascending[r.lo - skipped], held_ascending[r.hi - skipped]);
}

}  // namespace canyon
