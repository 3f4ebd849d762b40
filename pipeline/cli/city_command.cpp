// canyon city info: what a building source contains once loaded as canyon sees it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "canyon/city/city_model.hpp"
#include "canyon/core/error.hpp"
#include "city_options.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"

namespace canyon::cli {
namespace {

struct CityInfoOptions {
  std::vector<std::string> files;
  CityLoadFlags load;
  std::string format = "table";
  std::size_t list = 20;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

int run_city_info(const CityInfoOptions& o) {
  const city::CityModel model = city::load_city(o.files, o.load.to_options());
  std::vector<double> heights;
  std::size_t holes = 0, bridges = 0;
  for (const auto& b : model.buildings) {
    heights.push_back(b.top_m - b.base_m);
    holes += b.footprint.holes.size();
    bridges += b.structure == "bridge";
  }
  const city::Terrain& ground = *model.terrain;
  const auto e = model.extent();
  const auto& r = model.report;
  if (o.format == "json") {
    nlohmann::ordered_json j;
    j["files"] = o.files;
    j["crs"] = {{"name", model.crs.name()}, {"epsg", model.crs.epsg() ? *model.crs.epsg() : 0}};
    j["extent"] = {{"min_x", e.min_x}, {"min_y", e.min_y}, {"max_x", e.max_x}, {"max_y", e.max_y}};
    j["ground_elevation_m"] = model.ground_elevation_m;
    j["ground"] = {{"source", city::to_string(ground.source())},
                   {"description", ground.description()},
                   {"min_m", ground.min()},
                   {"max_m", ground.max()},
                   {"relief_m", ground.max() - ground.min()},
                   {"step_m", ground.source() == city::GroundSource::Flat ? 0.0 : ground.step()},
                   {"filled_cells", ground.filled_cells()}};
    j["counts"] = {{"features_read", r.features_read},
                   {"buildings", r.buildings},
                   {"holes", holes},
                   {"standing", r.standing},
                   {"raised_structures", r.raised},
                   {"elevated_structures", r.raised},
                   {"bridge_parts", bridges},
                   {"solid_columns", r.solid_columns},
                   {"non_polygon_ignored", r.non_polygon_ignored},
                   {"no_height_skipped", r.no_height_skipped},
                   {"duplicates_dropped", r.duplicates_dropped},
                   {"invalid_skipped", r.invalid_skipped},
                   {"underground_skipped", r.underground_skipped},
                   {"repaired", r.repaired.size()}};
    j["height_m"] = {{"min", percentile(heights, 0)},
                     {"median", percentile(heights, 0.5)},
                     {"p95", percentile(heights, 0.95)},
                     {"max", percentile(heights, 1)}};
    auto issues = [](const std::vector<city::LoadIssue>& v) {
      auto a = nlohmann::ordered_json::array();
      for (const auto& i : v) {
        a.push_back({{"file", i.file},
                     {"layer", i.layer},
                     {"feature", i.feature},
                     {"id", i.id},
                     {"what", i.what}});
      }
      return a;
    };
    j["repaired"] = issues(r.repaired);
    j["dropped"] = issues(r.dropped);
    std::cout << j.dump(2) << '\n';
    return kExitOk;
  }
  std::printf(
      "CRS              %s%s\n", model.crs.name().c_str(),
      model.crs.epsg() ? (" (EPSG:" + std::to_string(*model.crs.epsg()) + ")").c_str() : "");
  std::printf("extent           x %.1f .. %.1f, y %.1f .. %.1f (%.0f x %.0f m)\n", e.min_x, e.max_x,
              e.min_y, e.max_y, e.max_x - e.min_x, e.max_y - e.min_y);
  std::printf("ground           %s: %s, %.2f .. %.2f m (relief %.2f m)\n",
              city::to_string(ground.source()), ground.description().c_str(), ground.min(),
              ground.max(), ground.max() - ground.min());
  if (ground.filled_cells())
    std::printf("                 %ld DEM cells without data filled\n", ground.filled_cells());
  std::printf("features read    %zu\n", r.features_read);
  std::printf(
      "buildings        %zu (%zu courtyard holes): %zu standing, %zu raised structures; "
      "%zu bridge parts, %zu LoD2 solid columns\n",
      r.buildings, holes, r.standing, r.raised, bridges, r.solid_columns);
  std::printf("height [m]       min %.1f, median %.1f, p95 %.1f, max %.1f\n",
              percentile(heights, 0), percentile(heights, 0.5), percentile(heights, 0.95),
              percentile(heights, 1));
  std::printf("ignored          %zu non-polygon features\n", r.non_polygon_ignored);
  std::printf("dropped          %zu without height, %zu duplicates, %zu invalid, %zu underground\n",
              r.no_height_skipped, r.duplicates_dropped, r.invalid_skipped, r.underground_skipped);
  std::printf("repaired         %zu\n", r.repaired.size());
  auto list = [&](const char* title, const std::vector<city::LoadIssue>& v) {
    if (v.empty()) return;
    std::printf("%s:\n", title);
    for (std::size_t i = 0; i < v.size() && i < o.list; ++i) {
      std::printf("  %s: layer %s feature %ld (%s): %s\n", v[i].file.c_str(), v[i].layer.c_str(),
                  v[i].feature, v[i].id.c_str(), v[i].what.c_str());
    }
    if (v.size() > o.list) std::printf("  ... and %zu more (--list N)\n", v.size() - o.list);
  };
  list("repaired", r.repaired);
  list("dropped", r.dropped);
  return kExitOk;
}

}  // namespace

void register_city(CLI::App& app, int& result) {
  CLI::App* city = app.add_subcommand("city", "Building models");
  city->require_subcommand(1);
  auto o = std::make_shared<CityInfoOptions>();
  CLI::App* info = city->add_subcommand(
      "info", "Counts, heights, extent and repairs of building sources as canyon loads them");
  info->add_option("FILE", o->files,
                   "Building sources (GeoJSON, GeoPackage, Shapefile, CityGML, ...)")
      ->required();
  add_city_load_flags(*info, o->load);
  info->add_option("--format", o->format, "Output format")->check(CLI::IsMember({"table", "json"}));
  info->add_option("--list", o->list, "How many repaired/dropped features to list");
  on_run(info, "canyon city info", result, [o] { return run_city_info(*o); });
}

}  // namespace canyon::cli
