// canyon validate: the probe's prediction at every site of a sites CSV over a time window,
// summarised like a measurement and compared with the measured columns (the validation stage,
// pipeline/validate).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "canyon/core/error.hpp"
#include "canyon/store/output_folder.hpp"
#include "city_options.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "obs_validation.hpp"
#include "receiver_options.hpp"
#include "stderr_reporter.hpp"
#include "validation.hpp"

namespace canyon::cli {
namespace {

struct ValidateFlags {
  std::string sites, from, to, out, engine = "fast", store, slot;
  std::string obs, truth, at, truth_vertical = "ellipsoidal", iono = "auto";
  std::string statistic = "error", code_noise = "auto";
  std::string error_model;
  double alert_limit_m = 50;
  receiver::IntegrityBudget budget;
  std::uint64_t seed = 1;
  double window_s = 10;
  std::vector<std::string> buildings, nav;
  CityLoadFlags load;
  ReceiverFlags receiver;
  double step_s = 60, snap_m = 3, extrapolate_h = 0, position_uncertainty_m = 0, session_s = 0;
  bool no_progress = false, step_s_given = false, yes = false;
};

int run_store_validate(const ValidateFlags& f) {
  validate::StoreValidationOptions o;
  o.sites = f.sites;
  o.store = f.store;
  if (!f.slot.empty())
    o.slot = as_usage("--slot", [&] { return store::SlotChoice::parse(f.slot); });
  o.snap_m = f.snap_m;
  o.out = f.out;
  StderrReporter reporter("canyon validate", !f.no_progress);
  const auto r = validate::run_store_validation(o, reporter);
  std::printf("sites          %zu (%zu predicted, %zu outside the store or inside a building)\n",
              r.sites, r.predicted, r.sites - r.predicted);
  std::printf("written        %s/sites.csv, %s/summary.json\n", o.out.c_str(), o.out.c_str());
  return kExitOk;
}

int run_obs_validate(const ValidateFlags& f) {
  if (f.buildings.empty() || f.nav.empty() || (f.truth.empty() == f.at.empty()))
    throw UsageError("--obs needs --buildings, --nav and one of --truth or --at");
  validate::ObsValidationOptions o;
  as_usage("", [&] {
    if (!f.from.empty()) o.from = geo::parse_iso8601(f.from);
    if (!f.to.empty()) o.to = geo::parse_iso8601(f.to);
    o.probe.receiver = f.receiver.resolve();
    o.residuals.iono = validate::iono_mode_from_string(f.iono);
    if (!f.at.empty()) {
      // The antenna's height is part of the truth: no default.
      if (std::count(f.at.begin(), f.at.end(), ',') != 2)
        throw std::invalid_argument("--at expects LAT,LON,H (degrees, metres), got '" + f.at + "'");
      o.at = parse_lat_lon_height(f.at);
    }
  });
  o.obs = f.obs;
  o.truth_csv = f.truth;
  o.truth_vertical = f.truth_vertical == "orthometric" ? validate::TruthVertical::Orthometric
                                                       : validate::TruthVertical::Ellipsoidal;
  o.out = f.out;
  o.step_s = f.step_s_given ? f.step_s : 0;
  o.window_s = f.window_s;
  o.receiver_profile = f.receiver.profile.empty() ? "paper" : f.receiver.profile;
  o.probe.buildings = f.buildings;
  o.probe.load = f.load.to_options();
  o.probe.navigation = f.nav;
  o.probe.extrapolate_h = f.extrapolate_h;
  o.probe.snap_m = f.snap_m;
  o.probe.reference_engine = f.engine == "reference";
  if (!f.error_model.empty()) {
    o.error_model = receiver::ErrorModel::read(f.error_model);
    o.error_model_path = f.error_model;
  }
  o.budget = f.budget;
  o.alert_limit_m = f.alert_limit_m;
  StderrReporter reporter("canyon validate", !f.no_progress);
  watch_interrupts();
  const auto r = validate::run_obs_validation(o, reporter);
  if (r.interrupted) throw Interrupted("interrupted; nothing written");
  std::printf("epochs         %ld read, %ld compared (%ld outside the window, %ld without truth)\n",
              r.epochs_read, r.epochs_used, r.epochs_outside_window, r.epochs_no_truth);
  std::printf(
      "satellites     %ld rows above the mask, %ld tracked; %ld observed satellite-epochs "
      "without an orbit skipped\n",
      r.rows, r.tracked, r.no_orbit);
  std::printf("written        %s/satellites.csv, %s/epochs.csv, %s/summary.json\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str());
  return kExitOk;
}

int run_validate_mode(const ValidateFlags& f) {
  if (!f.obs.empty()) return run_obs_validate(f);
  if (f.sites.empty()) throw UsageError("give --sites (or --obs)");
  if (!f.store.empty()) return run_store_validate(f);
  if (f.buildings.empty() || f.nav.empty() || f.from.empty() != f.to.empty())
    throw UsageError(
        "give --buildings, --nav and --from with --to (or --store); --from/--to may be left out "
        "when every site has its own from, to");
  validate::ValidationOptions o;
  o.statistic =
      f.statistic == "scatter" ? validate::SiteStatistic::Scatter : validate::SiteStatistic::Error;
  if (o.statistic == validate::SiteStatistic::Scatter && f.session_s > 0)
    throw UsageError(
        "--statistic scatter is over each site's window (its own from, to, or --from/--to): it "
        "does not take --session-s");
  // Code tracking noise: on for the scatter (what makes a static fix wander), off for the
  // error unless asked for.
  if (f.code_noise == "on" ||
      (f.code_noise == "auto" && o.statistic == validate::SiteStatistic::Scatter))
    o.probe.code_noise_seed = f.seed;
  as_usage("", [&] {
    if (!f.from.empty()) o.from = geo::parse_iso8601(f.from);
    if (!f.to.empty()) o.to = geo::parse_iso8601(f.to);
    o.probe.receiver = f.receiver.resolve();
  });
  if (o.from && *o.to - *o.from < 0)
    throw UsageError("--to " + f.to + " is before --from " + f.from);
  o.sites = f.sites;
  o.out = f.out;
  o.step_s = f.step_s;
  o.receiver_profile = f.receiver.profile.empty() ? "paper" : f.receiver.profile;
  o.probe.buildings = f.buildings;
  o.probe.load = f.load.to_options();
  o.probe.navigation = f.nav;
  o.probe.extrapolate_h = f.extrapolate_h;
  o.probe.snap_m = f.snap_m;
  o.position_uncertainty_m = f.position_uncertainty_m;
  o.session_s = f.session_s;
  o.yes = f.yes;
  o.probe.reference_engine = f.engine == "reference";
  StderrReporter reporter("canyon validate", !f.no_progress);
  const auto r = validate::run_validation(o, reporter);
  std::printf("sites          %zu (%zu predicted, %zu outside the model or inside a building)\n",
              r.sites, r.predicted, r.sites - r.predicted);
  std::printf("epochs         %zu per site%s, every %g s\n", r.epochs, o.from ? "" : " at least",
              o.step_s);
  std::printf("written        %s/sites.csv, %s/summary.json\n", o.out.c_str(), o.out.c_str());
  return kExitOk;
}

// The output folder: new, empty or validate's own, and not holding an input that an output
// would replace (a sites file named sites.csv in --out).
void claim_validate_out(const ValidateFlags& f) {
  std::vector<std::string> inputs = {f.sites, f.obs, f.truth, f.load.terrain, f.error_model};
  inputs.insert(inputs.end(), f.buildings.begin(), f.buildings.end());
  inputs.insert(inputs.end(), f.nav.begin(), f.nav.end());
  claim_output_folder(f.out, "validate",
                      {"summary.json", "sites.csv", "satellites.csv", "epochs.csv"}, inputs);
}

int run_validate(const ValidateFlags& f) {
  claim_validate_out(f);
  const int rc = run_validate_mode(f);
  // Marked once outputs exist (a refused or failed run leaves no folder behind).
  if (rc == kExitOk) store::mark_output_folder(f.out, "validate");
  return rc;
}

}  // namespace

void register_validate(CLI::App& app, int& result) {
  auto f = std::make_shared<ValidateFlags>();
  CLI::App* c = app.add_subcommand(
      "validate",
      "Predicted error percentiles at measured sites over a time window, compared with the "
      "measurements (rank correlation, AUC of the worst sites, bias, RMSE)");
  auto* sites = c->add_option("--sites", f->sites,
                              "Sites CSV: site_id,lat,lon; optional height_agl_m, class, from, "
                              "to (the site's own window) and measured columns (err_p50_m, "
                              "err_p95_m, ...)");
  auto* obs = c->add_option("--obs", f->obs,
                            "A receiver's RINEX 2.11/3.0x observation file (plain or gzip): "
                            "compare satellite by satellite (satellites.csv, epochs.csv)")
                  ->excludes(sites);
  c->add_option("--truth", f->truth,
                "With --obs: the true position per epoch, CSV time,lat,lon,height or "
                "week,tow,lat,lon,height (or headerless tow,tow,lat,lon,height)")
      ->needs(obs);
  c->add_option("--at", f->at, "With --obs: a static antenna's true position LAT,LON,H")
      ->needs(obs);
  c->add_option("--truth-vertical", f->truth_vertical,
                "With --obs: the truth's heights are ellipsoidal (GNSS truth, the default) or "
                "orthometric (converted with --geoid)")
      ->check(CLI::IsMember({"ellipsoidal", "orthometric"}))
      ->needs(obs);
  c->add_option("--iono", f->iono,
                "With --obs: the ionosphere in the residuals: auto (the two frequencies where "
                "recorded, else the GPS broadcast model), broadcast, none")
      ->check(CLI::IsMember({"auto", "broadcast", "none"}))
      ->needs(obs);
  c->add_option("--error-model", f->error_model,
                "With --obs: an error model (canyon errormodel fit) for each epoch's integrity "
                "fix and horizontal protection level (epochs.csv int_h_error_m, hpl_m)")
      ->needs(obs);
  c->add_option("--alert-limit-m", f->alert_limit_m,
                "With --error-model: horizontal alert limit, m (availability, hazardous "
                "misleading information)")
      ->check(finite_number() & CLI::Range(0.1, 10000.0));
  add_integrity_budget_flags(*c, f->budget);
  c->add_option("--window-s", f->window_s,
                "With --obs: window of the per-window fix-error comparison, s")
      ->check(finite_number() & CLI::Range(1.0, 86400.0))
      ->needs(obs);
  auto* store = c->add_option("--store", f->store,
                              "Read the predictions from a map store's bands instead of probing "
                              "(no --buildings, --nav, --from, --to)");
  c->add_option("--slot", f->slot,
                "With --store: a time in the published slot to read (default: the only one)")
      ->needs(store);
  auto* buildings =
      c->add_option("--buildings", f->buildings, "Building source(s) (any OGR format)");
  add_city_load_flags(*c, f->load);
  auto* nav = c->add_option("--nav", f->nav, "Navigation file(s): RINEX nav, YUMA, SEM");
  c->add_option("--extrapolate-h", f->extrapolate_h,
                "Propagate broadcast records up to this many hours past their validity "
                "(GLONASS at most 4 h, SBAS never); 0 = off")
      ->check(finite_number() & CLI::Range(0.0, 168.0));
  auto* from = c->add_option("--from", f->from, "Window start, ISO 8601 with a scale");
  auto* to = c->add_option("--to", f->to, "Window end (inclusive), ISO 8601 with a scale");
  for (auto* opt : {buildings, nav, from, to}) opt->excludes(store);
  c->add_option("--step-s", f->step_s, "Seconds between epochs (--obs: default every epoch)")
      ->check(finite_number() & CLI::Range(1.0, 86400.0))
      ->each([f](const std::string&) { f->step_s_given = true; });
  c->add_option("--snap-m", f->snap_m,
                "A site at most this far inside a footprint is moved out (0.25 m beyond the wall)")
      ->check(finite_number() & CLI::Range(0.0, 100.0));
  c->add_option("--position-uncertainty-m", f->position_uncertainty_m,
                "How far a site's true position may be from its coordinates against the city "
                "model: also predict at 12 free points within it and pool them (0: the point)")
      ->check(finite_number() & CLI::Range(0.0, 50.0))
      ->excludes(store);
  c->add_option("--statistic", f->statistic,
                "What the predicted percentiles are of: error (the fix against the site point, "
                "the default) or scatter (the fix's distance from the window's median fix, as "
                "a measurement around its own median reports)")
      ->check(CLI::IsMember({"error", "scatter"}))
      ->excludes(store)
      ->excludes(obs);
  c->add_option("--code-noise", f->code_noise,
                "Code tracking (DLL thermal) noise on each pseudorange at its C/N0: auto (on "
                "with --statistic scatter), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->excludes(store)
      ->excludes(obs);
  c->add_option("--seed", f->seed, "Seed of the code noise (runs with one seed reproduce)")
      ->excludes(store)
      ->excludes(obs);
  c->add_option("--session-s", f->session_s,
                "Length of one measurement session, s: predict p50/p95 as the mean over every "
                "session of this length in the window of its own percentiles (0: over the "
                "whole window)")
      ->check(finite_number() & CLI::Range(0.0, 86400.0))
      ->excludes(store);
  add_receiver_flags(*c, f->receiver, false, true);
  c->add_option("--engine", f->engine, "Ray-tracing engine")
      ->check(CLI::IsMember({"fast", "reference"}));
  c->add_option("--out", f->out, "Output directory (sites.csv, summary.json)")->required();
  c->add_flag("--no-progress", f->no_progress, "No progress bar on stderr");
  c->add_flag("--yes", f->yes,
              "Go ahead with more than 1 million site-epochs (sites x epochs x points)");
  c->footer(
      "Either --buildings, --nav, --from and --to (probe every site over the window; a site "
      "with from, to columns over its own) or --store [--slot] (read a map store).\nExit status: 0 "
      "done, 1 bad input (a file), 2 bad usage.");
  on_run(c, "canyon validate", result, [f] { return run_validate(*f); });
}

}  // namespace canyon::cli
