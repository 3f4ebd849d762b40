#pragma once
// Pieces of the validation summaries (summary.json of `canyon validate`, sites or --obs): how a
// number that may be undefined, an interval and a rank agreement are written.

#include <nlohmann/json.hpp>

#include "rank_statistics.hpp"

namespace canyon::validate {

// The number, or null where it is not finite.
nlohmann::ordered_json finite_or_null(double v);
// [lo, hi], or null when undefined.
nlohmann::ordered_json interval(double lo, double hi);
// n, spearman, kendall and spearman_ci95 of an agreement: its ranks, without the worst-sites AUC
// or the errors in metres.
nlohmann::ordered_json rank_agreement_json(const Agreement& a);

}  // namespace canyon::validate
