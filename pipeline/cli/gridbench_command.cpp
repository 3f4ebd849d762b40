// canyon gridbench: the conventional planner on Moving AI benchmark problems, against the
// scenario file's optimal lengths.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "canyon/core/error.hpp"
#include "canyon/plan/moving_ai.hpp"
#include "canyon/plan/search.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"

namespace canyon::cli {
namespace {

struct GridbenchFlags {
  std::string map, scen, format = "table";
};

int run_gridbench(const GridbenchFlags& f) {
  const plan::Grid grid = plan::read_moving_ai_map(f.map);
  const std::vector<plan::ScenarioProblem> problems = plan::read_moving_ai_scen(f.scen);
  plan::Searcher searcher;
  long expanded = 0, mismatches = 0;
  double seconds = 0;
  if (f.format == "csv") {
    std::printf("problem,length,optimal,expanded\n");
  } else {
    std::printf("%8s %14s %14s %10s\n", "problem", "length", "optimal", "expanded");
  }
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = searcher.search(grid, p.start, p.goal, {});
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    expanded += r.expanded;
    if (!r.found || std::abs(r.length_m - p.optimal) > 1e-4) ++mismatches;
    char length[32] = "";
    if (r.found) std::snprintf(length, sizeof length, "%.8f", r.length_m);
    if (f.format == "csv") {
      std::printf("%zu,%s,%.8f,%ld\n", i, length, p.optimal, r.expanded);
    } else {
      std::printf("%8zu %14s %14.8f %10ld\n", i, r.found ? length : "unreachable", p.optimal,
                  r.expanded);
    }
  }
  std::fprintf(stderr,
               "canyon gridbench: %zu problems, %ld differ from the optimal length by > 1e-4, "
               "%ld nodes expanded in %.3f s: %.3g expansions/s (one thread)\n",
               problems.size(), mismatches, expanded, seconds,
               seconds > 0 ? static_cast<double>(expanded) / seconds : 0.0);
  return kExitOk;
}

}  // namespace

void register_gridbench(CLI::App& app, int& result) {
  auto f = std::make_shared<GridbenchFlags>();
  CLI::App* c = app.add_subcommand(
      "gridbench", "Conventional A* on Moving AI benchmark problems vs their optimal lengths");
  c->add_option("--map", f->map, "Moving AI .map file")->required();
  c->add_option("--scen", f->scen, "Moving AI .map.scen file")->required();
  c->add_option("--format", f->format, "Output format")->check(CLI::IsMember({"table", "csv"}));
  on_run(c, "canyon gridbench", result, [f] { return run_gridbench(*f); });
}

}  // namespace canyon::cli
