#include "ka_sweep.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "canyon/core/csv.hpp"
#include "canyon/store/durable_file.hpp"

namespace canyon::planner {

namespace fs = std::filesystem;

std::vector<double> default_ka_sweep() {
  std::vector<double> kas;
  for (int k = 0; k <= 10; ++k) kas.push_back(k / 10.0);
  return kas;
}

std::vector<KaSweepRow> run_ka_sweep(const PlanBatchOptions& options,
                                     const std::vector<double>& kas, Reporter& reporter) {
  struct Chosen {
    double distance_m, error_m, cp, height_m;
  };
  // Per ka: request id -> its chosen proposed route (absent: not solved).
  std::vector<std::map<std::string, Chosen>> chosen(kas.size());
  std::vector<std::string> ids;  // manifest order
  const fs::path scratch = fs::path(options.out) / ".ka-sweep";
  for (std::size_t k = 0; k < kas.size(); ++k) {
    PlanBatchOptions o = options;
    o.planner.planners = {PlannerKind::Proposed};
    o.planner.ka = kas[k];
    o.planner.force_ka = true;
    o.planner.plan_3d = false;
    o.planner.smooth = false;
    o.mission = {};  // the sweep's routes are figures only: no mission files in its scratch
    o.out = (scratch / ("ka-" + csv::number(kas[k], 2))).string();
    reporter.info("ka sweep: ka = " + csv::number(kas[k], 2));
    run_plan_batch(o, reporter, [&](const RequestResult& r) {
      if (k == 0) ids.push_back(r.request.id);
      for (const auto& route : r.routes) {
        if (route.chosen && route.found && route.planner == PlannerKind::Proposed)
          chosen[k][r.request.id] = {route.distance_m, route.mean_error_m, route.mean_cp,
                                     route.height_m};
      }
    });
  }
  std::error_code ec;
  fs::remove_all(scratch, ec);
  // Requests solved at every ka.
  std::vector<std::string> common;
  for (const auto& id : ids) {
    bool all = true;
    for (const auto& c : chosen) all = all && c.count(id);
    if (all) common.push_back(id);
  }
  std::vector<KaSweepRow> rows;
  for (std::size_t k = 0; k < kas.size(); ++k) {
    KaSweepRow row;
    row.ka = kas[k];
    row.n = static_cast<long>(common.size());
    row.excluded = static_cast<long>(ids.size() - common.size());
    double d = 0, e = 0, c = 0, h = 0;
    long ne = 0;
    for (const auto& id : common) {
      const Chosen& x = chosen[k].at(id);
      d += x.distance_m;
      c += x.cp;
      h += x.height_m;
      if (std::isfinite(x.error_m)) e += x.error_m, ++ne;
    }
    if (row.n > 0) {
      const auto n = static_cast<double>(row.n);
      row.mean_distance_m = d / n;
      row.mean_cp = c / n;
      row.mean_height_m = h / n;
      row.mean_error_m = ne ? e / static_cast<double>(ne) : NAN;
    }
    rows.push_back(row);
  }
  store::write_file_durably((fs::path(options.out) / "ka_sweep.csv").string(),
                            ka_sweep_csv(rows, options.planner.mu));
  return rows;
}

std::string ka_sweep_csv(const std::vector<KaSweepRow>& rows, double mu) {
  std::ostringstream s;
  s << "ka,mu,n,excluded,mean_distance_m,mean_error_m,mean_cp,mean_height_m\n";
  for (const auto& r : rows) {
    s << csv::number(r.ka, 2) << ',' << csv::number(mu, 3) << ',' << r.n << ',' << r.excluded << ','
      << csv::number(r.mean_distance_m) << ',' << csv::number(r.mean_error_m) << ','
      << csv::number(r.mean_cp) << ',' << csv::number(r.mean_height_m, 1) << '\n';
  }
  return s.str();
}

}  // namespace canyon::planner
