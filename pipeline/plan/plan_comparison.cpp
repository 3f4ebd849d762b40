#include "plan_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <span>
#include <sstream>

#include "canyon/core/csv.hpp"
#include "canyon/core/percentile.hpp"

namespace canyon::planner {
namespace {

// The 2.5 % and 97.5 % points of `v` (type 7, core/percentile.hpp).
Estimate interval(double value, std::vector<double> v) {
  Estimate e{value, NAN, NAN};
  if (v.empty()) return e;
  std::sort(v.begin(), v.end());
  const std::span<const double> sorted(v);
  e.low = percentile_of_sorted(sorted, 0.025);
  e.high = percentile_of_sorted(sorted, 0.975);
  return e;
}

std::string num(double v, int digits = 3) {
  return csv::number(v, digits);
}

const char* kMetrics[] = {"distance_m", "mean_error_m", "mean_cp"};
double metric(const RouteFigures& r, int m) {
  return m == 0 ? r.distance_m : m == 1 ? r.mean_error_m : r.mean_cp;
}

}  // namespace

RequestFigures figures_of(const RequestResult& result) {
  RequestFigures f;
  f.id = result.request.id;
  if (result.status != "ok") return f;
  for (const HeightRoute& r : result.routes) {
    f.routes.push_back({r.planner, r.height_m, r.found, r.chosen, r.distance_m, r.mean_error_m,
                        r.mean_cp, r.p, r.mean_availability});
  }
  return f;
}

Estimate bootstrap_mean(const std::vector<double>& x, int resamples, unsigned long long seed) {
  if (x.size() < 2) return {mean_of(x), NAN, NAN};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double s = 0;
    for (std::size_t k = 0; k < x.size(); ++k) s += x[pick(rng)];
    m = s / static_cast<double>(x.size());
  }
  return interval(mean_of(x), std::move(means));
}

Estimate bootstrap_relative(const std::vector<double>& a, const std::vector<double>& b,
                            int resamples, unsigned long long seed) {
  const auto rel = [](double ma, double mb) { return mb != 0 ? 100.0 * (ma / mb - 1.0) : NAN; };
  const double value = rel(mean_of(a), mean_of(b));
  if (a.size() < 2 || a.size() != b.size()) return {value, NAN, NAN};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, a.size() - 1);
  std::vector<double> r(static_cast<std::size_t>(resamples));
  for (double& v : r) {
    double sa = 0, sb = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const std::size_t i = pick(rng);
      sa += a[i];
      sb += b[i];
    }
    v = rel(sa, sb);
  }
  return interval(value, std::move(r));
}

Comparison compare(const std::vector<RequestFigures>& requests,
                   const std::vector<PlannerKind>& run) {
  std::vector<PlannerKind> planners;
  for (PlannerKind k : run)
    if (k != PlannerKind::Proposed3d) planners.push_back(k);
  Comparison out;
  if (planners.empty()) return out;
  // The bases: every height some route was planned at, then the chosen routes.
  std::set<double> heights;
  for (const auto& q : requests)
    for (const auto& r : q.routes) heights.insert(r.height_m);
  struct Basis {
    std::string name;
    double height_m;
  };
  std::vector<Basis> bases;
  for (double h : heights) bases.push_back({"height", h});
  bases.push_back({"chosen", NAN});

  for (const Basis& b : bases) {
    // Each request's route per planner on this basis (null: none found).
    std::vector<std::vector<const RouteFigures*>> table;
    long excluded = 0;
    for (const auto& q : requests) {
      std::vector<const RouteFigures*> row(planners.size(), nullptr);
      bool listed = false;  // the request had this basis at all (a height within its limit)
      for (const auto& r : q.routes) {
        const auto it = std::find(planners.begin(), planners.end(), r.planner);
        if (it == planners.end()) continue;
        const bool here = b.name == "chosen" ? r.chosen : r.height_m == b.height_m;
        if (b.name == "height" && r.height_m == b.height_m) listed = true;
        if (here && r.found) row[static_cast<std::size_t>(it - planners.begin())] = &r;
      }
      if (b.name == "chosen") listed = true;
      if (!listed) continue;
      if (std::all_of(row.begin(), row.end(), [](const RouteFigures* r) { return r; })) {
        table.push_back(row);
      } else {
        ++excluded;
      }
    }
    for (std::size_t p = 0; p < planners.size(); ++p) {
      ComparisonRow row;
      row.basis = b.name;
      row.height_m = b.height_m;
      row.planner = planners[p];
      row.n = static_cast<long>(table.size());
      row.excluded = excluded;
      std::vector<double> d, e, c, h, pp, av;
      for (const auto& t : table) {
        d.push_back(t[p]->distance_m);
        if (std::isfinite(t[p]->mean_error_m)) e.push_back(t[p]->mean_error_m);
        c.push_back(t[p]->mean_cp);
        h.push_back(t[p]->height_m);
        pp.push_back(t[p]->p);
        if (std::isfinite(t[p]->mean_availability)) av.push_back(t[p]->mean_availability);
      }
      row.mean_availability = mean_of(av);
      row.mean_distance_m = mean_of(d);
      row.mean_error_m = mean_of(e);
      row.mean_cp = mean_of(c);
      row.mean_height_m = mean_of(h);
      row.mean_p = mean_of(pp);
      out.rows.push_back(row);
    }
    // Paired differences against the conventional planner, if it ran.
    const auto conv = std::find(planners.begin(), planners.end(), PlannerKind::Conventional);
    if (conv == planners.end()) continue;
    const auto ci = static_cast<std::size_t>(conv - planners.begin());
    for (std::size_t p = 0; p < planners.size(); ++p) {
      if (p == ci) continue;
      for (int m = 0; m < 3; ++m) {
        std::vector<double> a, c, diff;
        for (const auto& t : table) {
          const double va = metric(*t[p], m), vc = metric(*t[ci], m);
          if (!std::isfinite(va) || !std::isfinite(vc)) continue;
          a.push_back(va);
          c.push_back(vc);
          diff.push_back(va - vc);
        }
        PairedRow row;
        row.basis = b.name;
        row.height_m = b.height_m;
        row.planner = planners[p];
        row.metric = kMetrics[m];
        row.n = static_cast<long>(diff.size());
        row.difference = bootstrap_mean(diff);
        row.relative_pct = bootstrap_relative(a, c);
        out.paired.push_back(row);
      }
    }
  }
  return out;
}

std::string comparison_csv(const Comparison& c, bool availability) {
  std::ostringstream s;
  s << "basis,height_m,planner,n,excluded,mean_distance_m,mean_error_m,mean_cp,mean_height_m,"
       "mean_p_h"
    << (availability ? ",mean_availability\n" : "\n");
  for (const auto& r : c.rows) {
    s << r.basis << ',' << (std::isfinite(r.height_m) ? num(r.height_m, 1) : "") << ','
      << to_string(r.planner) << ',' << r.n << ',' << r.excluded << ',' << num(r.mean_distance_m)
      << ',' << num(r.mean_error_m) << ',' << num(r.mean_cp) << ',' << num(r.mean_height_m, 1)
      << ',' << num(r.mean_p, 4);
    if (availability) s << ',' << num(r.mean_availability, 4);
    s << '\n';
  }
  return s.str();
}

std::string paired_csv(const Comparison& c) {
  std::ostringstream s;
  s << "basis,height_m,planner,reference,metric,n,mean_difference,difference_low,"
       "difference_high,relative_pct,relative_low_pct,relative_high_pct\n";
  for (const auto& r : c.paired) {
    s << r.basis << ',' << (std::isfinite(r.height_m) ? num(r.height_m, 1) : "") << ','
      << to_string(r.planner) << ",conventional," << r.metric << ',' << r.n << ','
      << num(r.difference.value) << ',' << num(r.difference.low) << ',' << num(r.difference.high)
      << ',' << num(r.relative_pct.value, 2) << ',' << num(r.relative_pct.low, 2) << ','
      << num(r.relative_pct.high, 2) << '\n';
  }
  return s.str();
}

}  // namespace canyon::planner
