#include "slot_layers.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "canyon/core/numbers.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/tile_store.hpp"

namespace canyon::planner {

namespace {

// Reads one published version of a slot (the mosaics the index lists for it).
SlotLayers read_slot(const store::TileStore& store, const store::PublishedSlot& slot,
                     const LayerOptions& o) {
  const std::string& store_dir = store.dir();
  SlotLayers out;
  out.slot_id = slot.id();
  out.start_utc = slot.def().start_utc;
  out.end_utc = slot.def().end_utc;
  const auto runs = store.runs();
  if (!runs.empty()) {
    const auto inputs = nlohmann::json::parse(runs.back().info.inputs_json, nullptr, false);
    for (const auto& in : inputs.is_array() ? inputs : nlohmann::json::array()) {
      if (in.value("role", "") == "integrity" && in.contains("alert_limit_m"))
        out.alert_limit_m = in["alert_limit_m"].get<double>();
      if (in.value("role", "") != "ground") continue;
      out.ground_vertical = in.value("vertical_reference", "");
      out.geoid = in.value("geoid", "");
      out.ground_known =
          in.value("source", std::string("flat")) != "flat" || in.value("given", false);
    }
  }
  out.min_availability = o.min_availability;
  if (o.alert_limit_m > 0) {
    // The availability band counts epochs against the map job's limit: another limit cannot
    // be read from it.
    if (!out.alert_limit_m)
      throw std::runtime_error(store_dir + ": slot " + out.slot_id +
                               " has no availability band (map the job with an [integrity] "
                               "table to plan with --alert-limit-m)");
    if (std::abs(*out.alert_limit_m - o.alert_limit_m) > 1e-9)
      throw std::runtime_error(
          store_dir +
          ": the availability band was mapped against an alert "
          "limit of " +
          format_g(*out.alert_limit_m, 6) + " m, not " + format_g(o.alert_limit_m, 6) +
          " m: plan with --alert-limit-m " + format_g(*out.alert_limit_m, 6) +
          " or map again with [integrity] alert_limit_m = " + format_g(o.alert_limit_m, 6));
  }
  for (const store::PublishedLayer& band : slot.layers()) {
    const store::HeightDef& h = band.height();
    const auto path = [&](const std::string& variable) {
      if (!band.has(variable) && (variable == "error_p95_m" || variable == "error_p50_m"))
        throw std::runtime_error(store_dir + ": slot " + out.slot_id + " has no " + variable +
                                 " mosaic for " + h.label +
                                 " (a store written before the time statistics: map it again, "
                                 "or plan with --error-stat max)");
      return band.path(variable);
    };
    store::RasterGrid g;
    double nodata = 0;
    SlotLayer layer;
    layer.height_m = h.height_m;
    layer.elevation_m = h.elevation_m;
    if (out.layers.empty() && band.has("ground_m")) {
      out.ground_m = store::read_float_band(path("ground_m"), 1, g, &nodata);
    }
    layer.error_m = store::read_float_band(path(o.error_variable), 1, g, &nodata);
    layer.cp = store::read_float_band(path("cp"), 1, g, &nodata);
    const auto mask = store::read_float_band(path("mask"), 1, g);
    if (o.alert_limit_m > 0 || (o.read_availability && band.has("availability"))) {
      if (!band.has("availability"))
        throw std::runtime_error(store_dir + ": slot " + out.slot_id +
                                 " has no availability mosaic for " + h.label);
      layer.availability = store::read_float_band(path("availability"), 1, g, &nodata);
    }
    for (auto* v : {&layer.error_m, &layer.cp, &layer.availability})
      for (float& x : *v)
        if (x == static_cast<float>(nodata)) x = NAN;
    out.crs_wkt = g.crs_wkt;
    out.left = g.left;
    out.top = g.top;
    out.pixel = g.pixel;
    plan::Grid& grid = layer.grid;
    grid.width = g.cols;
    grid.height = g.rows;
    grid.blocked.assign(grid.size(), 0);
    float max_cp = 0;
    for (float x : layer.cp)
      if (std::isfinite(x)) max_cp = std::max(max_cp, x);
    const float penalty = o.nofix_cp >= 0 ? static_cast<float>(o.nofix_cp) : max_cp + 1;
    grid.cost.assign(grid.size(), 0);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const int bits = static_cast<int>(mask[i]);
      grid.blocked[i] = (bits & 1) ? 1 : 0;
      grid.cost[i] = std::isfinite(layer.cp[i]) ? layer.cp[i] : penalty;
    }
    // Clearance: every cell within clearance_m of an obstacle cell is an obstacle too.
    const int r = static_cast<int>(std::ceil(o.clearance_m / g.pixel - 1e-9));
    if (r > 0) {
      const std::vector<std::uint8_t> base = grid.blocked;
      for (int y = 0; y < grid.height; ++y) {
        for (int x = 0; x < grid.width; ++x) {
          if (!base[grid.index({x, y})]) continue;
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx)
              if ((dx * dx + dy * dy) * g.pixel * g.pixel <= o.clearance_m * o.clearance_m &&
                  grid.inside({x + dx, y + dy}))
                grid.blocked[grid.index({x + dx, y + dy})] = 1;
        }
      }
    }
    // Outside the alert limit too often: not flown at this height (after the clearance, which
    // is kept from buildings, not from unavailable air).
    if (o.alert_limit_m > 0) {
      layer.obstacles = grid.blocked;
      for (std::size_t i = 0; i < layer.availability.size(); ++i) {
        if (!grid.blocked[i] && !(layer.availability[i] >= o.min_availability)) {
          grid.blocked[i] = 1;
          ++layer.unavailable_cells;
        }
      }
    }
    out.layers.push_back(std::move(layer));
  }
  if (out.layers.empty()) throw std::runtime_error(store_dir + ": the store has no height layers");
  return out;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

}  // namespace

double slot_layers_bytes(long cells_x, long cells_y, std::size_t heights, const LayerOptions& o) {
  // Per cell and layer: error and CP (float each), obstacle flag, cost (float), and the raster
  // reads (float) while loading, 17 bytes; each ALT landmark two doubles (16 bytes); per
  // searcher one 24-byte node record per cell; the ground (float) once.
  const double cells = static_cast<double>(cells_x) * static_cast<double>(cells_y);
  const double per_layer = 17.0 + 16.0 * std::max(0, o.landmarks_per_layer);
  return cells * (static_cast<double>(heights) * per_layer + 24.0 * std::max(1, o.searchers) + 4.0);
}

std::optional<double> ground_at(const SlotLayers& L, plan::Cell c) {
  if (L.ground_m.empty() || L.layers.empty() || !L.layers.front().grid.inside(c))
    return std::nullopt;
  return static_cast<double>(L.ground_m[L.layers.front().grid.index(c)]);
}

double memory_limit(const LayerOptions& o) {
  return o.max_bytes > 0 ? o.max_bytes : 0.5 * physical_memory_bytes();
}

SlotLayers load_slot_layers(const std::string& store_dir, const std::string& utc,
                            const LayerOptions& o) {
  const store::TileStore store = store::TileStore::open(store_dir);
  const store::SlotChoice choice = store::SlotChoice::parse(utc);
  {
    const store::GridDefinition g = store.grid();
    const std::size_t heights = store.heights().size();
    const double need = slot_layers_bytes(g.cells_x, g.cells_y, heights, o) + o.other_bytes;
    const double limit = memory_limit(o);
    if (need > limit) {
      throw std::runtime_error(
          store_dir + ": planning on this store needs about " +
          std::to_string(static_cast<long>(need / 1e6)) + " MB (" + std::to_string(g.cells_x) +
          " x " + std::to_string(g.cells_y) + " cells x " + std::to_string(heights) +
          " layers), over the limit of " + std::to_string(static_cast<long>(limit / 1e6)) +
          " MB (--max-memory-mb)");
    }
  }
  // Optimistic read: the version, the layers, the version again. A map run republishing the
  // slot meanwhile (new mosaics, earlier versions' removed) shows as a changed version or as
  // missing files: read the new version. The result is always one complete version.
  constexpr int kAttempts = 5;
  for (int attempt = 1;; ++attempt) {
    const store::PublishedSlot slot = store.slot_at(choice);
    try {
      SlotLayers out = read_slot(store, slot, o);
      const auto again = store.published(slot.id());
      if (again && again->version() == slot.version()) return out;
    } catch (const std::exception&) {
      const auto again = store.published(slot.id());
      const bool republished = again && again->version() != slot.version();
      if (!republished || attempt >= kAttempts) throw;
    }
    if (attempt >= kAttempts) {
      throw std::runtime_error(store_dir + ": slot " + slot.id() +
                               " was republished during each of " + std::to_string(kAttempts) +
                               " reads");
    }
  }
}

}  // namespace canyon::planner
