// canyon map JOB: run the map stage (tiles x slots x heights -> rasters + index).
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "canyon/core/error.hpp"
#include "canyon/geo/time.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "job_file.hpp"
#include "map_runner.hpp"
#include "stderr_reporter.hpp"

namespace canyon::cli {
namespace {

struct MapFlags {
  std::string job, store, shard, window;
  bool force = false, no_progress = false, no_verify = false, yes = false;
  double max_pairs = 1e11;  // about 3 h at this machine's ~10 M pairs/s
};

// Upper bound of the store's size for a job: 5 Float32 bands + a Byte mask per cell, layer and
// slot, uncompressed, plus a third for overviews (DEFLATE usually halves it); per unit two
// files' headers and index rows (24 KB), and the index, mosaics and project (1 MB).
double store_bytes_estimate(const job::JobSummary& s) {
  const double cells = static_cast<double>(s.cells_x) * static_cast<double>(s.cells_y) *
                       static_cast<double>(s.heights) * static_cast<double>(s.slots);
  return cells * (5 * 4 + 1) * 4.0 / 3.0 + static_cast<double>(s.units) * 24e3 + 1e6;
}

// Free bytes on the filesystem that will hold `dir` (its nearest existing ancestor).
double free_bytes(std::filesystem::path dir) {
  std::error_code ec;
  dir = std::filesystem::absolute(dir, ec);
  while (!dir.empty() && !std::filesystem::exists(dir, ec)) dir = dir.parent_path();
  const auto sp = std::filesystem::space(dir.empty() ? "/" : dir, ec);
  return ec ? -1.0 : static_cast<double>(sp.available);
}

// Resource guard: a job larger than --max-pairs, or whose store may not fit on its disk, is
// stopped before any work with the estimate, unless --yes.
bool within_limits(const MapFlags& f, const job::Job& job, const job::JobSummary& s) {
  const double bytes = store_bytes_estimate(s);
  const double free = free_bytes(f.store.empty() ? job.store : f.store);
  std::ostringstream why;
  if (s.pairs > f.max_pairs) {
    why << "the job needs " << s.pairs << " (cell, satellite) evaluations (" << s.cells_x << " x "
        << s.cells_y << " cells x " << s.heights << " heights x " << s.slots
        << " slots x epochs x satellites), more than --max-pairs " << f.max_pairs << " (about "
        << static_cast<long>(std::ceil(s.pairs / 1e7 / 60)) << " min at 10 M pairs/s)";
  }
  if (free >= 0 && bytes > free) {
    if (!why.str().empty()) why << "; and ";
    char sizes[96];
    std::snprintf(sizes, sizeof sizes, "%.1f MB, %.1f MB are free there", bytes / 1e6, free / 1e6);
    why << "its store may need up to " << sizes;
  }
  if (why.str().empty() || f.yes) return true;
  std::cerr << "canyon map: " << f.job << ": " << why.str()
            << ". Nothing was written; run again with --yes to go ahead.\n";
  return false;
}

std::optional<long> env_long(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end) throw std::invalid_argument(std::string(name) + "='" + v + "' is not an integer");
  return x;
}

// --shard K/N (K from 0), else Slurm's array variables, else Kubernetes' Indexed Job index
// (with CANYON_SHARD_COUNT, since Kubernetes does not export the completion count).
std::optional<store::Shard> shard_from(const std::string& flag) {
  store::Shard s;
  if (!flag.empty()) {
    const auto slash = flag.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("");
      std::size_t a = 0, b = 0;
      s.index = std::stoi(flag.substr(0, slash), &a);
      s.count = std::stoi(flag.substr(slash + 1), &b);
      if (a != slash || b != flag.size() - slash - 1) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw std::invalid_argument("--shard '" + flag + "': expected K/N, e.g. 0/4");
    }
  } else if (auto id = env_long("SLURM_ARRAY_TASK_ID")) {
    const auto count = env_long("SLURM_ARRAY_TASK_COUNT");
    if (!count)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT");
    s.index = static_cast<int>(*id - env_long("SLURM_ARRAY_TASK_MIN").value_or(0));
    s.count = static_cast<int>(*count);
  } else if (auto k = env_long("JOB_COMPLETION_INDEX")) {
    const auto count = env_long("CANYON_SHARD_COUNT");
    if (!count)
      throw std::invalid_argument(
          "JOB_COMPLETION_INDEX is set: set CANYON_SHARD_COUNT to the Job's completions");
    s.index = static_cast<int>(*k);
    s.count = static_cast<int>(*count);
  } else {
    return std::nullopt;
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument("shard " + s.text() + ": need 0 <= K < N");
  }
  if (s.count == 1) return std::nullopt;
  return s;
}

int run_map_command(const MapFlags& f) {
  const std::optional<store::Shard> shard = as_usage("", [&] { return shard_from(f.shard); });
  job::Job job = job::read_job(f.job);
  if (!f.window.empty()) {
    // --window START/END replaces the job's [time] start and end (the nightly recipe maps
    // tomorrow with it, without rewriting the job file).
    as_usage("--window '" + f.window + "'", [&] {
      const auto slash = f.window.find('/');
      if (slash == std::string::npos) throw std::invalid_argument("expected START/END");
      job.time.start = geo::parse_iso8601(f.window.substr(0, slash));
      job.time.end = geo::parse_iso8601(f.window.substr(slash + 1));
      if (!(job.time.end - job.time.start > 0))
        throw std::invalid_argument("END is not after START");
    });
  }
  // Before any work: a bad or oversized job changes nothing in the store.
  const job::JobSummary summary = job::validate_job(job);
  if (!within_limits(f, job, summary)) return kExitUsage;
  watch_interrupts();
  map::MapOptions o;
  o.store_override = f.store;
  o.force = f.force;
  o.shard = shard;
  o.verify = !f.no_verify;
  StderrReporter reporter("canyon map", !f.no_progress);
  const map::MapOutcome r = map::run_map(job, o, reporter);
  std::printf("store          %s\n", r.store.c_str());
  std::printf("index          %s%s\n", r.index.c_str(),
              shard ? "  (shard fragment: run `canyon store merge` when all shards are done)" : "");
  std::printf("units          %ld in this run: %ld computed, %ld up to date, %ld failed\n",
              r.units_total, r.computed, r.reused, r.failed);
  if (r.computed) {
    std::printf(
        "computed       %.0f cells in %.1f s: %.0f cells/s, %.3g (cell, satellite) pairs/s\n",
        r.cells_computed, r.seconds, r.cells_computed / r.seconds, r.pairs / r.seconds);
    // Where the time went: the epochs' tracing, their per-cell prediction and fix, and the
    // rest (loading, contact points, rasters, index).
    std::printf("time           %.1f s ray tracing, %.1f s prediction and fix, %.1f s the rest\n",
                r.trace_s, r.predict_s, std::max(0.0, r.seconds - r.trace_s - r.predict_s));
    if (r.hpl_computed + r.hpl_reused > 0)
      std::printf(
          "integrity      %ld protection levels: %ld computed, %.1f %% the same signals as a "
          "neighbouring cell's\n",
          r.hpl_computed + r.hpl_reused, r.hpl_computed,
          100.0 * static_cast<double>(r.hpl_reused) /
              static_cast<double>(r.hpl_computed + r.hpl_reused));
    // Those are wall-clock seconds, which a loaded machine stretches; what the run cost is its
    // CPU time (every thread, loading included): what benchmarks compare.
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto seconds = [](const timeval& t) {
      return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    std::printf("cpu            %.1f s (user %.1f + sys %.1f, all threads, the whole run)\n",
                seconds(u.ru_utime) + seconds(u.ru_stime), seconds(u.ru_utime),
                seconds(u.ru_stime));
  }
  if (!shard) {
    std::printf("published      %ld slot(s) in this run\n", r.slots_published);
    std::printf(
        "open in QGIS   %s/canyon.qgs (every published layer, styled), or one mosaic: "
        "%s/mosaics/<slot>/<height>/<variable>.vrt\n",
        r.store.c_str(), r.store.c_str());
  }
  if (r.interrupted) {
    std::cerr << "canyon map: interrupted; completed units are kept, re-run to resume\n";
    return kExitInterrupted;
  }
  return r.failed ? kExitBadInput : kExitOk;
}

}  // namespace

void register_map(CLI::App& app, int& result) {
  auto f = std::make_shared<MapFlags>();
  CLI::App* c = app.add_subcommand(
      "map", "Run a map job: error and contact-point rasters per tile x slot x height + index");
  c->add_option("JOB", f->job, "Job file (TOML, see schemas/job.md)")->required();
  c->add_option("--store", f->store, "Store directory (overrides the job's output.store)");
  c->add_option("--window", f->window,
                "Time window START/END (ISO 8601 with a scale each), instead of the job's [time] "
                "start and end");
  c->add_flag("--force", f->force, "Recompute every unit, even those up to date");
  c->add_option("--shard", f->shard,
                "Compute only share K of N (K from 0); default from SLURM_ARRAY_TASK_ID/COUNT "
                "or JOB_COMPLETION_INDEX + CANYON_SHARD_COUNT");
  c->add_flag("--no-progress", f->no_progress, "No progress output on stderr");
  c->add_option("--max-pairs", f->max_pairs,
                "Refuse jobs needing more (cell, satellite) evaluations than this without --yes")
      ->check(finite_number() & CLI::NonNegativeNumber);
  c->add_flag("--yes", f->yes,
              "Go ahead even when the job exceeds --max-pairs or its store may not fit on disk");
  c->add_flag("--no-verify", f->no_verify,
              "Trust reused units' files without re-checking their checksums");
  c->footer(
      "Exit status: 0 done, 1 bad input (job file, its inputs) or some units failed, 2 bad usage "
      "(options; a job over the resource guard without --yes), 130 interrupted (re-run to "
      "resume).");
  on_run(c, "canyon map", result, [f] { return run_map_command(*f); });
}

}  // namespace canyon::cli
