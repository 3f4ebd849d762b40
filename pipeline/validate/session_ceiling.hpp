#pragma once
// How well the prediction could agree with measurements of one session per site if the model
// were exactly right: each draw replaces every site's measurement by one of the model's own
// sessions at that site, picked at random (the site was measured once, at a time unknown within
// the window), and scores the prediction against those (rank_statistics.hpp). The spread of
// the draws is what one session per site leaves to chance; their mean is a ceiling for the
// real figures under the model's own variability over time (the real sky's may differ).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace canyon::validate {

struct DrawSummary {
  double mean = 0, p05 = 0, p95 = 0;  // over the draws with a figure (NaN: none)
};

struct SessionCeiling {
  std::size_t draws = 0, sites = 0;  // sites: those with a prediction and sessions
  DrawSummary spearman, auc_worst;
};

// predicted[i]: site i's prediction (NaN: left out, e.g. no measurement there); sessions[i]:
// the same statistic in each of its sessions (empty: left out). Deterministic for a seed.
SessionCeiling session_ceiling(const std::vector<double>& predicted,
                               const std::vector<std::vector<double>>& sessions, std::size_t draws,
                               std::uint64_t seed, double worst_fraction = 0.3);

}  // namespace canyon::validate
