#pragma once
// Statistics of one cell over a time slot's epochs, accumulated epoch by epoch: the worst and
// mean horizontal error over the epochs with a fix, the fewest satellites used, the worst HDOP,
// and how many epochs had a fix. Floats: a map layer keeps one per cell.

#include <algorithm>

#include "canyon/predict/epoch_model.hpp"

namespace canyon::predict {

struct CellStatistics {
  float worst = -1.f, sum = 0.f, min_used = 1e9f, max_hdop = 0.f;
  int fixes = 0;

  void add(const CellPrediction& p) {
    if (!p.fix) return;
    const auto err = static_cast<float>(p.error_h_m);
    worst = std::max(worst, err);
    sum += err;
    ++fixes;
    min_used = std::min(min_used, static_cast<float>(p.n_used));
    max_hdop = std::max(max_hdop, static_cast<float>(p.hdop));
  }
  float mean() const { return sum / static_cast<float>(fixes); }
};

}  // namespace canyon::predict
