// canyon job check: validate a map job file against its inputs and show its work units.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "canyon/core/error.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "job_file.hpp"

namespace canyon::cli {
namespace {

int run_job_check(const std::string& path) {
  const job::Job j = job::read_job(path);
  const job::JobSummary s = job::validate_job(j);
  std::printf("job            %s (%s)\n", j.name.c_str(), j.path.c_str());
  std::printf("working CRS    %s\n", s.working_crs.c_str());
  std::printf("area           %.0f x %.0f m, %ld x %ld cells of %.2f m, %ld tiles of %d cells\n",
              s.width_m, s.height_m, s.cells_x, s.cells_y, j.grid.resolution_m, s.tiles,
              j.grid.tile_size_cells);
  std::printf("heights        %zu:", s.heights);
  for (double h : j.grid.heights_m) std::printf(" %g", h);
  std::printf(" m\n");
  // The first slot's epochs (with epoch_step_s a shorter last slot has fewer), and where they
  // fall in their steps (time.epoch_placement).
  const auto slots = j.slots();
  const std::string placement(spelling(job::kEpochPlacements, j.time.placement));
  std::printf(
      "time           %s .. %s: %zu slot(s) of %g min, %zu epochs each (epoch_placement %s)\n",
      geo::format_iso8601(j.time.start).c_str(), geo::format_iso8601(j.time.end).c_str(), s.slots,
      j.time.slot_minutes, slots.empty() ? 0 : slots.front().epochs.size(), placement.c_str());
  std::printf("buildings      %zu (%zu raised structures)\n", s.buildings, s.raised);
  std::printf("ground         %s, %.2f .. %.2f m\n", s.ground.c_str(), s.ground_min_m,
              s.ground_max_m);
  std::printf("satellites     %zu-%zu above %.0f deg at the area centre\n", s.min_satellites,
              s.max_satellites, j.receiver.mask_deg);
  std::printf("work units     %zu (tiles x slots x heights)\n", s.units);
  std::printf("evaluations    %.3g (cell, satellite) pairs\n", s.pairs);
  std::printf("store          %s\n", j.store.c_str());
  return kExitOk;
}

}  // namespace

void register_job(CLI::App& app, int& result) {
  CLI::App* job = app.add_subcommand("job", "Map job files");
  job->require_subcommand(1);
  auto path = std::make_shared<std::string>();
  CLI::App* check = job->add_subcommand(
      "check", "Validate a job file against its inputs before any work; show its work units");
  check->add_option("JOB", *path, "Job file (TOML, see schemas/job.md)")->required();
  on_run(check, "canyon job check", result, [path] { return run_job_check(*path); });
}

}  // namespace canyon::cli
