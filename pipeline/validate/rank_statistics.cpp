#include "rank_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace canyon::validate {

std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;  // mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

std::vector<double> on_sites_of(const std::vector<double>& values,
                                const std::vector<double>& where) {
  std::vector<double> out(values.size(), NAN);
  for (std::size_t i = 0; i < values.size() && i < where.size(); ++i)
    if (!std::isnan(where[i])) out[i] = values[i];
  return out;
}

namespace {

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
}

// tau-b = (concordant - discordant) / sqrt((n0 - ties_a) (n0 - ties_b)), O(n^2): sites are tens.
double kendall_tau_b(const std::vector<double>& a, const std::vector<double>& b) {
  double c = 0, d = 0, ta = 0, tb = 0, n0 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const double x = a[i] - a[j], y = b[i] - b[j];
      n0 += 1;
      if (x == 0) ta += 1;
      if (y == 0) tb += 1;
      if (x == 0 || y == 0) continue;
      (x * y > 0 ? c : d) += 1;
    }
  }
  const double den = std::sqrt((n0 - ta) * (n0 - tb));
  return den > 0 ? (c - d) / den : NAN;
}

}  // namespace

namespace {

// The pairs with a measurement and a prediction: a finite one, or +infinity (worse than any).
void finite_pairs(const std::vector<double>& predicted, const std::vector<double>& measured,
                  std::vector<double>& p, std::vector<double>& m) {
  for (std::size_t i = 0; i < predicted.size() && i < measured.size(); ++i) {
    const bool ranked = std::isfinite(predicted[i]) || predicted[i] == INFINITY;
    if (ranked && std::isfinite(measured[i])) p.push_back(predicted[i]), m.push_back(measured[i]);
  }
}

// Worst sites: the ceil(fraction * n) largest measured values (a tie at the cut joins them).
std::vector<bool> worst_sites(const std::vector<double>& m, double worst_fraction) {
  const std::size_t k = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(std::ceil(worst_fraction * static_cast<double>(m.size()) - 1e-9)));
  std::vector<double> sorted = m;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const double cut = sorted[k - 1];
  std::vector<bool> worst;
  for (double v : m) worst.push_back(v >= cut);
  return worst;
}

}  // namespace

std::vector<RocPoint> roc_worst(const std::vector<double>& predicted,
                                const std::vector<double>& measured, double worst_fraction) {
  std::vector<double> p, m;
  finite_pairs(predicted, measured, p, m);
  if (p.size() < 3) return {};
  const std::vector<bool> worst = worst_sites(m, worst_fraction);
  const double npos = static_cast<double>(std::count(worst.begin(), worst.end(), true));
  const double nneg = static_cast<double>(worst.size()) - npos;
  if (npos == 0 || nneg == 0) return {};
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] > p[b]; });
  std::vector<RocPoint> roc = {{0, 0}};
  double tp = 0, fp = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    for (; j < order.size() && p[order[j]] == p[order[i]]; ++j) (worst[order[j]] ? tp : fp) += 1;
    roc.push_back({fp / nneg, tp / npos});
    i = j;
  }
  return roc;
}

namespace {

constexpr double kZ95 = 1.959963984540054;  // the standard normal's 97.5 % point

void spearman_interval(Agreement& a) {
  a.spearman_lo = a.spearman_hi = NAN;
  // None at +-1: Fisher's z is infinite there and the interval would be that point, which a
  // handful of sites reaches by chance (+1 is 1 in 24 for 4 independent sites).
  if (a.n <= 3 || !(std::abs(a.spearman) < 1)) return;
  const double r = a.spearman;
  const double se = std::sqrt((1 + r * r / 2) / static_cast<double>(a.n - 3));
  const double z = std::atanh(r);
  a.spearman_lo = std::tanh(z - kZ95 * se);
  a.spearman_hi = std::tanh(z + kZ95 * se);
}

void auc_interval(Agreement& a, std::size_t npos, std::size_t nneg) {
  const double A = a.auc_worst, n1 = static_cast<double>(npos), n0 = static_cast<double>(nneg);
  const double q1 = A / (2 - A), q2 = 2 * A * A / (1 + A);
  const double var = (A * (1 - A) + (n1 - 1) * (q1 - A * A) + (n0 - 1) * (q2 - A * A)) / (n1 * n0);
  const double se = std::sqrt(std::max(var, 0.0));
  // On the logit scale (the Wald interval on A itself covers only ~90 % with 6 worst sites
  // among 20: RankStatistics.IntervalsCoverTheTrueValue). None at A = 0 or 1, where the
  // standard error is 0 and the interval would be that point.
  a.auc_lo = a.auc_hi = NAN;
  if (!(A > 0 && A < 1)) return;
  const double logit = std::log(A / (1 - A)), s = se / (A * (1 - A));
  a.auc_lo = 1 / (1 + std::exp(-(logit - kZ95 * s)));
  a.auc_hi = 1 / (1 + std::exp(-(logit + kZ95 * s)));
}

}  // namespace

Agreement agreement(const std::vector<double>& predicted, const std::vector<double>& measured,
                    double worst_fraction) {
  std::vector<double> p, m;
  finite_pairs(predicted, measured, p, m);
  Agreement a;
  a.n = p.size();
  if (a.n < 3) {
    a.spearman = a.kendall = a.auc_worst = a.bias_m = a.rmse_m = NAN;
    a.spearman_lo = a.spearman_hi = a.auc_lo = a.auc_hi = NAN;
    return a;
  }
  a.spearman = pearson(average_ranks(p), average_ranks(m));
  spearman_interval(a);
  a.kendall = kendall_tau_b(p, m);
  // Values only where the prediction has one (+infinity ranks, it has no metres).
  double sum = 0, sq = 0;
  std::size_t valued = 0;
  for (std::size_t i = 0; i < a.n; ++i) {
    if (!std::isfinite(p[i])) continue;
    sum += p[i] - m[i], sq += (p[i] - m[i]) * (p[i] - m[i]), ++valued;
  }
  a.bias_m = valued ? sum / static_cast<double>(valued) : NAN;
  a.rmse_m = valued ? std::sqrt(sq / static_cast<double>(valued)) : NAN;
  const std::vector<bool> worst = worst_sites(m, worst_fraction);
  std::vector<double> pos, neg;
  for (std::size_t i = 0; i < a.n; ++i) (worst[i] ? pos : neg).push_back(p[i]);
  a.worst = pos.size();
  if (neg.empty()) {
    a.auc_worst = a.auc_lo = a.auc_hi = NAN;
    return a;
  }
  // Mann-Whitney: the chance a worst site is predicted worse than another (ties count half).
  double wins = 0;
  for (double x : pos)
    for (double y : neg) wins += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
  a.auc_worst = wins / (static_cast<double>(pos.size()) * static_cast<double>(neg.size()));
  auc_interval(a, pos.size(), neg.size());
  return a;
}

}  // namespace canyon::validate
