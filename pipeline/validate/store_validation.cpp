// `canyon validate --store`: the sites read from a map store's bands instead of probed.
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "canyon/core/error.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/store/free_cell.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/tile_store.hpp"
#include "validation.hpp"
#include "validation_outputs.hpp"

namespace canyon::validate {
namespace {

using Json = nlohmann::ordered_json;

// --slot's, else the store's only published slot (with several, which one is the user's call).
store::PublishedSlot choose_slot(const store::TileStore& store,
                                 const std::optional<store::SlotChoice>& choice) {
  if (choice) return store.slot_at(*choice);
  std::vector<store::PublishedSlot> published = store.published_slots();
  if (published.size() != 1) {
    std::string ids;
    for (const auto& s : published) ids += (ids.empty() ? "" : ", ") + s.id();
    throw std::runtime_error(store.dir() + ": " + std::to_string(published.size()) +
                             " published slots (" + ids + "): choose one with --slot");
  }
  return std::move(published.front());
}

}  // namespace

ValidationOutcome run_store_validation(const StoreValidationOptions& o, Reporter& reporter) {
  const Sites sites = read_sites(o.sites);
  const store::TileStore st = store::TileStore::open(o.store);
  const store::PublishedSlot chosen = choose_slot(st, o.slot);
  const store::SlotState& slot = chosen.state();
  const auto heights = st.heights();
  if (heights.empty()) throw std::runtime_error(o.store + ": the store has no height layers");
  const store::GridDefinition grid = st.grid();

  const geo::Crs store_crs = geo::Crs::from_user_input(grid.crs_wkt);
  const geo::CoordinateTransform to_store(geo::Crs::wgs84(), store_crs);
  ValidationOutcome out;
  out.sites = sites.sites.size();
  out.epochs = 0;
  std::vector<SiteSummary> rows;
  std::map<int, int> layer_use;  // height index -> sites read there
  // One sampler per (layer, variable), opened at its first site: sites share layers.
  std::map<std::pair<int, std::string>, std::unique_ptr<store::RasterSampler>> samplers;
  for (const Site& site : sites.sites) {
    SiteSummary r;
    // The layer nearest the site's height above the ground.
    const store::HeightDef* h = &heights.front();
    for (const auto& c : heights)
      if (std::abs(c.height_m - site.height_agl_m) < std::abs(h->height_m - site.height_agl_m))
        h = &c;
    ++layer_use[h->idx];
    const auto sampler = [&](const char* variable) -> const store::RasterSampler& {
      auto& s = samplers[{h->idx, variable}];
      if (s) return *s;
      const store::PublishedLayer& layer = chosen.layer_at_index(h->idx);
      if (!layer.has(variable))
        throw std::runtime_error(o.store + ": slot " + slot.slot.id + " has no " + variable +
                                 " mosaic for " + h->label +
                                 " (a store written before the time statistics: map it again)");
      s = std::make_unique<store::RasterSampler>(layer.path(variable));
      return *s;
    };
    const geo::XY xy = to_store.apply({site.lon, site.lat});
    const store::RasterSampler& mask = sampler("mask");
    if (mask.at(xy.x, xy.y).status == store::RasterSampler::Status::Outside) {
      r.status = "outside";
      r.detail = "outside the store's area";
      rows.push_back(r);
      continue;
    }
    const auto free = store::nearest_free_cell(mask, grid, xy.x, xy.y, o.snap_m);
    if (!free) {
      r.status = "inside-building";
      r.detail = "in a building cell of " + h->label + ", no free cell within --snap-m";
      rows.push_back(r);
      continue;
    }
    r.snapped_m = free->distance_m;
    const auto read = [&](const char* variable) {
      const auto s = sampler(variable).at(free->x, free->y);
      return s.status == store::RasterSampler::Status::Value ? s.value : NAN;
    };
    r.p50_m = read("error_p50_m");
    r.p95_m = read("error_p95_m");
    r.mean_m = read("error_mean_m");
    r.nofix_frac = read("nofix_frac");
    r.points = 1;  // one cell
    rows.push_back(r);
  }
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].status != "ok")
      reporter.warn(o.sites + ":" + std::to_string(sites.sites[i].line) + ": site " +
                    sites.sites[i].id + ": " + rows[i].detail);
  Json layers = Json::array();
  for (const auto& [idx, n] : layer_use)
    for (const auto& c : heights)
      if (c.idx == idx)
        layers.push_back({{"label", c.label},
                          {"height_m", c.height_m},
                          {"reference", c.reference.value_or("ground")},
                          {"sites", n}});
  const Json run = {
      {"sites", {{"file", o.sites}, {"count", out.sites}}},
      {"window",
       {{"from", slot.slot.start_utc}, {"to", slot.slot.end_utc}, {"slot", slot.slot.id}}},
      {"inputs",
       {{"source", "store"}, {"store", o.store}, {"layers", layers}, {"snap_m", o.snap_m}}},
      {"receiver", {{"profile", "as mapped (the store's job)"}}}};
  out.predicted = write_validation_outputs(o.out, sites, rows, run);
  return out;
}

}  // namespace canyon::validate
