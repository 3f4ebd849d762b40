// canyon sample: values at points across a store (like gdallocationinfo, for every published
// slot, height and variable) — how predictions are compared with field measurements.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "canyon/core/csv.hpp"
#include "canyon/core/error.hpp"
#include "canyon/core/numbers.hpp"
#include "canyon/geo/crs.hpp"
#include "canyon/geo/time.hpp"
#include "canyon/store/free_cell.hpp"
#include "canyon/store/raster_io.hpp"
#include "canyon/store/tile_store.hpp"
#include "cli_support.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "json_document.hpp"

namespace canyon::cli {
namespace {
namespace fs = std::filesystem;

struct SampleFlags {
  std::string store, points, slot, height = "all", format = "csv", crs = "EPSG:4326";
  double snap_m = 3.0;
};

struct Point {
  std::string id;
  double a = 0, b = 0;  // lat, lon for EPSG:4326 input; else x, y in --crs
};

// CSV: id + lat,lon (geographic) or x,y (with --crs); GeoJSON: Point features (lon/lat).
std::vector<Point> read_points(const std::string& path, bool geographic) {
  std::vector<Point> out;
  const auto ext = fs::path(path).extension().string();
  if (ext == ".geojson" || ext == ".json") {
    const nlohmann::json doc = planner::read_json_document(path);
    long n = 0;
    for (const auto& f : doc.value("features", nlohmann::json::array())) {
      ++n;
      const auto& g = f.value("geometry", nlohmann::json::object());
      if (g.value("type", "") != "Point" || !g.contains("coordinates") ||
          g["coordinates"].size() < 2 || !g["coordinates"][0].is_number()) {
        throw InputError(path, 0, "feature " + std::to_string(n) + " is not a Point");
      }
      const auto& p = f.value("properties", nlohmann::json::object());
      Point pt;
      pt.id = p.contains("id") ? (p["id"].is_string() ? p["id"].get<std::string>() : p["id"].dump())
                               : "feature-" + std::to_string(n);
      pt.a = g["coordinates"][1].get<double>();  // lat
      pt.b = g["coordinates"][0].get<double>();  // lon
      out.push_back(pt);
    }
    return out;
  }
  csv::Reader in(path);
  csv::Record rec;
  if (!in.next_header(rec)) throw InputError(path, 1, "empty (no header)");
  const std::vector<std::string> head = rec.fields;
  const std::string ka = geographic ? "lat" : "x", kb = geographic ? "lon" : "y";
  int ia = -1, ib = -1, iid = -1;
  for (int i = 0; i < static_cast<int>(head.size()); ++i) {
    const std::string_view h = trim(head[static_cast<std::size_t>(i)]);
    if (h == ka) ia = i;
    if (h == kb) ib = i;
    if (h == "id") iid = i;
  }
  if (ia < 0 || ib < 0)
    throw InputError(path, rec.line, "the header needs '" + ka + "' and '" + kb + "' columns");
  while (in.next(rec)) {
    const std::vector<std::string>& cells = rec.fields;
    const auto cell = [&](int i) {
      return static_cast<std::size_t>(i) < cells.size()
                 ? parse_double(cells[static_cast<std::size_t>(i)])
                 : std::nullopt;
    };
    const auto a = cell(ia), b = cell(ib);
    if (!a || !b) throw InputError(path, rec.line, "bad coordinates '" + csv::join(cells) + "'");
    Point p;
    p.a = *a;
    p.b = *b;
    p.id = iid >= 0 && static_cast<std::size_t>(iid) < cells.size()
               ? std::string(trim(cells[static_cast<std::size_t>(iid)]))
               : "line-" + std::to_string(rec.line);
    out.push_back(p);
  }
  return out;
}

// A point in an obstacle cell of a layer (a surveyed point a metre inside a footprint) is read
// at the centre of the nearest free cell of that layer within `snap_m`, as planner endpoints
// are moved; returns the shift (0: not moved), and warns naming the point. Farther: read where
// it is (its rows say nodata, the mask row says obstacle), with a warning.
double snap_point(const store::RasterSampler& mask, const store::GridDefinition& g, const Point& p,
                  double height_m, geo::XY& xy, double snap_m) {
  if (!store::in_obstacle(mask, xy.x, xy.y) ||
      mask.at(xy.x, xy.y).status != store::RasterSampler::Status::Value)
    return 0;
  if (const auto to = store::nearest_free_cell(mask, g, xy.x, xy.y, snap_m)) {
    std::fprintf(stderr,
                 "canyon sample: warning: point %s is in a building cell at %g m: read %.2f m "
                 "away, at the nearest free cell\n",
                 p.id.c_str(), height_m, to->distance_m);
    xy = {to->x, to->y};
    return to->distance_m;
  }
  std::fprintf(stderr,
               "canyon sample: warning: point %s is inside a building at %g m, no free cell "
               "within --snap-m %.1f m: sampled where it is\n",
               p.id.c_str(), height_m, snap_m);
  return 0;
}

int run_sample(const SampleFlags& f) {
  // The command line first (bad usage: exit 2), then the files.
  std::optional<store::SlotChoice> choice;
  if (!f.slot.empty())
    choice = as_usage("--slot", [&] { return store::SlotChoice::parse(f.slot); });
  std::optional<double> height;
  if (f.height != "all") {
    height = parse_double(f.height);
    if (!height || !std::isfinite(*height))
      throw UsageError("--height '" + f.height + "': expected a height in metres, or all");
  }
  const store::TileStore store = store::TileStore::open(f.store);
  const geo::Crs input_crs = geo::Crs::from_user_input(f.crs);
  const std::vector<Point> points = read_points(f.points, input_crs.is_geographic());
  const std::vector<store::PublishedSlot> slots =
      choice ? std::vector<store::PublishedSlot>{store.slot_at(*choice)} : store.published_slots();
  const store::GridDefinition grid = store.grid();
  std::vector<store::VariableDef> variables = store.variables();
  if (variables.empty() && !slots.empty() &&
      !slots.front().layers().empty())  // a store without a variables table: its mosaics
    for (const auto& name : slots.front().layers().front().variables())
      variables.push_back({name, "", "", "values", 1});
  std::vector<store::HeightDef> chosen;
  for (const auto& h : store.heights())
    if (!height || std::abs(h.height_m - *height) < 1e-6) chosen.push_back(h);
  if (chosen.empty())
    throw UsageError("no height layer " + f.height + " m in the store " + f.store);
  // Points into the store's CRS (and back to lat/lon for the output).
  const geo::Crs store_crs = geo::Crs::from_user_input(grid.crs_wkt);
  const geo::CoordinateTransform to_store(input_crs, store_crs),
      to_wgs(store_crs, geo::Crs::wgs84());
  std::vector<geo::XY> xy0, lonlat;
  for (const auto& p : points) {
    xy0.push_back(
        to_store.apply(input_crs.is_geographic() ? geo::XY{p.b, p.a} : geo::XY{p.a, p.b}));
    // Rows keep the point's own coordinates (the key a user joins on); the values are read at
    // the snapped point, and JSON says how far it is.
    lonlat.push_back(to_wgs.apply(xy0.back()));
  }
  // Where each point is read at each height: snapped out of that layer's obstacles (the first
  // slot's mask: buildings do not move between slots), decided once per height.
  struct Reading {
    std::vector<geo::XY> xy;
    std::vector<double> snapped_m;
  };
  std::map<int, Reading> reading;
  const auto reading_at = [&](const store::HeightDef& h, const std::string& mask_path) {
    auto [it, fresh] = reading.try_emplace(h.idx);
    if (!fresh) return it->second;
    it->second.xy = xy0;
    it->second.snapped_m.assign(points.size(), 0.0);
    if (f.snap_m > 0 && !mask_path.empty()) {
      const store::RasterSampler mask(mask_path);
      for (std::size_t i = 0; i < points.size(); ++i)
        it->second.snapped_m[i] =
            snap_point(mask, grid, points[i], h.height_m, it->second.xy[i], f.snap_m);
    }
    return it->second;
  };
  nlohmann::ordered_json json = nlohmann::ordered_json::array();
  if (f.format == "csv") std::printf("id,lat,lon,slot,height_m,variable,value,status\n");
  for (const store::PublishedSlot& slot : slots) {
    for (const auto& h : chosen) {
      const store::PublishedLayer& layer = slot.layer_at_index(h.idx);
      const Reading& at = reading_at(h, layer.has("mask") ? layer.path("mask") : "");
      const std::vector<geo::XY>& xy = at.xy;
      // Every variable the store declares, in its band order (the map stage's one table).
      for (const store::VariableDef& var : variables) {
        const char* v = var.name.c_str();
        if (!layer.has(v)) continue;
        const store::RasterSampler sampler = layer.band(v);
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto s = sampler.at(xy[i].x, xy[i].y);
          const geo::XY& ll = lonlat[i];
          const char* status = s.status == store::RasterSampler::Status::Value    ? "ok"
                               : s.status == store::RasterSampler::Status::NoData ? "nodata"
                                                                                  : "outside";
          if (f.format == "csv") {
            char value[32] = "";
            if (s.status == store::RasterSampler::Status::Value)
              std::snprintf(value, sizeof value, "%.4f", s.value);
            std::printf("%s,%.7f,%.7f,%s,%g,%s,%s,%s\n", csv::field(points[i].id).c_str(), ll.y,
                        ll.x, slot.id().c_str(), h.height_m, v, value, status);
          } else {
            json.push_back({{"id", points[i].id},
                            {"lat", ll.y},
                            {"lon", ll.x},
                            {"slot", slot.id()},
                            {"height_m", h.height_m},
                            {"variable", v},
                            {"value", s.status == store::RasterSampler::Status::Value
                                          ? nlohmann::ordered_json(s.value)
                                          : nlohmann::ordered_json(nullptr)},
                            {"status", status},
                            {"snapped_m", at.snapped_m[i]}});
          }
        }
      }
    }
  }
  if (f.format == "json") std::cout << json.dump(1) << '\n';
  return kExitOk;
}

}  // namespace

void register_sample(CLI::App& app, int& result) {
  auto f = std::make_shared<SampleFlags>();
  CLI::App* c = app.add_subcommand(
      "sample", "Values at points across a store: every published slot, height and variable");
  c->add_option("--store", f->store, "Store directory")->required();
  c->add_option("--points", f->points,
                "CSV (id,lat,lon; or id,x,y with --crs) or GeoJSON Point features")
      ->required();
  c->add_option("--slot", f->slot,
                "Only this published slot: its id or an instant inside it (ISO 8601 with a scale)");
  c->add_option("--height", f->height, "Height layer in metres, or all");
  c->add_option("--crs", f->crs, "CRS of CSV points (default EPSG:4326: lat,lon columns)");
  c->add_option("--format", f->format, "Output format")->check(CLI::IsMember({"csv", "json"}));
  c->add_option("--snap-m", f->snap_m,
                "A point in a building cell of a layer at most this far [m] from a free cell of "
                "that layer is read there (with a warning; snapped_m in JSON); 0 = where it is")
      ->check(finite_number() & CLI::Range(0.0, 100.0));
  c->footer(
      "One row per point x slot x height x variable; status ok, nodata (no value: an "
      "obstacle or no fix, see the mask row) or outside (not in the store's area).");
  on_run(c, "canyon sample", result, [f] { return run_sample(*f); });
}

}  // namespace canyon::cli
