// canyon store info|verify|prune|merge|upgrade|export STORE: look after a tile store (libs/store
// TileStore).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "canyon/geo/time.hpp"
#include "canyon/store/tile_store.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "qgis_project.hpp"
#include "store_export.hpp"

namespace canyon::cli {
namespace {

int run_info(const std::string& dir) {
  const store::TileStore store = store::TileStore::open(dir);
  std::printf("store          %s\n", dir.c_str());
  std::printf("schema         version %d\n", store.schema_version());
  std::printf("grid           %s\n", store.grid_key().value_or("(none)").c_str());
  std::printf("%-18s %-22s %-22s %9s %-22s\n", "slot", "start_utc", "end_utc", "units",
              "published_at");
  for (const auto& s : store.slot_states()) {
    std::printf("%-18s %-22s %-22s %4ld/%-4ld %-22s\n", s.slot.id.c_str(), s.slot.start_utc.c_str(),
                s.slot.end_utc.c_str(), s.done, s.expected,
                s.published_at ? s.published_at->c_str() : "not published");
  }
  // Where each slot's orbits came from (stores made before canyon recorded it have no table).
  for (const auto& s : store.slot_states()) {
    std::vector<store::SlotOrbit> orbits;
    try {
      orbits = store.slot_orbits(s.slot.id);
    } catch (const std::exception&) {
      std::printf("orbits         %s: not recorded (store made by an older canyon)\n",
                  s.slot.id.c_str());
      continue;
    }
    std::printf("orbits         %s: %s\n", s.slot.id.c_str(),
                store::summarize_orbits(orbits).c_str());
  }
  return kExitOk;
}

int run_verify(const std::string& dir) {
  const store::TileStore::Verified v = store::TileStore::open(dir).verify();
  std::printf("index integrity  %s\n", v.integrity.c_str());
  for (const auto& [path, what] : v.problems)
    std::printf("%-16s %s\n", what == "missing" ? "missing" : "checksum differs", path.c_str());
  const long bad = (v.integrity == "ok" ? 0 : 1) + static_cast<long>(v.problems.size());
  std::printf("rasters checked  %ld, problems %ld\n", v.files, bad);
  return bad ? kExitBadInput : kExitOk;
}

// "7d", "12h", "30m", "90s" -> seconds; refuses ages that do not fit a time.
long parse_age(const std::string& text) {
  std::size_t used = 0;
  long n = -1;
  try {
    n = std::stol(text, &used);
  } catch (const std::exception&) {
  }
  const std::string unit = n >= 0 ? text.substr(used) : "";
  const long scale = unit == "d"   ? 86400
                     : unit == "h" ? 3600
                     : unit == "m" ? 60
                     : unit == "s" ? 1
                                   : 0;
  if (n < 0 || scale == 0)
    throw std::invalid_argument("--older-than '" + text + "': expected a number with d, h, m or s");
  constexpr long kMaxSeconds = 1000L * 366 * 86400;  // a thousand years
  if (n > kMaxSeconds / scale)
    throw std::invalid_argument("--older-than '" + text + "': more than a thousand years");
  return n * scale;
}

// `seconds` before `now` (ISO 8601 with a scale; empty: the wall clock) as UTC text.
std::string utc_before(long seconds, const std::string& now) {
  std::time_t reference = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  if (!now.empty()) {
    // The instant's UTC calendar time (to the second) as POSIX seconds.
    const geo::CivilTime c = geo::to_civil(geo::parse_iso8601(now), geo::TimeScale::UTC);
    std::tm tm{};
    tm.tm_year = c.year - 1900, tm.tm_mon = c.month - 1, tm.tm_mday = c.day;
    tm.tm_hour = c.hour, tm.tm_min = c.minute, tm.tm_sec = static_cast<int>(c.second);
    reference = timegm(&tm);
  }
  const std::time_t t = reference - seconds;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char out[32];
  std::strftime(out, sizeof out, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return out;
}

int run_prune(const std::string& dir, const std::string& older_than, const std::string& now,
              bool dry_run) {
  // A bad age or instant is bad input (exit 1, as documented), not bad usage.
  const std::string cutoff = utc_before(parse_age(older_than), now);
  if (dry_run) {
    for (const auto& s : store::TileStore::open(dir).slots_ending_before(cutoff))
      std::printf("would prune slot %s\n", s.c_str());
    return kExitOk;
  }
  store::TileStore store = store::TileStore::open_writer(dir, std::nullopt, false);
  store.set_decorations(gis::qgis_decorations());
  const store::TileStore::Pruned p = store.prune_before(cutoff);
  for (const auto& s : p.slots) std::printf("pruned slot %s\n", s.c_str());
  std::printf("pruned %zu slot(s) ending before %s, %zu file(s)\n", p.slots.size(), cutoff.c_str(),
              p.files);
  for (const auto& problem : store.cleanup_problems())
    std::cerr << "canyon store: error: " << dir << ": " << problem << '\n';
  return store.cleanup_problems().empty() ? kExitOk : kExitBadInput;
}

// Opening a store as its writer applies what this canyon's index has beyond the store's.
int run_upgrade(const std::string& dir) {
  const store::TileStore store = store::TileStore::open_writer(dir, std::nullopt, false);
  std::printf(
      "store          %s\nschema         version %d, every table and column this canyon "
      "declares\n",
      dir.c_str(), store.schema_version());
  return kExitOk;
}

int run_merge(const std::string& dir) {
  store::TileStore store = store::TileStore::open_writer(dir, std::nullopt, false);
  store.set_decorations(gis::qgis_decorations());
  const store::TileStore::Merged m = store.merge_fragments();
  for (const auto& [f, n] : m.fragments) std::printf("merged %ld unit(s) from %s\n", n, f.c_str());
  std::printf("merged %ld unit(s) from %zu fragment(s); published %ld slot(s)\n", m.units,
              m.fragments.size(), m.published);
  for (const auto& s : store.slot_states()) {
    if (!s.complete()) {
      std::printf("slot %s incomplete: %ld of %ld units (a shard failed? re-run it, then merge)\n",
                  s.slot.id.c_str(), s.done, s.expected);
    }
  }
  return kExitOk;
}

int run_export(const std::string& dir, const std::string& out, const std::string& slot) {
  std::optional<store::SlotChoice> only;
  if (!slot.empty()) only = as_usage("--slot", [&] { return store::SlotChoice::parse(slot); });
  claim_output_folder(out, "store export", {"catalog.json"});
  const gis::ExportResult r = gis::export_store(dir, out, only, [](const std::string& what) {
    std::fprintf(stderr, "canyon store export: %s\n", what.c_str());
  });
  std::printf("exported %d item(s): %d COG(s) written, %d up to date; catalogue %s/catalog.json\n",
              r.items, r.cogs_written, r.cogs_kept, out.c_str());
  if (r.slots_removed)
    std::printf("removed %d slot folder(s) the store no longer publishes\n", r.slots_removed);
  return kExitOk;
}

}  // namespace

void register_store(CLI::App& app, int& result) {
  CLI::App* st = app.add_subcommand("store", "Inspect and maintain a tile store");
  st->require_subcommand(1);
  st->footer(
      "Exit status: 0 done, 1 bad input (not a store, a bad age, problems found), 2 bad usage.");
  struct Flags {
    std::string dir, older, out, slot, now;
    bool dry = false;
  };
  auto f = std::make_shared<Flags>();
  // Each maintenance command takes the store directory and reports errors the same way.
  const auto command = [&](const char* name, const char* help, auto run) {
    CLI::App* c = st->add_subcommand(name, help);
    c->add_option("STORE", f->dir, "Store directory")->required();
    on_run(c, "canyon store", result, [f, run] { return run(*f); });
    return c;
  };
  command("info", "Slots, their units and publication",
          [](const Flags& x) { return run_info(x.dir); });
  command("verify", "Index integrity and every published raster's checksum",
          [](const Flags& x) { return run_verify(x.dir); });
  CLI::App* prune = command("prune", "Remove slots that ended long ago",
                            [](const Flags& x) { return run_prune(x.dir, x.older, x.now, x.dry); });
  prune->add_option("--older-than", f->older, "Age of the slot's end, e.g. 7d, 12h")->required();
  prune->add_option("--now", f->now,
                    "Count the age from this instant (ISO 8601 with a scale) instead of the wall "
                    "clock: from the day a job mapped, not the day it runs");
  prune->add_flag("--dry-run", f->dry, "Only list the slots that would go");
  command("merge", "Merge shard fragments into the index and publish slots",
          [](const Flags& x) { return run_merge(x.dir); });
  command("upgrade", "Bring a store made by an older canyon up to this one's index",
          [](const Flags& x) { return run_upgrade(x.dir); });
  CLI::App* exp =
      command("export",
              "One Cloud-Optimised GeoTIFF per published (slot, height, variable) and a STAC 1.0.0 "
              "catalogue over them",
              [](const Flags& x) { return run_export(x.dir, x.out, x.slot); });
  exp->add_option("--out", f->out, "Output directory (catalog.json, <slot>/...)")->required();
  exp->add_option(
      "--slot", f->slot,
      "Only this published slot: its id or an instant inside it (ISO 8601 with a scale)");
}

}  // namespace canyon::cli
