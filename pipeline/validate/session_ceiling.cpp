#include "session_ceiling.hpp"

#include <cmath>
#include <random>

#include "canyon/core/percentile.hpp"
#include "rank_statistics.hpp"

namespace canyon::validate {
namespace {

DrawSummary summarise(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return {NAN, NAN, NAN};
  return {mean_of(v), percentile(v, 0.05), percentile(v, 0.95)};
}

}  // namespace

SessionCeiling session_ceiling(const std::vector<double>& predicted,
                               const std::vector<std::vector<double>>& sessions, std::size_t draws,
                               std::uint64_t seed, double worst_fraction) {
  SessionCeiling out;
  out.draws = draws;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < predicted.size() && i < sessions.size(); ++i) {
    if (std::isfinite(predicted[i]) && !sessions[i].empty()) used.push_back(i);
  }
  out.sites = used.size();
  std::vector<double> p, m(used.size());
  for (std::size_t i : used) p.push_back(predicted[i]);
  // mt19937_64 and an explicit index draw (not uniform_int_distribution, whose algorithm the
  // standard leaves open): the same figures from every standard library.
  std::mt19937_64 rng(seed);
  std::vector<double> rho, auc;
  for (std::size_t d = 0; d < draws; ++d) {
    for (std::size_t k = 0; k < used.size(); ++k) {
      const std::vector<double>& s = sessions[used[k]];
      m[k] = s[static_cast<std::size_t>(rng() % s.size())];
    }
    const Agreement a = agreement(p, m, worst_fraction);
    rho.push_back(a.spearman);
    auc.push_back(a.auc_worst);
  }
  out.spearman = summarise(rho);
  out.auc_worst = summarise(auc);
  return out;
}

}  // namespace canyon::validate
