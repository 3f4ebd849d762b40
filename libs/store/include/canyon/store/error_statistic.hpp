#pragma once
// The statistics over a slot's epochs that the store's error bands carry, one band each
// (error_p50_m, ...): what the job's contact.error_stat counts contact points at, what
// `canyon plan --error-stat` reads as a route's experienced error.

#include <array>
#include <string>

#include "canyon/core/choices.hpp"

namespace canyon::store {

enum class ErrorStatistic { P50, P95, Mean, Max };

inline constexpr std::array<Choice<ErrorStatistic>, 4> kErrorStatistics{{
    {ErrorStatistic::P50, "p50"},
    {ErrorStatistic::P95, "p95"},
    {ErrorStatistic::Mean, "mean"},
    {ErrorStatistic::Max, "max"},  // the worst epoch: canyon before the time statistics
}};

// The band's variable: p95 -> "error_p95_m".
inline std::string error_variable(ErrorStatistic s) {
  return "error_" + std::string(spelling(kErrorStatistics, s)) + "_m";
}

}  // namespace canyon::store
