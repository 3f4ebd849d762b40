// canyon plan: batch route planning over a store's published slots (the plan stage,
// pipeline/plan/plan_batch.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "canyon/core/error.hpp"
#include "canyon/store/error_statistic.hpp"
#include "canyon/store/output_folder.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "ka_sweep.hpp"
#include "plan_batch.hpp"
#include "stderr_reporter.hpp"

namespace canyon::cli {
namespace {

struct PlanFlags {
  planner::PlanBatchOptions batch;
  std::string potential_escape = "best-first", baseline_height = "p-of-h";
  std::string planner = "all", heuristic = "octile", error_stat = "p95", cp_cost = "per-metre";
  bool per_metre = false;  // the flag of before --cp-cost (per metre is now the default)
  bool ka_sweep = false;
  double clearance_m = 0, max_memory_mb = 0;
  double alert_limit_m = 0, min_availability = 1.0;
  std::string mission, mission_altitude = "relative";
};

// One summary line per request on stdout: each planner's chosen height and figures.
void print_summary(const planner::RequestResult& res) {
  if (res.status != "ok") {
    std::printf("%-12s FAILED  %s\n", res.request.id.c_str(), res.reason.c_str());
    return;
  }
  std::printf("%-12s", res.request.id.c_str());
  for (const auto& r : res.routes) {
    if (!r.chosen) continue;
    std::printf("  %s: h %gm, %.0f m, err %.1f m, CP %.2f, P %.3f", to_string(r.planner),
                r.height_m, r.distance_m, r.mean_error_m, r.mean_cp, r.p);
  }
  std::printf("\n");
}

int run_plan(PlanFlags& f) {
  planner::PlanBatchOptions& o = f.batch;
  o.planner.heuristic =
      f.heuristic == "paper" ? plan::Heuristic::Manhattan : plan::Heuristic::Octile;
  if (f.per_metre && f.cp_cost == "per-cell")
    throw UsageError("--per-metre contradicts --cp-cost per-cell");
  o.planner.per_metre = f.cp_cost == "per-metre";
  if (!f.mission.empty())
    as_usage("", [&] { planner::parse_mission_formats(f.mission, o.mission); });
  o.mission.amsl = f.mission_altitude == "amsl";
  o.planner.potential_escape = f.potential_escape == "best-first";
  o.planner.baseline_by_p = f.baseline_height == "p-of-h";
  if (f.planner != "all") o.planner.planners = {planner::planner_from_string(f.planner)};
  o.layers.clearance_m = f.clearance_m;
  o.layers.alert_limit_m = f.alert_limit_m;
  o.layers.min_availability = f.min_availability;
  o.layers.error_variable = store::error_variable(
      require_choice(store::kErrorStatistics, f.error_stat, "error statistic"));
  o.layers.max_bytes = f.max_memory_mb * 1e6;
  // The output folder: new, empty or plan's own; the manifest is not one of its files.
  claim_output_folder(
      o.out, "plan",
      {"metrics.csv", "routes.geojson", "comparison.csv", "paired.csv", "ka_sweep.csv"},
      {o.manifest});
  StderrReporter reporter("canyon plan", false);
  const planner::PlanBatchOutcome out = planner::run_plan_batch(o, reporter, print_summary);
  store::mark_output_folder(o.out, "plan");
  std::fprintf(stderr,
               "canyon plan: %zu requests, %ld failed; routes.geojson, metrics.csv, "
               "comparison.csv and paired.csv in %s\n",
               out.manifest_requests, out.failed, o.out.c_str());
  if (f.ka_sweep) {
    const auto rows = planner::run_ka_sweep(o, planner::default_ka_sweep(), reporter);
    std::fprintf(stderr, "canyon plan: ka sweep (mu %g, %ld requests solved at every ka):\n",
                 o.planner.mu, rows.empty() ? 0L : rows.front().n);
    for (const auto& r : rows)
      std::fprintf(stderr, "  ka %.1f: %.0f m, err %.1f m, CP %.3f, h %.0f m\n", r.ka,
                   r.mean_distance_m, r.mean_error_m, r.mean_cp, r.mean_height_m);
  }
  return out.failed ? kExitBadInput : kExitOk;
}

}  // namespace

void register_plan(CLI::App& app, int& result) {
  auto f = std::make_shared<PlanFlags>();
  planner::PlanBatchOptions& b = f->batch;
  b.out = "plan-out";
  CLI::App* c = app.add_subcommand(
      "plan", "Plan every request of a manifest over a store's published slots, on every height");
  c->add_option("--store", b.store, "Store directory (written by canyon map)")->required();
  c->add_option("--manifest", b.manifest,
                "CSV (id,start_lat,start_lon,dest_lat,dest_lon,departure[,ka,max_height_m]) or "
                "GeoJSON (.geojson: LineString/MultiPoint start->destination, properties id, "
                "departure[, ka, max_height_m])")
      ->required();
  c->add_option("--planner", f->planner, "Planner(s)")
      ->check(CLI::IsMember({"proposed", "conventional", "potential", "all"}));
  c->add_option("--ka", b.planner.ka, "Weight of the CP term (paper: 0.7)")
      ->check(finite_number() & CLI::Range(0.0, 1.0));
  c->add_option("--mu", b.planner.mu, "CP scale (paper: 3.7)")
      ->check(finite_number() & CLI::Range(0.0, 1e6));
  c->add_option("--cp-cost", f->cp_cost,
                "per-metre: CP integrated along each step, ((1-ka) + ka mu CP) |step| (the same "
                "trade-off at any grid resolution); per-cell: (1-ka) |step| + ka mu CP per cell "
                "entered (the paper's eq. 11)")
      ->check(CLI::IsMember({"per-metre", "per-cell"}));
  c->add_flag("--per-metre", f->per_metre, "Same as --cp-cost per-metre (the default)");
  c->add_option("--max-memory-mb", f->max_memory_mb,
                "Refuse (fail the requests of) a slot whose layers would need more memory; "
                "default half the physical memory")
      ->check(finite_number() & CLI::Range(0.0, 1e9));
  c->add_flag("--3d", b.planner.plan_3d,
              "Also plan the proposed cost in 3D over the layer stack (planner proposed-3d: "
              "moves between adjacent layers cost their height); compare3d.csv compares it with "
              "the 2D + height choice in the same 3D graph");
  c->add_flag("--smooth", b.planner.smooth,
              "Any-angle shortcut of each chosen route (same obstacles and corner rule; cost "
              "integrated along each segment, never higher); routes.geojson gets the smoothed "
              "geometry, smoothing.csv the before/after figures");
  c->add_option("--heuristic", f->heuristic,
                "octile (admissible: optimal routes) or paper (F = G + M, M the unscaled Manhattan "
                "distance, eq. 9: inadmissible; metrics.csv gives the cost gap to the optimum)")
      ->check(CLI::IsMember({"octile", "paper"}));
  c->add_option("--error-stat", f->error_stat,
                "Error statistic over a slot's epochs the routes' error figures read (store band "
                "error_p95_m, error_p50_m, error_mean_m or error_max_m; max: canyon before the "
                "time statistics)")
      ->check(CLI::IsMember(choice_names(store::kErrorStatistics)));
  c->add_flag("--ka-sweep", f->ka_sweep,
              "Also plan the proposed planner at ka = 0, 0.1, ..., 1 (mu fixed, every request at "
              "that ka) and write ka_sweep.csv: mean distance, error, CP and height per ka (the "
              "paper's Table 5)");
  c->add_option("--baseline-height", f->baseline_height,
                "Height of the baselines (conventional, potential): p-of-h (argmin P(h), as the "
                "proposed planner: the paper's Table 4) or shortest (their shortest d(h))")
      ->check(CLI::IsMember({"p-of-h", "shortest"}));
  c->add_option(
       "--potential-escape", f->potential_escape,
       "Local minima of the potential field: best-first (the basin flooded in order of "
       "potential to a lower cell, then the descent goes on; Barraquand & Latombe) or none "
       "(the route fails there, the paper's baseline)")
      ->check(CLI::IsMember({"best-first", "none"}));
  c->add_option("--mission", f->mission,
                "Also write, for each chosen route, ground-control missions in OUT/missions/: "
                "qgc (QGroundControl .plan), wpl (MAVLink 'QGC WPL 110' .waypoints), kml (Google "
                "Earth); comma-separated");
  c->add_option("--mission-altitude", f->mission_altitude,
                "Mission altitudes: relative (above the home position, the start's ground) or "
                "amsl (above mean sea level, through the store's geoid)")
      ->check(CLI::IsMember({"relative", "amsl"}));
  c->add_option("--clearance-m", f->clearance_m, "Grow obstacles by this distance [m]")
      ->check(finite_number() & CLI::Range(0.0, 1000.0));
  CLI::Option* limit =
      c->add_option("--alert-limit-m", f->alert_limit_m,
                    "Fly only cells whose protection level is within this horizontal alert limit "
                    "[m] often enough (--min-availability): the store's availability band, "
                    "mapped with [integrity] alert_limit_m equal to it")
          ->check(finite_number() & CLI::Range(0.01, 1e4));
  c->add_option("--min-availability", f->min_availability,
                "With --alert-limit-m: the share of a slot's epochs a cell must be within the "
                "limit to be flown")
      ->check(finite_number() & CLI::Range(0.0, 1.0))
      ->needs(limit);
  c->add_option("--snap-m", b.planner.snap_m,
                "An endpoint in a building cell of the ground layer at most this far [m] from "
                "a free cell moves there (with a warning); 0 = the request fails")
      ->check(finite_number() & CLI::Range(0.0, 100.0));
  c->add_option("--out", b.out,
                "Output directory (routes.geojson, metrics.csv, comparison.csv, paired.csv)");
  c->add_option("--shared-tree-min", b.shared_tree_min,
                "Endpoints shared by at least this many requests (a depot) get one shortest-path "
                "tree per layer instead of a search per request; 0 = never")
      ->check(finite_number() & CLI::Range(0, 1000000));
  c->add_option("--landmarks", b.landmarks,
                "ALT landmarks per layer for the proposed planner (batches of >= 32 requests); "
                "0 = octile heuristic only")
      ->check(finite_number() & CLI::Range(0, 8));
  c->footer(
      "Exit status: 0 every request planned, 1 some failed (their rows say why) or the manifest "
      "or store cannot be read, 2 bad usage.");
  on_run(c, "canyon plan", result, [f] { return run_plan(*f); });
}

}  // namespace canyon::cli
