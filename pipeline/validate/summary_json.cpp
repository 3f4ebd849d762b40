#include "summary_json.hpp"

#include <cmath>

namespace canyon::validate {

using Json = nlohmann::ordered_json;

Json finite_or_null(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json interval(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) ? Json::array({lo, hi}) : Json(nullptr);
}

Json rank_agreement_json(const Agreement& a) {
  return {{"n", a.n},
          {"spearman", finite_or_null(a.spearman)},
          {"kendall", finite_or_null(a.kendall)},
          {"spearman_ci95", interval(a.spearman_lo, a.spearman_hi)}};
}

}  // namespace canyon::validate
