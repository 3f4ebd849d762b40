// canyon store info|verify|prune|merge STORE: look after a tile store.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <set>

#include "canyon/core/digest.hpp"
#include "canyon/store/store_index.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "map_runner.hpp"
#include "qgis_project.hpp"

namespace canyon::cli {
namespace {
namespace fs = std::filesystem;

std::string require_index(const std::string& store) {
  const std::string p = map::index_path(store);
  if (!fs::exists(p)) throw std::runtime_error(store + ": not a canyon store (no index.gpkg)");
  return p;
}

int run_info(const std::string& store) {
  store::StoreIndex index(require_index(store));
  std::printf("store          %s\n", store.c_str());
  std::printf("schema         version %d\n", index.schema_version());
  std::printf("grid           %s\n", index.grid_key().value_or("(none)").c_str());
  std::printf("%-18s %-22s %-22s %9s %-22s\n", "slot", "start_utc", "end_utc", "units",
              "published_at");
  for (const auto& s : index.slot_states()) {
    std::printf("%-18s %-22s %-22s %4ld/%-4ld %-22s\n", s.slot.id.c_str(), s.slot.start_utc.c_str(),
                s.slot.end_utc.c_str(), s.done, s.expected,
                s.published_at ? s.published_at->c_str() : "not published");
  }
  return kExitOk;
}

int run_verify(const std::string& store) {
  store::StoreIndex index(require_index(store));
  const std::string integrity = index.integrity_check();
  long bad = integrity == "ok" ? 0 : 1;
  std::printf("index integrity  %s\n", integrity.c_str());
  long files = 0;
  std::set<std::string> seen;
  for (const auto& s : index.slot_states()) {
    for (const auto& u : index.expected_unit_rows(s.slot.id)) {
      for (const auto& r : u.rasters) {
        if (!seen.insert(r.path).second) continue;
        ++files;
        const std::string full = (fs::path(store) / r.path).string();
        if (!fs::exists(full)) {
          std::printf("missing          %s\n", full.c_str());
          ++bad;
        } else if (sha256_file(full) != r.sha256) {
          std::printf("checksum differs %s\n", full.c_str());
          ++bad;
        }
      }
    }
  }
  std::printf("rasters checked  %ld, problems %ld\n", files, bad);
  return bad ? kExitBadInput : kExitOk;
}

// "7d", "12h", "30m", "90s" -> seconds.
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
  return n * scale;
}

int run_prune(const std::string& store, const std::string& older_than, bool dry_run) {
  store::StoreIndex index(require_index(store));
  const std::time_t cutoff_t =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()) -
      parse_age(older_than);
  std::tm tm{};
  gmtime_r(&cutoff_t, &tm);
  char cutoff[32];
  std::strftime(cutoff, sizeof cutoff, "%Y-%m-%dT%H:%M:%SZ", &tm);
  if (dry_run) {
    for (const auto& s : index.slot_states())
      if (s.slot.end_utc <= cutoff) std::printf("would prune slot %s\n", s.slot.id.c_str());
    return kExitOk;
  }
  // Index rows first (one transaction), then the files: a crash in between leaves only
  // unreferenced files, which the next prune or publish removes.
  const auto [paths, slots] = index.prune_before(cutoff);
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& p : paths) removed += fs::remove(fs::path(store) / p, ec) ? 1 : 0;
  for (const auto& s : slots) {
    fs::remove_all(fs::path(store) / "rasters" / s, ec);
    fs::remove_all(fs::path(store) / "mosaics" / s, ec);
    std::printf("pruned slot %s\n", s.c_str());
  }
  if (!slots.empty() && index.grid_key()) map::write_qgis_project(store);
  std::printf("pruned %zu slot(s) ending before %s, %zu file(s)\n", slots.size(), cutoff, removed);
  return kExitOk;
}

int run_merge(const std::string& store) {
  const fs::path dir = fs::path(store) / "fragments";
  std::vector<std::string> fragments;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".gpkg") fragments.push_back(e.path().string());
  std::sort(fragments.begin(), fragments.end());
  if (fragments.empty()) {
    std::cerr << "canyon store merge: error: no shard fragments in " << dir.string() << '\n';
    return kExitBadInput;
  }
  long units = 0;
  {
    store::StoreIndex index(map::index_path(store));
    for (const auto& f : fragments) {
      const long n = index.merge_fragment(f);
      std::printf("merged %ld unit(s) from %s\n", n, f.c_str());
      units += n;
    }
  }
  const long published = map::publish_complete_slots(store, 0);
  // Fragments are removed only after their rows are committed to the index and the slots are
  // published: a crash before this point merges them again, harmlessly.
  for (const auto& f : fragments) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(f + suffix, ec);
  }
  std::printf("merged %ld unit(s) from %zu fragment(s); published %ld slot(s)\n", units,
              fragments.size(), published);
  store::StoreIndex index(map::index_path(store));
  for (const auto& s : index.slot_states()) {
    if (!s.complete()) {
      std::printf("slot %s incomplete: %ld of %ld units (a shard failed? re-run it, then merge)\n",
                  s.slot.id.c_str(), s.done, s.expected);
    }
  }
  return kExitOk;
}

}  // namespace

void register_store(CLI::App& app, int& result) {
  CLI::App* st = app.add_subcommand("store", "Inspect and maintain a tile store");
  st->require_subcommand(1);
  auto store = std::make_shared<std::string>();
  auto older = std::make_shared<std::string>();
  auto dry = std::make_shared<bool>(false);
  const auto guarded = [&result](auto fn) {
    return [fn, &result] {
      try {
        result = fn();
      } catch (const std::exception& e) {
        std::cerr << "canyon store: error: " << e.what() << '\n';
        result = kExitBadInput;
      }
    };
  };
  CLI::App* info = st->add_subcommand("info", "Slots, their units and publication");
  info->add_option("STORE", *store, "Store directory")->required();
  info->callback(guarded([store] { return run_info(*store); }));
  CLI::App* verify =
      st->add_subcommand("verify", "Index integrity and every published raster's checksum");
  verify->add_option("STORE", *store, "Store directory")->required();
  verify->callback(guarded([store] { return run_verify(*store); }));
  CLI::App* prune = st->add_subcommand("prune", "Remove slots that ended long ago");
  prune->add_option("STORE", *store, "Store directory")->required();
  prune->add_option("--older-than", *older, "Age of the slot's end, e.g. 7d, 12h")->required();
  prune->add_flag("--dry-run", *dry, "Only list the slots that would go");
  prune->callback(guarded([store, older, dry] { return run_prune(*store, *older, *dry); }));
  CLI::App* merge =
      st->add_subcommand("merge", "Merge shard fragments into the index and publish slots");
  merge->add_option("STORE", *store, "Store directory")->required();
  merge->callback(guarded([store] { return run_merge(*store); }));
}

}  // namespace canyon::cli
