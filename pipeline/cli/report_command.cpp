// canyon report --store DIR [--plan DIR] [--validation DIR] [--out DIR]: a static HTML report of a
// store's slot and the routes planned on it (maps with routes, P(h) tables, error along routes,
// receiver, sky); or, with --validation alone, of a canyon validate output directory.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "canyon/core/error.hpp"
#include "canyon/store/output_folder.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "report_builder.hpp"
#include "stderr_reporter.hpp"

namespace canyon::cli {

void register_report(CLI::App& app, int& result) {
  auto o = std::make_shared<report::ReportOptions>();
  auto quiet = std::make_shared<bool>(false);
  auto slot = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "report", "Static HTML report of a store's slot and of a plan run on it (opens from disk)");
  auto* store = c->add_option("--store", o->store_dir,
                              "Store directory (needed unless --validation is given alone)");
  c->add_option("--plan", o->plan_dir,
                "Output directory of canyon plan (metrics.csv, routes.geojson)")
      ->needs(store);
  c->add_option("--out", o->out_dir,
                "Report directory (default: STORE/report, or VALIDATION/report without --store)");
  auto* validation = c->add_option(
      "--validation", o->validation_dir,
      "A canyon validate output directory: for --sites/--store runs (sites.csv, summary.json) "
      "predicted vs measured scatter plots, ROC curves and the per-class agreement table; for "
      "--obs runs (satellites.csv, epochs.csv, summary.json) sky plots by predicted class and by "
      "measured C/N0, residual against predicted error, C/N0, and fix errors over time");
  c->add_option("--slot", *slot,
                "Slot id or an instant inside it (ISO 8601 with a scale); default: the routes' "
                "slot, else the first published");
  c->add_option("--job", o->job_path,
                "Job file for buildings, receiver and navigation (default: the latest run's)");
  c->add_option("--max-px", o->max_px, "Longer side of the map images in pixels")
      ->check(finite_number() & CLI::Range(64, 8000));
  c->add_flag("--no-progress", *quiet, "No progress lines on stderr");
  c->footer(
      "Writes OUT/index.html, OUT/maps/*.png and OUT/plots/*.svg; no JavaScript, no network.");
  on_run(c, "canyon report", result, [o, quiet, slot, store, validation] {
    if (store->count() == 0 && validation->count() == 0)
      throw UsageError(
          "give --store DIR (a store's report), --validation DIR (a validation's), or both");
    if (!slot->empty())
      o->slot = as_usage("--slot", [&] { return store::SlotChoice::parse(*slot); });
    if (o->out_dir.empty())
      o->out_dir = (std::filesystem::path(o->store_dir.empty() ? o->validation_dir : o->store_dir) /
                    "report")
                       .string();
    claim_output_folder(o->out_dir, "report", {"index.html"});
    StderrReporter reporter("canyon report", false, !*quiet);
    const report::ReportOutcome r = report::write_report(*o, reporter);
    store::mark_output_folder(o->out_dir, "report");
    for (const auto& n : r.notes) std::cerr << "canyon report: note: " << n << '\n';
    if (o->store_dir.empty())
      std::printf("report         %s\nplots          %d\n", r.index_html.c_str(), r.plots);
    else
      std::printf(
          "report         %s\nslot           %s\nmaps           %d\nplots          %d\n"
          "requests       %d\n",
          r.index_html.c_str(), r.slot_id.c_str(), r.maps, r.plots, r.requests);
    return kExitOk;
  });
}

}  // namespace canyon::cli
